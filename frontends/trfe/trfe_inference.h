// Batched TRFE-Net inference on normalised clouds (NormaliseCloud): the principal-axes input
// frame when the network uses it, the classifier's category, that category's expert, and the
// rotation back in the cloud's frame. Heavy header (Torch): frontends/trfe sources only.
#pragma once

#include <vector>

#include "frontends/trfe/trfe_net.h"
#include "frontends/trfe/trfe_predictor.h"

namespace ncslam::trfe {

// The clouds (each N x 6, all the same N) stacked into (B, N, 6), each rotated into its
// principal axes when pca_input_frame; R_cloud_input receives the rotation used per cloud.
torch::Tensor StackInput(const std::vector<CloudMatrix6f>& clouds, bool pca_input_frame,
                         std::vector<Eigen::Matrix3d>* R_cloud_input);

// Predictions in eval mode without gradients; `milliseconds` is the batch time / batch size.
std::vector<TrfePrediction> PredictBatch(TrfeNetImpl& net,
                                         const std::vector<CloudMatrix6f>& clouds);

// (B, 3, 3) float tensor to Eigen matrices.
std::vector<Eigen::Matrix3d> ToMatrices(const torch::Tensor& R);

}  // namespace ncslam::trfe
