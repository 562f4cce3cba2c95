// Batched TRFE-Net inference on normalised clouds (NormaliseCloud): the principal-axes input
// frame when the network uses it, the classifier's category, that category's expert, and the
// rotation back in the cloud's frame. Heavy header (Torch): frontends/trfe sources only.
#pragma once

#include <string>
#include <vector>

#include "ncslam/frontends/trfe/trfe_net.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"

namespace ncslam::trfe {

// The frame a network's input cloud is rotated into (TrfeNetOptions::pca_input_frame,
// face_aligned_frame): none, PrincipalAxes or FaceAlignedAxes (pca_frame.h).
enum class InputFrame { kRaw, kPrincipalAxes, kFaceAligned };
InputFrame InputFrameOf(const TrfeNetOptions& options);

// The clouds (each N x 6, all the same N) stacked into (B, N, 6), each rotated into its input
// frame, turned further by PrincipalAxesFlip(flips[b]) when flips is not empty (one per cloud;
// not with InputFrame::kRaw); R_cloud_input receives the rotation used per cloud.
torch::Tensor StackInput(const std::vector<CloudMatrix6f>& clouds, InputFrame frame,
                         std::vector<Eigen::Matrix3d>* R_cloud_input,
                         const std::vector<int>& flips = {});

// The views inference uses by default: 4 (every principal-axes flip) for a network trained with
// flip views, else 1.
int DefaultViews(const TrfeNetOptions& options);

// The views a network is run with when `views` are asked for (0: DefaultViews). Throws
// std::invalid_argument for views outside 0..4, or above 1 for a network without the
// principal-axes input frame.
int ResolveViews(const TrfeNetOptions& options, int views);

// DescribeOptions and the views it is run with: "...; 4 views".
std::string DescribeWithViews(const TrfeNetOptions& options, int views);
// DescribeWithViews of one network, or "ensemble of N networks: A | B ..." for several.
std::string DescribeMembers(const std::vector<TrfeNetImpl*>& nets, int views);

// Predictions in eval mode without gradients; `milliseconds` is the batch time / batch size.
// Each cloud is predicted from `views` inputs, its principal axes turned by flips 0 .. views-1
// (0: DefaultViews), combined by CombineViews (trfe_views.h) after the category is chosen from
// the classifier's probabilities averaged over the views. What the chosen category leaves open
// (which way a twofold X and Y point, an axial Y) is taken from the nosym expert's answer
// (TrfeView::R_open): free when the category is right, right more often when it is not. Throws
// std::invalid_argument for views outside 0..4, or above 1 for a network without the
// principal-axes input frame.
std::vector<TrfePrediction> PredictBatch(TrfeNetImpl& net, const std::vector<CloudMatrix6f>& clouds,
                                         int views = 0);

// PredictBatch over an ensemble of independently trained networks of the same categories: the
// classifier's probabilities averaged over members and views, then every member's views of the
// chosen category's expert combined by CombineViews. `views` applies to every member (0: each
// member's default). Direction confidences are reported when every member has the direction
// head. Throws std::invalid_argument for no network or members of different category counts.
std::vector<TrfePrediction> PredictEnsemble(const std::vector<TrfeNetImpl*>& nets,
                                            const std::vector<CloudMatrix6f>& clouds,
                                            int views = 0);

// The learned origin's input of one cloud (trfe_origin_regressor.h): its geometry in the input
// frame R_cloud_input and the features [feature ; quantiles ; 1], the feature being row `row` of
// the encoder's (B, FeatureWidth()) output. Inference and the fit both build it here.
struct OriginInput {
  OriginGeometry geometry;
  Eigen::VectorXd features;
};
OriginInput MakeOriginInput(const CloudMatrix6f& cloud, const Eigen::Matrix3d& R_cloud_input,
                            const torch::Tensor& encoded, int64_t row);

// (B, 3, 3) float tensor to Eigen matrices.
std::vector<Eigen::Matrix3d> ToMatrices(const torch::Tensor& R);

}  // namespace ncslam::trfe
