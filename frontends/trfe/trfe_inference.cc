#include "frontends/trfe/trfe_inference.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "frontends/trfe/trfe_categories.h"

namespace ncslam::trfe {

torch::Tensor StackInput(const std::vector<CloudMatrix6f>& clouds, bool pca_input_frame,
                         std::vector<Eigen::Matrix3d>* R_cloud_input) {
  if (clouds.empty()) throw std::invalid_argument("TRFE: empty batch");
  const int64_t n = clouds.front().rows();
  auto batch = torch::empty({static_cast<int64_t>(clouds.size()), n, 6}, torch::kFloat);
  R_cloud_input->assign(clouds.size(), Eigen::Matrix3d::Identity());
  for (size_t b = 0; b < clouds.size(); ++b) {
    if (clouds[b].rows() != n) throw std::invalid_argument("TRFE: clouds of different sizes");
    CloudMatrix6f input = clouds[b];
    if (pca_input_frame) {
      (*R_cloud_input)[b] = PrincipalAxes(clouds[b]);
      input = RotateCloud(clouds[b], (*R_cloud_input)[b]);
    }
    std::memcpy(batch[b].data_ptr<float>(), input.data(), sizeof(float) * n * 6);
  }
  return batch;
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

std::vector<TrfePrediction> PredictBatch(TrfeNetImpl& net,
                                         const std::vector<CloudMatrix6f>& clouds) {
  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  net.eval();
  std::vector<Eigen::Matrix3d> R_cloud_input;
  auto input = StackInput(clouds, net.options().pca_input_frame, &R_cloud_input);
  auto output = net.forward(input);
  auto probabilities = torch::softmax(output.logits, 1).to(torch::kDouble).contiguous();
  auto category = output.logits.argmax(1);
  auto R_input = ToMatrices(ExpertRotations(net, output.raw, category));
  // The probability of each chosen direction, sigmoid(|logit|), per sample and axis.
  torch::Tensor direction_probability;
  if (net.options().direction_head) {
    direction_probability =
        torch::sigmoid(SelectExpert(net, output.raw, category).slice(1, 6, 8).abs())
            .to(torch::kDouble)
            .contiguous();
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      double(clouds.size());
  std::vector<TrfePrediction> out(clouds.size());
  for (size_t b = 0; b < clouds.size(); ++b) {
    TrfePrediction& p = out[b];
    p.category = static_cast<int>(category[b].item<int64_t>());
    p.category_name = CategoryName(p.category);
    for (int64_t c = 0; c < probabilities.size(1); ++c) {
      p.probabilities.push_back(probabilities[b][c].item<double>());
    }
    p.confidence = p.probabilities[p.category];
    for (int axis = 0; axis < 2 && direction_probability.defined(); ++axis) {
      if (DefinesDirection(p.category, axis)) {
        p.direction_confidence *= direction_probability[b][axis].item<double>();
      }
    }
    p.R_cloud_trf = R_cloud_input[b] * R_input[b];
    p.milliseconds = ms;
  }
  return out;
}

}  // namespace ncslam::trfe
