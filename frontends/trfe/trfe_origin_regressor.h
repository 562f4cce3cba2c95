// The learned TRF origin: where the surface centroid of the whole target lies, from a cloud that
// shows only part of it (docs/TRFE.md "Learned origin"). The centroid of what was seen is pulled
// towards the side seen, and a wing that left the image moves it along the wing; a network that
// has seen many spacecraft from many sides can say how far.
//
// Model (one per category, ridge regression on a trained network's frozen features; Eigen-only,
// so that a weights file gains it without retraining the network):
//
//   input frame  the normalised cloud (NormaliseCloud) in the network's input frame
//                (principal or face-aligned axes, view 0)
//   reference    c = AreaUniformCentroid(cloud, kOriginVoxel): the seen surface's centroid
//   features     x = [ f ; q - c ; 1 ]: f the network's global feature (TrfeNetImpl::Encode),
//                q the 1, 5, 50, 95 and 99% quantiles of the points along each input axis
//   answer       origin (input frame) = c + W_k^T x, k the category the classifier chose
//
// W_k minimises sum_i |W^T x_i - (o_i - c_i)|^2 + lambda N_k |W|^2 over the N_k training clouds
// of category k (o_i: the true surface centroid). Hand-written (normal equations, Eigen's LDLT)
// rather than a Torch layer: a closed form, deterministic, fitted in seconds.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"

namespace ncslam::trfe {

inline constexpr double kOriginVoxel = 0.05;  // normalised units (the cloud's radius is 1)
inline constexpr int kOriginQuantileFeatures = 15;

// The reference point and the geometric part of the features of one normalised cloud in the
// network's input frame. Throws std::invalid_argument for an empty cloud.
struct OriginGeometry {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // c
  Eigen::VectorXd quantiles;                            // q - c, kOriginQuantileFeatures
};
OriginGeometry MakeOriginGeometry(const CloudMatrix6f& input_cloud);

// [feature ; geometry.quantiles ; 1].
Eigen::VectorXd OriginFeatures(const Eigen::VectorXd& feature, const OriginGeometry& geometry);

struct TrfeOriginRegressor {
  std::vector<Eigen::MatrixXd> weights;  // per category, (features + 1) x 3; empty: none
  double lambda = 0.0;                   // what it was fitted with, for the record
  std::vector<int> clouds;               // training clouds per category

  bool empty() const { return weights.empty(); }
  // The origin in the input frame (c + W_k^T x). Throws std::invalid_argument for a category
  // it has no weights for or features of the wrong width.
  Eigen::Vector3d Predict(int category, const Eigen::VectorXd& features,
                          const OriginGeometry& geometry) const;
};

// Ridge fit per category: features[i] (all the same width), offsets[i] = o_i - c_i (input frame),
// categories[i] in [0, num_categories). A category without clouds gets zero weights (the answer
// is then the reference). Throws std::invalid_argument for mismatched sizes, no clouds, a
// lambda that is not positive or non-finite values.
TrfeOriginRegressor FitOriginRegressor(const std::vector<Eigen::VectorXd>& features,
                                       const std::vector<Eigen::Vector3d>& offsets,
                                       const std::vector<int>& categories, int num_categories,
                                       double lambda);

}  // namespace ncslam::trfe
