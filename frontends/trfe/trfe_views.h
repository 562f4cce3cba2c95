// Combining TRFE-Net predictions of one cloud made from several input views (the principal-axes
// flips of TrfeNetOptions::flip_views) into one body frame. Torch-free.
//
// Each view gives a rotation R_cloud_trf (its direction decisions applied) and, with the
// direction head, the |log-odds| of each direction decision. The lines of X and Y are averaged
// (the dominant eigenvector of the sum of x x^T, then of y y^T projected off X); the way an axis
// points, where the category defines it, is the weighted vote of the views, each view voting
// with its |log-odds| (a sum of log-odds). What the category leaves open (which way X
// and Y point for twofold; Y's line and way for axial) is taken from each view's open answer
// when it has one (R_open: in PredictEnsemble the nosym expert's answer), by the same kind of
// vote, else it follows the first view. One view without an open answer gives back exactly
// that view's rotation.
//
// Why the open answer: any choice there is accepted when the category is right, so it costs
// nothing; but when the classifier took an asymmetric spacecraft for a symmetric one, the nosym
// expert's directions are the ones that can still be right (measured, docs/TRFE.md: most of the
// reversed nosym answers were such clouds).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace ncslam::trfe {

struct TrfeView {
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();  // columns X, Y, Z
  // How sure the view is of X's and Y's way: |log-odds| (DirectionStrengths in trfe_net.h; the
  // |direction logit| without a Z logit); 1 each for a network without the direction head.
  Eigen::Vector2d direction_strength = Eigen::Vector2d::Ones();
  // The answer to take what the category leaves open from, and its direction |log-odds|.
  std::optional<Eigen::Matrix3d> R_open;
  Eigen::Vector2d open_strength = Eigen::Vector2d::Ones();
};

struct TrfeCombinedView {
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();
  // Per axis, sigmoid(|sum of the signed votes| / views): the probability of the chosen way.
  Eigen::Vector2d direction_probability = Eigen::Vector2d::Ones();
};

// Throws std::invalid_argument for no views.
TrfeCombinedView CombineViews(const std::vector<TrfeView>& views, int category);

}  // namespace ncslam::trfe
