#include "ncslam/training/trfe_trainer.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/training/trfe_evaluation.h"
#include "ncslam/training/trfe_train_state.h"

namespace ncslam::trfe {
namespace {

void Validate(const TrfeTrainOptions& o) {
  if (o.train_shapes_per_category < 1 || o.validation_shapes_per_category < 1 ||
      o.validation_clouds_per_shape < 1 || o.pretrain_epochs < 0 || o.epochs < 0 ||
      o.pretrain_epochs + o.epochs < 1 || o.batch_size < 2 || !(o.learning_rate > 0) ||
      o.weight_decay < 0 || o.threads < 1 || o.max_steps_per_epoch < 0 ||
      !(o.rendered_share >= 0.0 && o.rendered_share <= 1.0) || o.rendered_clouds_per_shape < 1) {
    throw std::invalid_argument(
        "trfe train: shapes, clouds, batch size (>= 2), epochs, learning rate, threads and "
        "rendered clouds per shape must be positive, the rendered share in [0, 1]");
  }
  if (o.resume && o.checkpoint.empty()) {
    throw std::invalid_argument("trfe train: resuming needs the weights file (the checkpoint)");
  }
  o.cloud.Validate();
  if (o.rendered_share > 0.0) o.render.Validate();
  o.selection.Validate();
}

sim::TrfeShapeSelection ValidationSelection(const sim::TrfeShapeSelection& training) {
  sim::TrfeShapeSelection validation;
  validation.excluded_families = training.excluded_families;
  validation.only_families = training.only_families;
  return validation;
}

torch::Tensor Rows(const std::vector<Eigen::Vector3d>& v) {
  auto t = torch::empty({static_cast<int64_t>(v.size()), 3}, torch::kFloat);
  for (size_t i = 0; i < v.size(); ++i) {
    for (int j = 0; j < 3; ++j) t[i][j] = static_cast<float>(v[i][j]);
  }
  return t;
}

}  // namespace

TrfeTargets MakeTargets(const std::vector<sim::TrfeCloud>& clouds,
                        const std::vector<Eigen::Matrix3d>& R_cloud_input) {
  std::vector<Eigen::Vector3d> x, y;
  std::vector<int64_t> category;
  for (size_t i = 0; i < clouds.size(); ++i) {
    const Eigen::Matrix3d R_input_trf = R_cloud_input[i].transpose() * clouds[i].R_cloud_trf;
    x.push_back(R_input_trf.col(0));
    y.push_back(R_input_trf.col(1));
    category.push_back(static_cast<int64_t>(clouds[i].category));
  }
  TrfeTargets targets{torch::tensor(category, torch::kLong), Rows(x), Rows(y), {}};
  const bool any_part = std::any_of(clouds.begin(), clouds.end(),
                                    [](const sim::TrfeCloud& c) { return !c.part.empty(); });
  if (any_part) {
    const int64_t n = clouds.front().points_normals.rows();
    targets.part = torch::full({static_cast<int64_t>(clouds.size()), n}, -1, torch::kLong);
    auto a = targets.part.accessor<int64_t, 2>();
    for (size_t i = 0; i < clouds.size(); ++i) {
      if (clouds[i].part.empty()) continue;
      if (static_cast<int64_t>(clouds[i].part.size()) != n) {
        throw std::invalid_argument("MakeTargets: cloud '" + clouds[i].shape_name + "' has " +
                                    std::to_string(clouds[i].part.size()) + " part labels for " +
                                    std::to_string(n) + " rows");
      }
      for (int64_t r = 0; r < n; ++r) a[i][r] = clouds[i].part[r];
    }
  }
  return targets;
}

TrfeNet TrainTrfeNet(const TrfeTrainOptions& o, const TrfeTrainCallbacks& callbacks) {
  Validate(o);
  torch::set_num_threads(o.threads);
  torch::manual_seed(o.seed);
  TrfeNetOptions net_options = o.net;
  net_options.num_categories = kNumCategories;
  TrfeNet net(net_options);

  // Shapes are built once (a few ms each); clouds are drawn from them every epoch.
  const std::vector<sim::TrfeShape> shapes =
      MakeTrfeShapes(sim::TrfeSplit::kTrain, o.train_shapes_per_category, o.selection, o.shape);
  sim::TrfeCloudOptions validation_cloud = o.cloud;
  validation_cloud.augment = false;
  const std::vector<sim::TrfeCloud> validation = MakeTrfeClouds(
      sim::TrfeSplit::kValidation, o.validation_shapes_per_category, o.validation_clouds_per_shape,
      validation_cloud, o.seed + 7, ValidationSelection(o.selection), o.shape);

  std::vector<std::vector<TrfeMergedCloud>> rendered;
  if (o.rendered_share > 0.0) {
    rendered = RenderMergedClouds(shapes, o.rendered_clouds_per_shape, o.render, o.seed + 11,
                                  o.threads, callbacks.on_render);
  }

  torch::optim::Adam optimizer(
      net->parameters(), torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay));
  TrainProgress progress;
  progress.rng.seed(o.seed);
  progress.order.resize(shapes.size());
  std::iota(progress.order.begin(), progress.order.end(), 0);
  std::mt19937_64& rng = progress.rng;
  std::vector<size_t>& order = progress.order;
  const std::filesystem::path state =
      o.checkpoint.empty() ? std::filesystem::path() : TrainStatePath(o.checkpoint);
  if (o.resume && std::filesystem::exists(state)) {
    LoadTrainState(state, o.fingerprint, net, optimizer, progress);
    if (progress.epochs_done < 0 || progress.epochs_done > o.pretrain_epochs + o.epochs) {
      throw std::runtime_error(state.string() + ": holds " + std::to_string(progress.epochs_done) +
                               " epochs done, not 0 to " +
                               std::to_string(o.pretrain_epochs + o.epochs));
    }
    if (callbacks.on_resume) callbacks.on_resume(progress.epochs_done);
  }
  const int total_epochs = o.pretrain_epochs + o.epochs;
  for (int epoch = progress.epochs_done + 1; epoch <= total_epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    const bool pretraining = epoch <= o.pretrain_epochs;
    double lr = o.learning_rate;
    if (!pretraining && o.epochs > 1) {
      const double progress = double(epoch - o.pretrain_epochs - 1) / double(o.epochs - 1);
      const double f = o.final_learning_rate_fraction;
      lr = o.learning_rate * (f + (1 - f) * 0.5 * (1 + std::cos(M_PI * progress)));
    }
    for (auto& group : optimizer.param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
    std::shuffle(order.begin(), order.end(), rng);
    int steps = static_cast<int>(order.size() / o.batch_size);
    if (o.max_steps_per_epoch > 0) steps = std::min(steps, o.max_steps_per_epoch);
    TrfeEpochReport report;
    report.epoch = epoch;
    report.total_epochs = total_epochs;
    report.pretraining = pretraining;
    report.steps = steps;
    report.learning_rate = lr;
    net->train();
    for (int step = 0; step < steps; ++step) {
      std::vector<sim::TrfeCloud> batch(o.batch_size);
      const std::uint64_t batch_seed = rng();
      at::parallel_for(0, o.batch_size, 1, [&](int64_t begin, int64_t end) {
        for (int64_t i = begin; i < end; ++i) {
          const size_t shape = order[step * o.batch_size + i];
          // The rendered or sampled choice and the bank entry from the cloud's own seed.
          std::mt19937_64 pick(batch_seed + i);
          if (!rendered.empty() && sim::TrfeUniform(pick) < o.rendered_share) {
            const auto& bank = rendered[shape];
            batch[i] =
                ToTrfeCloud(bank[pick() % bank.size()], shapes[shape], o.cloud.num_points, pick());
          } else {
            batch[i] = sim::MakeTrfeCloud(shapes[shape], o.cloud, batch_seed + i);
          }
        }
      });
      std::vector<CloudMatrix6f> clouds;
      for (const auto& c : batch) clouds.push_back(c.points_normals);
      std::vector<int> flips;  // a random principal-axes flip per cloud (flip views)
      for (size_t i = 0; i < clouds.size() && net_options.flip_views; ++i) {
        flips.push_back(static_cast<int>(rng() % 4));
      }
      std::vector<Eigen::Matrix3d> R_cloud_input;
      auto input = StackInput(clouds, InputFrameOf(net_options), &R_cloud_input, flips);
      const TrfeTargets targets = MakeTargets(batch, R_cloud_input);
      auto output = net->forward(input);
      TrfeLoss loss = ComputeTrfeLoss(*net, output, targets, o.loss);
      // Pre-training trains the encoder on the categories (and, with the part head, the parts).
      torch::Tensor objective =
          pretraining ? loss.classification + o.loss.part_weight * loss.part : loss.total;
      optimizer.zero_grad();
      objective.backward();
      optimizer.step();
      report.train_loss += objective.item<double>() / steps;
      report.train_regression += loss.regression.item<double>() / steps;
      report.train_classification += loss.classification.item<double>() / steps;
      report.train_direction += loss.direction.item<double>() / steps;
      report.train_part += loss.part.item<double>() / steps;
      if (callbacks.on_step) callbacks.on_step(step + 1, steps);
    }
    const TrfeScores scores = EvaluateTrfeNet(*net, validation);
    report.validation_accuracy = scores.all.accuracy;
    report.validation_error_deg = scores.all.mean_error_deg;
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.epochs_done = epoch;
    if (!o.checkpoint.empty()) {
      SaveTrfeWeights(net, o.checkpoint);
      SaveTrainState(state, net, optimizer, progress, o.fingerprint);
    }
    if (callbacks.on_epoch) callbacks.on_epoch(report);
  }
  net->eval();
  if (!o.checkpoint.empty()) {
    std::error_code ec;
    std::filesystem::remove(state, ec);
  }
  return net;
}

}  // namespace ncslam::trfe
