#include "ncslam/frontends/trfe/trfe_inference.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_views.h"

namespace ncslam::trfe {

InputFrame InputFrameOf(const TrfeNetOptions& options) {
  if (!options.pca_input_frame) return InputFrame::kRaw;
  return options.face_aligned_frame ? InputFrame::kFaceAligned : InputFrame::kPrincipalAxes;
}

torch::Tensor StackInput(const std::vector<CloudMatrix6f>& clouds, InputFrame frame,
                         std::vector<Eigen::Matrix3d>* R_cloud_input,
                         const std::vector<int>& flips) {
  if (clouds.empty()) throw std::invalid_argument("TRFE: empty batch");
  if (!flips.empty() && flips.size() != clouds.size()) {
    throw std::invalid_argument("TRFE: one flip per cloud expected");
  }
  const int64_t n = clouds.front().rows();
  auto batch = torch::empty({static_cast<int64_t>(clouds.size()), n, 6}, torch::kFloat);
  R_cloud_input->assign(clouds.size(), Eigen::Matrix3d::Identity());
  for (size_t b = 0; b < clouds.size(); ++b) {
    if (clouds[b].rows() != n) throw std::invalid_argument("TRFE: clouds of different sizes");
    CloudMatrix6f input = clouds[b];
    if (frame != InputFrame::kRaw) {
      (*R_cloud_input)[b] =
          frame == InputFrame::kFaceAligned ? FaceAlignedAxes(clouds[b]) : PrincipalAxes(clouds[b]);
      if (!flips.empty()) (*R_cloud_input)[b] *= PrincipalAxesFlip(flips[b]);
      input = RotateCloud(clouds[b], (*R_cloud_input)[b]);
    }
    std::memcpy(batch[b].data_ptr<float>(), input.data(), sizeof(float) * n * 6);
  }
  return batch;
}

OriginInput MakeOriginInput(const CloudMatrix6f& cloud, const Eigen::Matrix3d& R_cloud_input,
                            const torch::Tensor& encoded, int64_t row) {
  const torch::Tensor f = encoded[row].to(torch::kDouble).contiguous();
  OriginInput input;
  input.geometry = MakeOriginGeometry(RotateCloud(cloud, R_cloud_input));
  input.features = OriginFeatures(
      Eigen::Map<const Eigen::VectorXd>(f.data_ptr<double>(), f.numel()), input.geometry);
  return input;
}

std::vector<Eigen::Matrix3d> ToMatrices(const torch::Tensor& R) {
  auto r = R.to(torch::kDouble).contiguous();
  std::vector<Eigen::Matrix3d> out(r.size(0));
  auto a = r.accessor<double, 3>();
  for (int64_t b = 0; b < r.size(0); ++b) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out[b](i, j) = a[b][i][j];
    }
  }
  return out;
}

int DefaultViews(const TrfeNetOptions& options) { return options.flip_views ? 4 : 1; }

int ResolveViews(const TrfeNetOptions& options, int views) {
  const int used = views == 0 ? DefaultViews(options) : views;
  if (used < 1 || used > 4 || (used > 1 && !options.pca_input_frame)) {
    throw std::invalid_argument(
        "TRFE: " + std::to_string(views) +
        " views asked for; views must be 1..4 (the principal-axes flips), and 1 for a network "
        "without the principal-axes input frame");
  }
  return used;
}

std::string DescribeWithViews(const TrfeNetOptions& options, int views) {
  const int used = ResolveViews(options, views);
  return DescribeOptions(options) + "; " + std::to_string(used) + (used > 1 ? " views" : " view");
}

std::string DescribeMembers(const std::vector<TrfeNetImpl*>& nets, int views) {
  std::string members;
  for (const TrfeNetImpl* net : nets) {
    members += (members.empty() ? "" : " | ") + DescribeWithViews(net->options(), views);
  }
  if (nets.size() <= 1) return members;
  return "ensemble of " + std::to_string(nets.size()) + " networks: " + members;
}

namespace {

// One member network's outputs for a batch, each cloud seen in `views` inputs (row b * views + v:
// the cloud in its principal axes turned by flip v).
struct MemberOutput {
  int views = 1;
  std::vector<Eigen::Matrix3d> R_cloud_input;
  TrfeNetOutput output;
  torch::Tensor probabilities;  // (B, categories), averaged over the views
};

MemberOutput RunMember(TrfeNetImpl& net, const std::vector<CloudMatrix6f>& clouds, int views) {
  MemberOutput m;
  m.views = ResolveViews(net.options(), views);
  net.eval();
  std::vector<CloudMatrix6f> inputs;
  std::vector<int> flips;
  for (const CloudMatrix6f& cloud : clouds) {
    for (int v = 0; v < m.views; ++v) inputs.push_back(cloud), flips.push_back(v);
  }
  auto input = StackInput(inputs, InputFrameOf(net.options()), &m.R_cloud_input,
                          m.views > 1 ? flips : std::vector<int>{});
  m.output = net.forward(input);
  const int64_t batch = static_cast<int64_t>(clouds.size());
  m.probabilities = torch::softmax(m.output.logits, 1).view({batch, m.views, -1}).mean(1);
  return m;
}

}  // namespace

std::vector<TrfePrediction> PredictBatch(TrfeNetImpl& net, const std::vector<CloudMatrix6f>& clouds,
                                         int views) {
  return PredictEnsemble({&net}, clouds, views);
}

std::vector<TrfePrediction> PredictEnsemble(const std::vector<TrfeNetImpl*>& nets,
                                            const std::vector<CloudMatrix6f>& clouds, int views) {
  if (nets.empty()) throw std::invalid_argument("TRFE: no network");
  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  std::vector<MemberOutput> members;
  for (TrfeNetImpl* net : nets) {
    members.push_back(RunMember(*net, clouds, views));
    if (members.back().probabilities.size(1) != members.front().probabilities.size(1)) {
      throw std::invalid_argument("TRFE: ensemble members with different categories");
    }
  }
  const int64_t batch = static_cast<int64_t>(clouds.size());
  // The classifier's probabilities averaged over the views and the members; every view of every
  // member then uses the expert of the category chosen from them.
  auto probabilities = members.front().probabilities.clone();
  for (size_t i = 1; i < members.size(); ++i) probabilities += members[i].probabilities;
  probabilities /= double(members.size());
  auto category = probabilities.argmax(1);
  std::vector<std::vector<TrfeView>> cloud_views(clouds.size());
  std::vector<Eigen::Vector3d> origin_sum(clouds.size(), Eigen::Vector3d::Zero());
  int origin_members = 0;
  bool direction_head = true;
  for (size_t i = 0; i < members.size(); ++i) {
    const TrfeNetImpl& net = *nets[i];
    const MemberOutput& m = members[i];
    // Each view's answer from the chosen category's expert, and the nosym expert's answer for
    // what that category leaves open (trfe_views.h).
    auto view_category = category.repeat_interleave(m.views);
    auto open_expert = torch::full_like(view_category, kNoSymmetry);
    const auto R_input = ToMatrices(ExpertRotations(net, m.output.raw, view_category));
    const auto R_open = ToMatrices(ExpertRotations(net, m.output.raw, open_expert));
    torch::Tensor strength, open_strength;  // |direction logit| per view and axis
    if (net.options().direction_head) {
      auto magnitude = [&](const torch::Tensor& expert) {
        return DirectionStrengths(net, m.output.raw, expert).to(torch::kDouble).contiguous();
      };
      strength = magnitude(view_category);
      open_strength = magnitude(open_expert);
    }
    direction_head = direction_head && strength.defined();
    if (!net.origin_regressor().empty()) {
      // The learned origin from each cloud's first view, with the chosen category's weights.
      ++origin_members;
      for (int64_t b = 0; b < batch; ++b) {
        const int64_t row = b * m.views;
        const Eigen::Matrix3d& R_cloud_input = m.R_cloud_input[row];
        const OriginInput in = MakeOriginInput(clouds[b], R_cloud_input, m.output.feature, row);
        origin_sum[b] += R_cloud_input * net.origin_regressor().Predict(
                                             static_cast<int>(category[b].item<int64_t>()),
                                             in.features, in.geometry);
      }
    }
    for (int64_t b = 0; b < batch; ++b) {
      for (int v = 0; v < m.views; ++v) {
        const int64_t row = b * m.views + v;
        TrfeView view;
        view.R_cloud_trf = m.R_cloud_input[row] * R_input[row];
        view.R_open = m.R_cloud_input[row] * R_open[row];
        for (int axis = 0; axis < 2 && strength.defined(); ++axis) {
          view.direction_strength[axis] = strength[row][axis].item<double>();
          view.open_strength[axis] = open_strength[row][axis].item<double>();
        }
        cloud_views[b].push_back(view);
      }
    }
  }
  probabilities = probabilities.to(torch::kDouble).contiguous();
  std::vector<TrfePrediction> out(clouds.size());
  for (int64_t b = 0; b < batch; ++b) {
    TrfePrediction& p = out[b];
    p.category = static_cast<int>(category[b].item<int64_t>());
    p.category_name = CategoryName(p.category);
    for (int64_t c = 0; c < probabilities.size(1); ++c) {
      p.probabilities.push_back(probabilities[b][c].item<double>());
    }
    p.confidence = p.probabilities[p.category];
    if (origin_members > 0) {
      p.has_origin = true;
      p.origin = origin_sum[b] / static_cast<double>(origin_members);
    }
    const MemberOutput& first = members.front();
    if (first.output.part_logits.defined()) {
      // The centres are rows of the cloud as given here: the input frame only rotated a copy.
      const int64_t row = b * first.views;
      const torch::Tensor part = first.output.part_logits[row].argmax(0).contiguous();  // (S)
      const torch::Tensor index = first.output.centre_index[row].contiguous();          // (S)
      const auto part_of = part.accessor<int64_t, 1>();
      const auto source = index.accessor<int64_t, 1>();
      for (int64_t s = 0; s < index.size(0); ++s) {
        p.centres.push_back(clouds[b].block<1, 3>(source[s], 0).transpose().cast<double>());
        p.centre_part.push_back(static_cast<int>(part_of[s]));
      }
    }
    const TrfeCombinedView combined = CombineViews(cloud_views[b], p.category);
    p.R_cloud_trf = combined.R_cloud_trf;
    for (int axis = 0; axis < 2 && direction_head; ++axis) {
      if (DefinesDirection(p.category, axis)) {
        p.direction_confidence *= combined.direction_probability[axis];
      }
    }
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      double(clouds.size());
  for (TrfePrediction& p : out) p.milliseconds = ms;
  return out;
}

}  // namespace ncslam::trfe
