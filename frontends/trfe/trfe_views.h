// Combining TRFE-Net predictions of one cloud made from several input views (the principal-axes
// flips of TrfeNetOptions::flip_views) into one body frame. Torch-free.
//
// Each view gives a rotation R_cloud_trf (its direction decisions applied) and, with the
// direction head, the magnitude of each direction logit. The lines of X and Y are averaged
// (the dominant eigenvector of the sum of x x^T, then of y y^T projected off X); the way an axis
// points, where the category defines it, is the weighted vote of the views, each view voting
// with its logit's magnitude (a sum of log-odds); elsewhere it follows the first view. One view
// gives back exactly that view's rotation.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ncslam::trfe {

struct TrfeView {
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();  // columns X, Y, Z
  // |direction logit| of X and Y; 1 each for a network without the direction head (equal votes).
  Eigen::Vector2d direction_strength = Eigen::Vector2d::Ones();
};

struct TrfeCombinedView {
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();
  // Per axis, sigmoid(|sum of the signed votes| / views): the probability of the chosen way.
  Eigen::Vector2d direction_probability = Eigen::Vector2d::Ones();
};

// Throws std::invalid_argument for no views.
TrfeCombinedView CombineViews(const std::vector<TrfeView>& views, int category);

}  // namespace ncslam::trfe
