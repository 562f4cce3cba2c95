#include "ncslam/training/trfe_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/training/trfe_evaluation.h"
#include "ncslam/training/trfe_train_state.h"
#include "tests/file_test_util.h"
#include "tests/training/tiny_training.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

using test::TinyRun;

TEST(TrainTrfeNet, ATinyRunFiresTheCallbacksReportsEachEpochAndWritesCheckpoints) {
  test::ScopedTempDir temp;
  TrfeTrainOptions options = TinyRun();
  options.checkpoint = temp.path() / "checkpoint.pt";
  std::vector<TrfeEpochReport> reports;
  std::vector<int> steps_seen;
  TrfeTrainCallbacks callbacks;
  callbacks.on_step = [&](int step, int steps) {
    EXPECT_EQ(steps, 6);
    steps_seen.push_back(step);
  };
  callbacks.on_epoch = [&](const TrfeEpochReport& report) {
    reports.push_back(report);
    // Written before the callback, after every epoch.
    EXPECT_TRUE(std::filesystem::is_regular_file(options.checkpoint)) << report.epoch;
  };
  TrfeNet net = TrainTrfeNet(options, callbacks);
  EXPECT_FALSE(net->is_training());

  ASSERT_EQ(reports.size(), 4u);
  ASSERT_EQ(steps_seen.size(), 24u);
  for (size_t i = 0; i < steps_seen.size(); ++i) EXPECT_EQ(steps_seen[i], int(i % 6) + 1);
  for (int e = 0; e < 4; ++e) {
    const TrfeEpochReport& r = reports[e];
    SCOPED_TRACE("epoch " + std::to_string(r.epoch));
    EXPECT_EQ(r.epoch, e + 1);
    EXPECT_EQ(r.total_epochs, 4);
    EXPECT_EQ(r.pretraining, e == 0);
    EXPECT_EQ(r.steps, 6);
    EXPECT_TRUE(std::isfinite(r.train_loss) && r.train_loss > 0);
    EXPECT_TRUE(std::isfinite(r.train_regression) && std::isfinite(r.train_classification));
    EXPECT_TRUE(std::isfinite(r.validation_error_deg));
    EXPECT_GE(r.validation_error_deg, 0.0);
    EXPECT_LE(r.validation_error_deg, 180.0);
    EXPECT_GE(r.validation_accuracy, 0.0);
    EXPECT_LE(r.validation_accuracy, 1.0);
    EXPECT_GT(r.seconds, 0.0);
  }
  // Pre-training optimises the classification alone; fine-tuning eq. 16.
  EXPECT_DOUBLE_EQ(reports[0].train_loss, reports[0].train_classification);
  EXPECT_NEAR(reports[1].train_loss,
              reports[1].train_regression +
                  options.loss.direction_weight * reports[1].train_direction +
                  options.loss.classification_weight * reports[1].train_classification,
              1e-6);
  EXPECT_GT(reports[1].train_direction, 0.0);
  // Constant rate in pre-training, then the cosine from the rate down to its final fraction.
  EXPECT_DOUBLE_EQ(reports[0].learning_rate, options.learning_rate);
  EXPECT_DOUBLE_EQ(reports[1].learning_rate, options.learning_rate);
  EXPECT_NEAR(reports[2].learning_rate,
              options.learning_rate * (1 + options.final_learning_rate_fraction) / 2, 1e-12);
  EXPECT_NEAR(reports[3].learning_rate,
              options.learning_rate * options.final_learning_rate_fraction, 1e-12);
  // The last checkpoint is the returned network.
  TrfeNet loaded = LoadTrfeWeights(options.checkpoint);
  torch::NoGradGuard no_grad;
  auto cloud = torch::randn({2, 256, 6});
  EXPECT_TRUE(torch::equal(loaded->forward(cloud).raw, net->forward(cloud).raw));
}

// Fresh rotations and augmentations every epoch make one epoch's loss noisy (the last of the
// tiny run above is below its first fine-tuning epoch's for only 4 of 6 seeds), so this run is
// longer and compares three-epoch means: 15 fine-tuning epochs of 12 steps (about 1.5 s; the
// late mean was 0.81-0.92 of the early one over seeds 1-9). Learning at all also checks that
// the targets are expressed in the network's input frame.
TEST(TrainTrfeNet, TheLossFallsOverAShortRun) {
  TrfeTrainOptions options = TinyRun();
  options.train_shapes_per_category = 16;
  options.max_steps_per_epoch = 12;
  options.epochs = 15;
  std::vector<double> loss;
  TrfeTrainCallbacks callbacks;
  callbacks.on_epoch = [&](const TrfeEpochReport& r) {
    if (!r.pretraining) loss.push_back(r.train_loss);
  };
  TrainTrfeNet(options, callbacks);
  ASSERT_EQ(loss.size(), 15u);
  const double early = (loss[0] + loss[1] + loss[2]) / 3.0;
  const double late = (loss[12] + loss[13] + loss[14]) / 3.0;
  EXPECT_LT(late, 0.95 * early) << "early " << early << ", late " << late;
}

// With the part head the training reports the part loss in every epoch, pre-training
// included (that it can learn the parts: APartHeadOverfitsThePartsOfAFixedBatch below; the tiny
// run's per-part-balanced loss falls only to 0.93-0.95 of its start over 12 epochs, too little to
// tell from noise).
TEST(TrainTrfeNet, APartHeadIsTrainedAndReported) {
  TrfeTrainOptions options = TinyRun();
  options.net.part_classes = sim::kNumSpacecraftParts;
  options.loss.part_weight = 1.0;
  int epochs = 0;
  TrfeTrainCallbacks callbacks;
  callbacks.on_epoch = [&](const TrfeEpochReport& r) {
    EXPECT_GT(r.train_part, 0.0) << "epoch " << r.epoch;
    EXPECT_TRUE(std::isfinite(r.train_part)) << "epoch " << r.epoch;
    ++epochs;
  };
  TrfeNet net = TrainTrfeNet(options, callbacks);
  EXPECT_EQ(epochs, 4);
  EXPECT_EQ(net->options().part_classes, sim::kNumSpacecraftParts);
}

// Flip views turn each training cloud by a random principal-axes flip: the same seed then
// trains on other inputs (other weights), and the weights file records the option so that
// inference uses the four views.
TEST(TrainTrfeNet, FlipViewsChangeTheInputsAndAreRecordedInTheWeights) {
  test::ScopedTempDir temp;
  TrfeTrainOptions plain = TinyRun();
  plain.epochs = 1;
  TrfeTrainOptions flipped = plain;
  flipped.net.flip_views = true;
  flipped.checkpoint = temp.path() / "flipped.pt";
  TrfeNet a = TrainTrfeNet(plain);
  TrfeNet b = TrainTrfeNet(flipped);
  TrfeNet again = TrainTrfeNet(plain);
  torch::NoGradGuard no_grad;
  auto cloud = torch::randn({2, 256, 6});
  EXPECT_TRUE(torch::equal(a->forward(cloud).raw, again->forward(cloud).raw));  // seeded
  EXPECT_FALSE(torch::allclose(a->forward(cloud).raw, b->forward(cloud).raw));
  const TrfeNet loaded = LoadTrfeWeights(flipped.checkpoint);
  EXPECT_TRUE(loaded->options().flip_views);
  EXPECT_EQ(DefaultViews(loaded->options()), 4);
}

// Rendered clouds: a bank of every training shape is rendered once, before the first epoch, and
// a share of the training clouds comes from it: the same seed then trains other weights.
TEST(TrainTrfeNet, RenderedCloudsAreRenderedOnceAndChangeTheTraining) {
  TrfeTrainOptions plain = TinyRun();
  plain.epochs = 1;
  TrfeTrainOptions rendered = plain;
  rendered.rendered_share = 1.0;
  rendered.rendered_clouds_per_shape = 2;
  rendered.render.width = 160, rendered.render.height = 120;
  rendered.render.max_keyframes = 3;
  std::vector<std::pair<int, int>> progress;
  TrfeTrainCallbacks callbacks;
  callbacks.on_render = [&](int done, int total) { progress.emplace_back(done, total); };
  int epochs = 0;
  callbacks.on_epoch = [&](const TrfeEpochReport&) {
    EXPECT_EQ(progress.size(), 32u) << "every shape rendered before the first epoch";
    ++epochs;
  };
  TrfeNet a = TrainTrfeNet(plain);
  TrfeNet b = TrainTrfeNet(rendered, callbacks);
  EXPECT_EQ(epochs, 2);
  ASSERT_EQ(progress.size(), 32u);  // 8 shapes x 4 categories
  EXPECT_EQ(progress.back(), std::make_pair(32, 32));
  torch::NoGradGuard no_grad;
  auto cloud = torch::randn({2, 256, 6});
  EXPECT_FALSE(torch::allclose(a->forward(cloud).raw, b->forward(cloud).raw));
}

// A training stopped after an epoch (here: the epoch callback throws, as a kill would end it)
// and resumed from its state goes on after that epoch and ends with the weights, byte for
// byte, of the same training never stopped; the state is removed when the training completes.
TEST(TrainTrfeNet, AStoppedTrainingResumesToTheWeightsOfOneNeverStopped) {
  test::ScopedTempDir temp;
  TrfeTrainOptions whole = TinyRun();
  whole.checkpoint = temp.path() / "whole" / "w.pt";
  whole.fingerprint = "the tiny run";
  TrainTrfeNet(whole);
  EXPECT_FALSE(std::filesystem::exists(TrainStatePath(whole.checkpoint)));

  TrfeTrainOptions stopped = whole;
  stopped.checkpoint = temp.path() / "stopped" / "w.pt";
  TrfeTrainCallbacks stop_after_two;
  stop_after_two.on_epoch = [](const TrfeEpochReport& r) {
    if (r.epoch == 2) throw std::runtime_error("stopped");
  };
  EXPECT_THROW(TrainTrfeNet(stopped, stop_after_two), std::runtime_error);
  ASSERT_TRUE(std::filesystem::exists(TrainStatePath(stopped.checkpoint)));

  TrfeTrainOptions resumed = stopped;
  resumed.resume = true;
  std::vector<int> epochs, resumed_after;
  TrfeTrainCallbacks callbacks;
  callbacks.on_epoch = [&](const TrfeEpochReport& r) { epochs.push_back(r.epoch); };
  callbacks.on_resume = [&](int done) { resumed_after.push_back(done); };
  TrainTrfeNet(resumed, callbacks);
  EXPECT_EQ(resumed_after, std::vector<int>{2});
  EXPECT_EQ(epochs, (std::vector<int>{3, 4}));
  EXPECT_FALSE(std::filesystem::exists(TrainStatePath(stopped.checkpoint)));
  EXPECT_TRUE(test::ReadFile(stopped.checkpoint) == test::ReadFile(whole.checkpoint))
      << "the resumed training's weights differ from those of the training never stopped";

  // Started afresh (no --resume) it is the same training again, not a continuation; and
  // without the state a resume starts at epoch 1.
  TrfeTrainOptions again = resumed;
  again.checkpoint = temp.path() / "again" / "w.pt";
  epochs.clear();
  resumed_after.clear();
  TrainTrfeNet(again, callbacks);
  EXPECT_TRUE(resumed_after.empty());
  EXPECT_EQ(epochs, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(test::ReadFile(again.checkpoint) == test::ReadFile(whole.checkpoint))
      << "the same training gave other weights";
}

// The state of a training of other options is never continued: the error names the file and
// the options that differ; a broken state file is named too.
TEST(TrainTrfeNet, AStateOfAnotherTrainingOrABrokenOneIsRefusedByName) {
  test::ScopedTempDir temp;
  TrfeTrainOptions stopped = TinyRun();
  stopped.checkpoint = temp.path() / "w.pt";
  stopped.fingerprint = "epochs=3\nlr=0.003\n";
  TrfeTrainCallbacks stop_after_one;
  stop_after_one.on_epoch = [](const TrfeEpochReport&) { throw std::runtime_error("stopped"); };
  EXPECT_THROW(TrainTrfeNet(stopped, stop_after_one), std::runtime_error);
  const std::filesystem::path state = TrainStatePath(stopped.checkpoint);
  ASSERT_TRUE(std::filesystem::exists(state));

  TrfeTrainOptions other = stopped;
  other.resume = true;
  other.fingerprint = "epochs=3\nlr=0.001\n";
  try {
    TrainTrfeNet(other);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(state.string()), std::string::npos) << what;
    EXPECT_NE(what.find("in the state: lr=0.003"), std::string::npos) << what;
    EXPECT_NE(what.find("now:          lr=0.001"), std::string::npos) << what;
    EXPECT_EQ(what.find("epochs=3"), std::string::npos) << what;  // only what differs
  }
  EXPECT_TRUE(std::filesystem::exists(state)) << "a refused state is kept";

  test::WriteFile(state, "not a training state");
  TrfeTrainOptions broken = stopped;
  broken.resume = true;
  try {
    TrainTrfeNet(broken);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(state.string()), std::string::npos) << e.what();
  }
}

TEST(TrainTrfeNet, RejectsInconsistentOptions) {
  auto expect_rejected = [](const TrfeTrainOptions& o, const char* what) {
    EXPECT_THROW(TrainTrfeNet(o), std::invalid_argument) << what;
  };
  TrfeTrainOptions o = TinyRun();
  o.batch_size = 1;
  expect_rejected(o, "batch of 1 (batch norm)");
  o = TinyRun();
  o.pretrain_epochs = 0;
  o.epochs = 0;
  expect_rejected(o, "no epoch");
  o = TinyRun();
  o.learning_rate = 0.0;
  expect_rejected(o, "learning rate 0");
  o = TinyRun();
  o.train_shapes_per_category = 0;
  expect_rejected(o, "no shapes");
  o = TinyRun();
  o.max_steps_per_epoch = -1;
  expect_rejected(o, "negative steps");
  o = TinyRun();
  o.cloud.num_points = 0;
  expect_rejected(o, "empty clouds");
  o = TinyRun();
  o.rendered_share = 1.5;
  expect_rejected(o, "a rendered share above 1");
  o = TinyRun();
  o.rendered_clouds_per_shape = 0;
  expect_rejected(o, "no rendered clouds per shape");
  o = TinyRun();
  o.resume = true;
  expect_rejected(o, "resuming without a checkpoint");
  o = TinyRun();
  o.rendered_share = 0.5;
  o.render.min_range = -1.0;
  expect_rejected(o, "bad render options");
}

TEST(MakeTargets, CarriesEachRowsPartAndMarksCloudsWithoutPartsUnknown) {
  std::vector<sim::TrfeCloud> clouds(2);
  for (auto& c : clouds) c.points_normals = sim::TrfePointsNormals::Zero(4, 6);
  const std::vector<Eigen::Matrix3d> R(2, Eigen::Matrix3d::Identity());
  EXPECT_FALSE(MakeTargets(clouds, R).part.defined());  // no cloud has parts
  clouds[0].part = {1, -1, 3, 0};
  const TrfeTargets t = MakeTargets(clouds, R);
  ASSERT_EQ(t.part.sizes(), (std::vector<int64_t>{2, 4}));
  EXPECT_TRUE(torch::equal(t.part[0], torch::tensor({1L, -1L, 3L, 0L})));
  EXPECT_TRUE(torch::equal(t.part[1], torch::full({4}, -1L, torch::kLong)));
  clouds[1].part = {1, 2};  // not one per row
  EXPECT_THROW(MakeTargets(clouds, R), std::invalid_argument);
}

TEST(MakeTargets, GivesTheBodyAxesInTheNetworksInputFrame) {
  std::mt19937 rng(1);
  std::vector<sim::TrfeCloud> clouds(2);
  std::vector<Eigen::Matrix3d> R_cloud_input;
  for (int i = 0; i < 2; ++i) {
    clouds[i].category = i == 0 ? sim::ShapeCategory::kAxial : sim::ShapeCategory::kTwoFold;
    clouds[i].R_cloud_trf = test::RandomRotation(rng);
    R_cloud_input.push_back(test::RandomRotation(rng));
  }
  const TrfeTargets t = MakeTargets(clouds, R_cloud_input);
  ASSERT_EQ(t.x_axis.sizes(), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(t.category[0].item<int64_t>(), kAxial);
  EXPECT_EQ(t.category[1].item<int64_t>(), kTwoFold);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Matrix3d R_input_trf = R_cloud_input[i].transpose() * clouds[i].R_cloud_trf;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(t.x_axis[i][j].item<double>(), R_input_trf(j, 0), 1e-6);
      EXPECT_NEAR(t.y_axis[i][j].item<double>(), R_input_trf(j, 1), 1e-6);
    }
  }
}

// Adam (learning rate 1e-2) on one fixed batch for `steps` steps, minimising what `objective`
// picks of the loss of eq. 16; its first and last values.
std::pair<double, double> OverfitFixedBatch(
    TrfeNet& net, const torch::Tensor& input, const TrfeTargets& targets, int steps,
    const std::function<torch::Tensor(const TrfeLoss&)>& objective) {
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(1e-2));
  net->train();
  double first = 0.0, last = 0.0;
  for (int step = 0; step < steps; ++step) {
    const torch::Tensor value = objective(ComputeTrfeLoss(*net, net->forward(input), targets, {}));
    optimizer.zero_grad();
    value.backward();
    optimizer.step();
    (step == 0 ? first : last) = value.item<double>();
  }
  return {first, last};
}

// The most reliable "it can learn" check: the network, eq. 16 and Adam overfit one fixed
// batch of clouds with known body axes.
TEST(TrfeTraining, OverfitsAFixedBatch) {
  torch::manual_seed(5);
  std::mt19937 rng(6);
  std::vector<sim::TrfeCloud> clouds(4);
  std::vector<CloudMatrix6f> points;
  for (int i = 0; i < 4; ++i) {
    clouds[i].category = static_cast<sim::ShapeCategory>(i % 3);
    clouds[i].R_cloud_trf = test::RandomRotation(rng);
    points.push_back(
        test::SkewedCloud(128, Eigen::Vector3d(3.0, 1.0, 0.3), test::RandomRotation(rng), rng));
  }
  TrfeNetOptions net_options = test::SmallNetOptions();
  net_options.dropout = 0.0;
  TrfeNet net(net_options);
  std::vector<Eigen::Matrix3d> R_cloud_input;
  auto input = StackInput(points, InputFrameOf(net_options), &R_cloud_input);
  const TrfeTargets targets = MakeTargets(clouds, R_cloud_input);
  const auto [first, last] =
      OverfitFixedBatch(net, input, targets, 40, [](const TrfeLoss& l) { return l.total; });
  EXPECT_LT(last, 0.25 * first) << "first " << first << ", last " << last;
}

// The part head and its loss can learn: they overfit the parts of a fixed batch of real clouds
// (one shape of each category, the nosym one a telescope; measured: the loss falls to
// 0.0012-0.0016 of its first value over 80 steps, Torch seeds 1-5).
TEST(TrfeTraining, APartHeadOverfitsThePartsOfAFixedBatch) {
  sim::TrfeCloudOptions cloud_options;
  cloud_options.num_points = 256;
  cloud_options.augment = false;
  const std::vector<sim::TrfeCloud> clouds =
      MakeTrfeClouds(sim::TrfeSplit::kTest, 1, 1, cloud_options, 2);
  ASSERT_EQ(clouds.size(), 4u);
  torch::manual_seed(5);
  TrfeNetOptions net_options = test::SmallNetOptions();
  net_options.dropout = 0.0;
  net_options.num_categories = kNumCategories;  // the square prism's category too
  net_options.part_classes = sim::kNumSpacecraftParts;
  TrfeNet net(net_options);
  std::vector<CloudMatrix6f> points;
  for (const auto& c : clouds) points.push_back(c.points_normals);
  std::vector<Eigen::Matrix3d> R_cloud_input;
  auto input = StackInput(points, InputFrameOf(net_options), &R_cloud_input);
  const TrfeTargets targets = MakeTargets(clouds, R_cloud_input);
  ASSERT_TRUE(targets.part.defined());
  const auto [first, last] =
      OverfitFixedBatch(net, input, targets, 80, [](const TrfeLoss& l) { return l.part; });
  EXPECT_LT(last, 0.05 * first) << "first " << first << ", last " << last;
}

}  // namespace
}  // namespace ncslam::trfe
