// TRFE-Net (paper section III-C, docs/ARCHITECTURE.md 1.3): from a cloud of points with normals (B,
// N, 6), in any orientation, predict the shape category and the target's body axes X and Y.
//
//   embedding   1x1 conv + BN + ReLU (x2), per point
//   grouping    two sample-and-group layers: FPS centres (512, then 256), kNN neighbours,
//               [f_nbr - f_ctr, f_ctr] -> shared MLP -> max over the neighbours
//   attention   4 stacked self-attention layers on the 256 centres, no positional embedding
//               (offset attention: x + act(BN(W (x - attention(x))))), outputs concatenated
//               and fused by a 1x1 conv (eq. 10-13); global feature = [max ; mean] pooling
//   keypoints   (our addition, off in weights made before it) H learned attention maps over
//               the 256 centres, each pooling the centres' positions into one point: where
//               the feature it looks for lies, relative to the centres' mean. Max and mean
//               pooling keep what the cloud has, not where; which way X and Y point is a
//               question of where (the payload is at +X, the larger wing at +Y), and a
//               keypoint's coordinate along an axis answers it directly. The 3H numbers are
//               appended to the global feature.
//   parts       (our addition, off by default) a 1x1 conv on the 256 centres' fused features
//               that names the part of the spacecraft each centre lies on (solar panel,
//               aperture door, payload, ...; sim::SpacecraftPart), trained beside eq. 16 by a
//               cross-entropy (trfe_loss.h). Without part pooling only a training signal:
//               nothing at inference reads it. Why: which way Y points on a telescope with
//               equal wings is told by its aperture door alone (a few percent of the points),
//               and a network trained on the pose losses alone was measured not to read it
//               (docs/TRFE.md).
//   part pooling (with the part head, off by default) where each part is: per part, the mean
//               position of the centres weighted by the head's probability of that part
//               (relative to the centres' mean) and the part's share of the centres, 4 numbers
//               per part appended to the global feature. The door's place along Z, the aft
//               end's along X, are then numbers the experts read directly.
//   heads       a classifier over the categories, and one expert regressor per category
//               (or one shared regressor, the "no two-stage" ablation) that outputs X and Y
//               (6 numbers, made orthonormal by Gram-Schmidt) or a quaternion (ablation)
//   directions  with the direction head (default), 2 more numbers per expert: the logits of
//               "X points along its canonical sign" and the same for Y, where the canonical
//               sign of an axis makes its largest component positive. The 6 numbers then only
//               give the two lines (trained up to sign), the logits which way each one points.
//
// Heavy header (Torch): include it only from frontends/trfe sources.
#pragma once

#include <torch/torch.h>

#include <string>
#include <utility>

#include "ncslam/frontends/trfe/trfe_origin_regressor.h"

namespace ncslam::trfe {

enum class RotationOutput { kAxes, kQuaternion };

// The widths are sized so that training fits in about an hour on a 2-core CPU (measured: one
// step of 16 clouds 0.4-0.7 s; the paper's widths, 64/128/256 with k = 16, take 4.3 s).
struct TrfeNetOptions {
  int64_t num_categories = 3;
  int64_t embed_dim = 32;   // per-point embedding width
  int64_t group1_dim = 32;  // width after the first grouping layer
  int64_t group2_dim = 64;  // width after the second grouping layer = attention width
  int64_t group1_centres = 512;
  int64_t group2_centres = 256;
  int64_t neighbours = 8;  // k of the kNN grouping
  int64_t attention_layers = 4;
  int64_t fused_dim = 128;  // the global feature is twice this (max and mean pooling)
  int64_t head_hidden = 128;
  double dropout = 0.3;
  bool two_stage = true;  // one expert per category (false: one shared regressor)
  RotationOutput rotation_output = RotationOutput::kAxes;
  // The input is rotated into its principal-axes frame (pca_frame.h) before the network and
  // the prediction rotated back, so the network sees nearly canonical orientations.
  bool pca_input_frame = true;
  // Which way X and Y point as two binary decisions beside the regression of their lines
  // (CanonicalAxisSigns, ApplyDirections). Without it (weights made before it, or the
  // `--no-direction-head` ablation) the regressor must get the directions right by itself,
  // and a regressor trained on angles answers the likelier of X and -X with full confidence.
  // Needs RotationOutput::kAxes.
  bool direction_head = true;
  // The principal axes' signs are a heuristic's guess (pca_frame.h), and a cloud whose
  // skewness is near zero along an axis can come in either way. With flip views, training
  // turns each input by a random one of the four rotations that keep the principal axes'
  // lines (PrincipalAxesFlip), and inference predicts from all four and combines them
  // (CombineViews in trfe_inference.h), so the answer no longer hangs on the heuristic.
  // Needs pca_input_frame. Off for weights made before it (options record v1, v2).
  bool flip_views = false;
  // Keypoint pooling: the number of attention maps (0: none, as in weights made before it,
  // options record v1-v3).
  int64_t keypoints = 0;
  // A third direction logit, for Z ("Z points along its canonical sign"), and the ways of X and
  // Y chosen together: the pair that makes the three decisions likeliest, Z's way being set by
  // X's and Y's (Z = X x Y). An axis whose own cue is weak (two equal wings: which way is +Y?)
  // then follows from the other two (the payload at +X, the dish at -Z). Needs the direction
  // head. Off in weights made before it (options record v1-v4).
  bool z_direction = false;
  // The input frame is FaceAlignedAxes (pca_frame.h) instead of PrincipalAxes: the principal
  // axes turned onto the cloud's dominant surface normals, so that a frame the spread leaves
  // arbitrary in a plane (a winged bus seen down its wing axis) is set by the bus's faces. Needs
  // pca_input_frame. Off in weights made before it (options record v1-v5).
  bool face_aligned_frame = false;
  // Classes of the part head (sim::kNumSpacecraftParts; 0: no part head, as in weights made
  // before it, options record v1-v6).
  int64_t part_classes = 0;
  // Part pooling (above); needs the part head. Off in weights made before it (v1-v7).
  bool part_pooling = false;
};

// Writes/reads the options as one int64 tensor (stored in the weights file).
torch::Tensor EncodeOptions(const TrfeNetOptions& options);
TrfeNetOptions DecodeOptions(const torch::Tensor& encoded);
std::string DescribeOptions(const TrfeNetOptions& options);

struct TrfeNetOutput {
  torch::Tensor logits;  // (B, categories)
  // (B, experts, width): unnormalised X, Y (6), then the direction logits of X and Y (2) with
  // the direction head, and of Z (1) with z_direction; or a quaternion x y z w (4).
  torch::Tensor raw;
  torch::Tensor feature;  // (B, FeatureWidth()): the encoder's global feature (Encode)
  // With the part head: the part logits of the centres (B, part_classes, S) and which input
  // row each centre is (B, S) int64; undefined without it.
  torch::Tensor part_logits, centre_index;
};

class TrfeNetImpl : public torch::nn::Module {
 public:
  explicit TrfeNetImpl(const TrfeNetOptions& options);

  // cloud: (B, N, 6) float, x y z nx ny nz. N >= group1_centres.
  TrfeNetOutput forward(const torch::Tensor& cloud);
  // The encoder's global feature (B, FeatureWidth()): max and mean pooling, then the keypoints'
  // x y z when the net has keypoint pooling, then the parts' x y z and shares with part pooling.
  torch::Tensor Encode(const torch::Tensor& cloud);
  int64_t FeatureWidth() const {
    return 2 * options_.fused_dim + 3 * options_.keypoints +
           (options_.part_pooling ? 4 * options_.part_classes : 0);
  }

  const TrfeNetOptions& options() const { return options_; }
  int64_t NumExperts() const { return options_.two_stage ? options_.num_categories : 1; }
  int64_t ExpertWidth() const;

  // The learned origin fitted on this network's features (trfe_origin_regressor.h; empty for
  // weights without one). Not a Torch parameter: stored beside them in the weights file.
  const TrfeOriginRegressor& origin_regressor() const { return origin_regressor_; }
  void set_origin_regressor(TrfeOriginRegressor regressor) {
    origin_regressor_ = std::move(regressor);
  }

 private:
  TrfeNetOptions options_;
  TrfeOriginRegressor origin_regressor_;
  struct Encoded {
    torch::Tensor global, centre_index;  // (B, width), (B, S)
    torch::Tensor part_logits;           // (B, P, S) with the part head
  };
  Encoded EncodeAll(const torch::Tensor& cloud);
  torch::nn::Sequential embedding_{nullptr};
  torch::nn::Sequential group1_mlp_{nullptr}, group2_mlp_{nullptr};
  torch::nn::ModuleList attention_{nullptr};
  torch::nn::Sequential fuse_{nullptr};
  torch::nn::Conv1d keypoint_scores_{nullptr};
  torch::nn::Conv1d part_head_{nullptr};
  torch::nn::Sequential classifier_{nullptr};
  torch::nn::ModuleList experts_{nullptr};
};
TORCH_MODULE(TrfeNet);

// Each sample's expert output (B, width): expert[b] picks the expert (the category, or 0 for a
// shared regressor).
torch::Tensor SelectExpert(const TrfeNetImpl& net, const torch::Tensor& raw,
                           const torch::Tensor& expert);

// The rotation (B, 3, 3), columns X, Y, Z = X x Y, from each sample's expert output, with the
// direction head's decisions applied when the network has one.
torch::Tensor ExpertRotations(const TrfeNetImpl& net, const torch::Tensor& raw,
                              const torch::Tensor& expert);
// |DirectionLogOdds| of each sample's expert (B, 2): how sure the direction head is of the way it
// chose for X and for Y (a sigmoid of it is the probability). Needs the direction head.
torch::Tensor DirectionStrengths(const TrfeNetImpl& net, const torch::Tensor& raw,
                                 const torch::Tensor& expert);

// The rotation from one expert output (B, width) before the direction decisions: Gram-Schmidt
// of the first 6 numbers, with X and Y given their canonical signs when the net has a direction
// head (the lines the regressor is trained on), or the quaternion's rotation.
torch::Tensor ExpertAxes(const TrfeNetImpl& net, const torch::Tensor& chosen);

// Rotations (B, 3, 3) with X and Y each negated where needed so that its component of largest
// magnitude is positive, and Z = X x Y. A sign flip only: the lines stay, and so does Z's line.
torch::Tensor CanonicalAxisSigns(const torch::Tensor& R);
// The line of R's Z (X x Y) with its canonical sign (largest component positive), (B, 3): what
// a positive Z direction logit says the true Z points along.
torch::Tensor CanonicalAxisZ(const torch::Tensor& R);
// X negated where direction_logits[:, 0] < 0, Y where direction_logits[:, 1] < 0, Z = X x Y.
// With three logits (B, 3; TrfeNetOptions::z_direction), the third one is Z's (positive: Z
// along the canonical sign of R's Z line) and the signs of X and Y are chosen together: of the
// four pairs, the one with the largest sum of log sigmoid(+-logit) over X, Y and the Z it gives.
torch::Tensor ApplyDirections(const torch::Tensor& R, const torch::Tensor& direction_logits);
// The log-odds of "positive" for X's and for Y's direction (B, 2), as ApplyDirections decides
// them: the logits themselves with two; with three, the marginals of the joint posterior over
// the four sign pairs (the softmax of ApplyDirections' pair scores), so that an axis the Z cue
// overrules, or one whose way only Z settles, gets the probability the whole decision gives it.
torch::Tensor DirectionLogOdds(const torch::Tensor& R, const torch::Tensor& direction_logits);

// Gram-Schmidt of raw (B, 6) = [x ; y] into (B, 3, 3) with columns X, Y, X x Y.
torch::Tensor GramSchmidt(const torch::Tensor& raw);
// Unit quaternion (B, 4), x y z w (normalised inside) to (B, 3, 3).
torch::Tensor QuaternionToMatrix(const torch::Tensor& raw);

}  // namespace ncslam::trfe
