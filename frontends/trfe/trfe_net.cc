#include "ncslam/frontends/trfe/trfe_net.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/frontends/trfe/point_grouping.h"

namespace ncslam::trfe {
namespace nn = torch::nn;

namespace {

// Columns X, Y, X x Y from two (B, 3) axes.
torch::Tensor WithZ(const torch::Tensor& x, const torch::Tensor& y) {
  return torch::stack({x, y, torch::cross(x, y, 1)}, 2);
}

// Two 1x1 conv + BN + ReLU layers on (B, C, N): in -> out -> out. (Sequentials cannot nest in
// libtorch, hence one builder for both layers.)
nn::Sequential PointMlp(int64_t in, int64_t out) {
  nn::Sequential mlp;
  for (int64_t width : {in, out}) {
    mlp->push_back(nn::Conv1d(nn::Conv1dOptions(width, out, 1).bias(false)));
    mlp->push_back(nn::BatchNorm1d(out));
    mlp->push_back(nn::ReLU());
  }
  return mlp;
}

// Offset self-attention over (B, C, S) without positional embedding.
class OffsetAttentionImpl : public nn::Module {
 public:
  explicit OffsetAttentionImpl(int64_t channels)
      : qk_(register_module("qk",
                            nn::Conv1d(nn::Conv1dOptions(channels, channels / 4, 1).bias(false)))),
        v_(register_module("v", nn::Conv1d(nn::Conv1dOptions(channels, channels, 1)))),
        trans_(register_module("trans", nn::Conv1d(nn::Conv1dOptions(channels, channels, 1)))),
        bn_(register_module("bn", nn::BatchNorm1d(channels))) {}

  torch::Tensor forward(const torch::Tensor& x) {
    auto q = qk_->forward(x);  // (B, C/4, S); shared q/k weights as in PCT
    auto energy = torch::bmm(q.transpose(1, 2), q) / std::sqrt(double(q.size(1)));
    auto attention = torch::softmax(energy, -1);  // (B, S, S)
    attention = attention / (1e-9 + attention.sum(1, /*keepdim=*/true));
    auto x_r = torch::bmm(v_->forward(x), attention);  // (B, C, S)
    return x + torch::relu(bn_->forward(trans_->forward(x - x_r)));
  }

 private:
  nn::Conv1d qk_, v_, trans_;
  nn::BatchNorm1d bn_;
};
TORCH_MODULE(OffsetAttention);

// Sample-and-group: centres by FPS, neighbours by kNN on xyz, shared MLP, max over neighbours.
// features: (B, N, C). Returns new (xyz (B, M, 3), features (B, M, C')).
// centre_index: set to the centres' rows of xyz (B, M) when not null.
std::pair<torch::Tensor, torch::Tensor> SampleAndGroup(const torch::Tensor& xyz,
                                                       const torch::Tensor& features,
                                                       int64_t centres, int64_t k,
                                                       nn::Sequential& mlp,
                                                       torch::Tensor* centre_rows = nullptr) {
  auto centre_index = FarthestPointSample(xyz, centres);
  if (centre_rows) *centre_rows = centre_index;
  auto centre_xyz = GatherPoints(xyz, centre_index);
  auto neighbour_index = KnnIndices(centre_xyz, xyz, k);
  auto centre_features = GatherPoints(features, centre_index);  // (B, M, C)
  auto neighbours = GatherPoints(features, neighbour_index);    // (B, M, k, C)
  auto expanded = centre_features.unsqueeze(2).expand_as(neighbours);
  auto grouped = torch::cat({neighbours - expanded, expanded}, -1);  // (B, M, k, 2C)
  const int64_t b = grouped.size(0), m = grouped.size(1);
  // The MLP as 1x1 convs over all B x M x k neighbours at once, then max over k.
  auto flat = grouped.reshape({b, m * k, -1}).transpose(1, 2);  // (B, 2C, M*k)
  auto out = mlp->forward(flat);                                // (B, C', M*k)
  out = std::get<0>(out.reshape({b, out.size(1), m, k}).max(-1)).transpose(1, 2);
  return {centre_xyz, out.contiguous()};
}

}  // namespace

TrfeNetImpl::TrfeNetImpl(const TrfeNetOptions& o) : options_(o) {
  if (o.num_categories < 1 || o.embed_dim < 1 || o.group2_dim % 4 != 0 ||
      o.group2_centres > o.group1_centres || o.attention_layers < 1 ||
      (o.direction_head && o.rotation_output != RotationOutput::kAxes) ||
      (o.flip_views && !o.pca_input_frame) || o.keypoints < 0 ||
      (o.z_direction && !o.direction_head) || (o.face_aligned_frame && !o.pca_input_frame) ||
      o.part_classes < 0 || (o.part_pooling && o.part_classes == 0)) {
    throw std::invalid_argument("TrfeNet: invalid options: " + DescribeOptions(o));
  }
  embedding_ = register_module("embedding", PointMlp(6, o.embed_dim));
  group1_mlp_ = register_module("group1", PointMlp(2 * o.embed_dim, o.group1_dim));
  group2_mlp_ = register_module("group2", PointMlp(2 * o.group1_dim, o.group2_dim));
  attention_ = register_module("attention", nn::ModuleList());
  for (int64_t i = 0; i < o.attention_layers; ++i) {
    attention_->push_back(OffsetAttention(o.group2_dim));
  }
  fuse_ = register_module(
      "fuse",
      nn::Sequential(
          nn::Conv1d(
              nn::Conv1dOptions(o.attention_layers * o.group2_dim, o.fused_dim, 1).bias(false)),
          nn::BatchNorm1d(o.fused_dim), nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2))));
  if (o.keypoints > 0) {
    keypoint_scores_ =
        register_module("keypoints", nn::Conv1d(nn::Conv1dOptions(o.fused_dim, o.keypoints, 1)));
  }
  if (o.part_classes > 0) {
    part_head_ =
        register_module("parts", nn::Conv1d(nn::Conv1dOptions(o.fused_dim, o.part_classes, 1)));
  }
  auto head = [&](int64_t out) {
    return nn::Sequential(nn::Linear(nn::LinearOptions(FeatureWidth(), o.head_hidden).bias(false)),
                          nn::BatchNorm1d(o.head_hidden), nn::ReLU(), nn::Dropout(o.dropout),
                          nn::Linear(o.head_hidden, out));
  };
  classifier_ = register_module("classifier", head(o.num_categories));
  experts_ = register_module("experts", nn::ModuleList());
  for (int64_t i = 0; i < NumExperts(); ++i) experts_->push_back(head(ExpertWidth()));
}

int64_t TrfeNetImpl::ExpertWidth() const {
  if (options_.rotation_output == RotationOutput::kQuaternion) return 4;
  if (!options_.direction_head) return 6;
  return options_.z_direction ? 9 : 8;
}

torch::Tensor TrfeNetImpl::Encode(const torch::Tensor& cloud) { return EncodeAll(cloud).global; }

TrfeNetImpl::Encoded TrfeNetImpl::EncodeAll(const torch::Tensor& cloud) {
  if (cloud.dim() != 3 || cloud.size(2) != 6 || cloud.size(1) < options_.group1_centres) {
    throw std::invalid_argument(fmt::format("TrfeNet: expected a (batch, >= {}, 6) cloud, got {}",
                                            options_.group1_centres,
                                            fmt::join(cloud.sizes().vec(), " x ")));
  }
  auto xyz = cloud.slice(2, 0, 3).contiguous();
  auto features = embedding_->forward(cloud.transpose(1, 2)).transpose(1, 2);  // (B, N, E)
  torch::Tensor rows1, rows2;
  auto [xyz1, f1] = SampleAndGroup(xyz, features, options_.group1_centres, options_.neighbours,
                                   group1_mlp_, &rows1);
  auto [xyz2, f2] =
      SampleAndGroup(xyz1, f1, options_.group2_centres, options_.neighbours, group2_mlp_, &rows2);
  auto x = f2.transpose(1, 2);  // (B, C, S)
  std::vector<torch::Tensor> layers;
  for (const auto& module : *attention_) {
    x = module->as<OffsetAttention>()->forward(x);
    layers.push_back(x);
  }
  auto fused = fuse_->forward(torch::cat(layers, 1));  // (B, F, S)
  Encoded out;
  out.centre_index = rows1.gather(1, rows2);  // the second centres' rows of the input
  std::vector<torch::Tensor> global = {std::get<0>(fused.max(-1)), fused.mean(-1)};
  const auto centred = xyz2 - xyz2.mean(1, /*keepdim=*/true);  // (B, S, 3)
  if (options_.keypoints > 0) {
    auto weights = torch::softmax(keypoint_scores_->forward(fused), -1);  // (B, H, S)
    global.push_back(torch::bmm(weights, centred).flatten(1));            // (B, 3H)
  }
  if (part_head_) out.part_logits = part_head_->forward(fused);
  if (options_.part_pooling) {
    auto p = torch::softmax(out.part_logits, 1);                            // (B, P, S)
    auto mass = p.sum(-1, /*keepdim=*/true);                                // (B, P, 1)
    global.push_back((torch::bmm(p, centred) / (mass + 1e-6)).flatten(1));  // (B, 3P)
    global.push_back(mass.squeeze(-1) / static_cast<double>(p.size(2)));    // (B, P)
  }
  out.global = torch::cat(global, 1);
  return out;
}

TrfeNetOutput TrfeNetImpl::forward(const torch::Tensor& cloud) {
  Encoded encoded = EncodeAll(cloud);
  const torch::Tensor& global = encoded.global;
  TrfeNetOutput out;
  out.feature = global;
  if (part_head_) {
    out.part_logits = encoded.part_logits;
    out.centre_index = encoded.centre_index;
  }
  out.logits = classifier_->forward(global);
  std::vector<torch::Tensor> raw;
  for (const auto& module : *experts_) {
    raw.push_back(module->as<nn::Sequential>()->forward(global));
  }
  out.raw = torch::stack(raw, 1);
  return out;
}

torch::Tensor GramSchmidt(const torch::Tensor& raw) {
  auto x = torch::nn::functional::normalize(
      raw.slice(1, 0, 3), torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8));
  auto y_raw = raw.slice(1, 3, 6);
  auto y = torch::nn::functional::normalize(
      y_raw - (x * y_raw).sum(1, true) * x,
      torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8));
  return WithZ(x, y);
}

torch::Tensor QuaternionToMatrix(const torch::Tensor& raw) {
  auto q = torch::nn::functional::normalize(
      raw, torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8));
  auto x = q.select(1, 0), y = q.select(1, 1), z = q.select(1, 2), w = q.select(1, 3);
  auto row0 = torch::stack({1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)}, 1);
  auto row1 = torch::stack({2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)}, 1);
  auto row2 = torch::stack({2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}, 1);
  return torch::stack({row0, row1, row2}, 1);
}

namespace {

// -1 where t < 0, else +1 (zero counts as positive, unlike torch::sign).
torch::Tensor SignOrOne(const torch::Tensor& t) {
  return torch::where(t < 0, -torch::ones_like(t), torch::ones_like(t));
}

// +1 or -1 per row of v (B, 3): the sign of its component of largest magnitude.
torch::Tensor CanonicalSign(const torch::Tensor& v) {
  return SignOrOne(v.gather(1, v.abs().argmax(1, /*keepdim=*/true)));  // (B, 1)
}

}  // namespace

torch::Tensor CanonicalAxisSigns(const torch::Tensor& R) {
  auto x = R.select(2, 0), y = R.select(2, 1);
  return WithZ(x * CanonicalSign(x), y * CanonicalSign(y));
}

torch::Tensor CanonicalAxisZ(const torch::Tensor& R) {
  auto z = torch::cross(R.select(2, 0), R.select(2, 1), 1);
  return z * CanonicalSign(z);
}

namespace {

// The joint scores of the four sign pairs of X and Y, (B, 4) in the order (+,+), (-,+), (+,-),
// (-,-): sum of log sigmoid(+-logit) over X, Y and the Z = X x Y the pair gives, Z's logit made
// relative to R's own Z (positive where Z should stay as it is).
torch::Tensor PairScores(const torch::Tensor& R, const torch::Tensor& l) {
  auto x = R.select(2, 0), y = R.select(2, 1);
  auto lx = l.select(1, 0), ly = l.select(1, 1);
  auto lz = l.select(1, 2) * CanonicalSign(torch::cross(x, y, 1)).squeeze(1);
  namespace F = torch::nn::functional;
  const double sx[4] = {1, -1, 1, -1}, sy[4] = {1, 1, -1, -1};
  std::vector<torch::Tensor> scores;
  for (int k = 0; k < 4; ++k) {
    scores.push_back(F::logsigmoid(sx[k] * lx) + F::logsigmoid(sy[k] * ly) +
                     F::logsigmoid(sx[k] * sy[k] * lz));
  }
  return torch::stack(scores, 1);
}

}  // namespace

torch::Tensor ApplyDirections(const torch::Tensor& R, const torch::Tensor& direction_logits) {
  auto x = R.select(2, 0), y = R.select(2, 1);
  if (direction_logits.size(1) == 2) {
    auto sign = SignOrOne(direction_logits);  // (B, 2)
    return WithZ(x * sign.slice(1, 0, 1), y * sign.slice(1, 1, 2));
  }
  auto best = PairScores(R, direction_logits).argmax(1);  // (B)
  auto signs = torch::tensor({1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, -1.0}, R.options())
                   .view({2, 4})
                   .index_select(1, best);  // (2, B)
  return WithZ(x * signs[0].unsqueeze(1), y * signs[1].unsqueeze(1));
}

torch::Tensor DirectionLogOdds(const torch::Tensor& R, const torch::Tensor& direction_logits) {
  if (direction_logits.size(1) == 2) return direction_logits;
  // Normalising the pair scores gives the joint posterior; an axis's marginal log-odds is the
  // log-sum-exp over the pairs where it is positive minus the one over those where it is not.
  auto s = PairScores(R, direction_logits);
  auto pick = [&](int64_t a, int64_t b) {
    return torch::logsumexp(s.index_select(1, torch::tensor({a, b}, torch::kLong)), 1);
  };
  return torch::stack({pick(0, 2) - pick(1, 3), pick(0, 1) - pick(2, 3)}, 1);
}

torch::Tensor SelectExpert(const TrfeNetImpl& net, const torch::Tensor& raw,
                           const torch::Tensor& expert) {
  const int64_t b = raw.size(0);
  return net.NumExperts() == 1 ? raw.select(1, 0)
                               : raw.index({torch::arange(b, torch::kLong), expert});
}

torch::Tensor ExpertAxes(const TrfeNetImpl& net, const torch::Tensor& chosen) {
  if (net.options().rotation_output == RotationOutput::kQuaternion) {
    return QuaternionToMatrix(chosen);
  }
  auto R = GramSchmidt(chosen.slice(1, 0, 6));
  return net.options().direction_head ? CanonicalAxisSigns(R) : R;
}

torch::Tensor ExpertRotations(const TrfeNetImpl& net, const torch::Tensor& raw,
                              const torch::Tensor& expert) {
  auto chosen = SelectExpert(net, raw, expert);
  auto R = ExpertAxes(net, chosen);
  return net.options().direction_head ? ApplyDirections(R, chosen.slice(1, 6, net.ExpertWidth()))
                                      : R;
}

torch::Tensor DirectionStrengths(const TrfeNetImpl& net, const torch::Tensor& raw,
                                 const torch::Tensor& expert) {
  auto chosen = SelectExpert(net, raw, expert);
  return DirectionLogOdds(ExpertAxes(net, chosen), chosen.slice(1, 6, net.ExpertWidth())).abs();
}

torch::Tensor EncodeOptions(const TrfeNetOptions& o) {
  return torch::tensor(std::vector<int64_t>{8,
                                            o.num_categories,
                                            o.embed_dim,
                                            o.group1_dim,
                                            o.group2_dim,
                                            o.group1_centres,
                                            o.group2_centres,
                                            o.neighbours,
                                            o.attention_layers,
                                            o.fused_dim,
                                            o.head_hidden,
                                            static_cast<int64_t>(std::lround(o.dropout * 1000)),
                                            o.two_stage ? 1 : 0,
                                            o.rotation_output == RotationOutput::kAxes ? 0 : 1,
                                            o.pca_input_frame ? 1 : 0,
                                            o.direction_head ? 1 : 0,
                                            o.flip_views ? 1 : 0,
                                            o.keypoints,
                                            o.z_direction ? 1 : 0,
                                            o.face_aligned_frame ? 1 : 0,
                                            o.part_classes,
                                            o.part_pooling ? 1 : 0});
}

TrfeNetOptions DecodeOptions(const torch::Tensor& encoded) {
  // Version 1 (15 fields) predates the direction head; version 2 adds it as field 15, version 3
  // the flip views as field 16, version 4 the keypoints as field 17, version 5 the Z direction as
  // field 18, version 6 the face-aligned input frame as field 19, version 7 the part head's
  // classes as field 20, version 8 the part pooling as field 21.
  auto v = encoded.to(torch::kLong).contiguous();
  const int64_t version = v.dim() == 1 && v.size(0) > 0 ? v[0].item<int64_t>() : 0;
  if (!(version >= 1 && version <= 8 && v.size(0) == 14 + version)) {
    throw std::runtime_error("TRFE weights: unknown options record (version or size)");
  }
  auto at = [&](int i) { return v[i].item<int64_t>(); };
  TrfeNetOptions o;
  o.num_categories = at(1);
  o.embed_dim = at(2);
  o.group1_dim = at(3);
  o.group2_dim = at(4);
  o.group1_centres = at(5);
  o.group2_centres = at(6);
  o.neighbours = at(7);
  o.attention_layers = at(8);
  o.fused_dim = at(9);
  o.head_hidden = at(10);
  o.dropout = at(11) / 1000.0;
  o.two_stage = at(12) != 0;
  o.rotation_output = at(13) == 0 ? RotationOutput::kAxes : RotationOutput::kQuaternion;
  o.pca_input_frame = at(14) != 0;
  o.direction_head = version >= 2 && at(15) != 0;
  o.flip_views = version >= 3 && at(16) != 0;
  o.keypoints = version >= 4 ? at(17) : 0;
  o.z_direction = version >= 5 && at(18) != 0;
  o.face_aligned_frame = version >= 6 && at(19) != 0;
  o.part_classes = version >= 7 ? at(20) : 0;
  o.part_pooling = version >= 8 && at(21) != 0;
  return o;
}

std::string DescribeOptions(const TrfeNetOptions& o) {
  return fmt::format(
      "categories {}, embed {}, group {}x{} -> {}x{}, k {}, attention {}x{}, fused {}, head {}, "
      "{}, {} output{}, {} input frame{}{}{}",
      o.num_categories, o.embed_dim, o.group1_centres, o.group1_dim, o.group2_centres, o.group2_dim,
      o.neighbours, o.attention_layers, o.group2_dim, o.fused_dim, o.head_hidden,
      o.two_stage ? "one expert per category" : "one shared regressor",
      o.rotation_output == RotationOutput::kAxes ? "X/Y" : "quaternion",
      o.direction_head ? (o.z_direction ? " with direction head (X, Y, Z)" : " with direction head")
                       : "",
      o.pca_input_frame ? (o.face_aligned_frame ? "face-aligned principal-axes" : "principal-axes")
                        : "raw",
      o.flip_views ? " with flip views" : "",
      o.keypoints > 0 ? fmt::format(", {} keypoints", o.keypoints) : "",
      o.part_classes > 0 ? fmt::format(", part head ({} parts{})", o.part_classes,
                                       o.part_pooling ? ", pooled" : "")
                         : "");
}

}  // namespace ncslam::trfe
