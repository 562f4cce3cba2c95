#include "ncslam/training/trfe_train_state.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "tests/file_test_util.h"
#include "tests/training/tiny_training.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

namespace fs = std::filesystem;

TrainProgress SomeProgress(size_t shapes) {
  TrainProgress p;
  p.epochs_done = 3;
  p.rng.seed(42);
  p.rng.discard(17);
  p.order.resize(shapes);
  std::iota(p.order.rbegin(), p.order.rend(), 0);  // reversed: not the fresh order
  return p;
}

torch::optim::Adam AdamOf(TrfeNet& net) {
  return torch::optim::Adam(net->parameters(), torch::optim::AdamOptions(1e-3));
}

TEST(TrfeTrainState, RoundTripsTheNetworkTheGeneratorsAndTheOrder) {
  test::ScopedTempDir temp;
  const fs::path path = TrainStatePath(temp.path() / "w.pt");
  EXPECT_EQ(path.filename().string(), "w.pt.state");
  torch::manual_seed(5);
  TrfeNet net(test::SmallNetOptions());
  auto adam = AdamOf(net);
  const TrainProgress saved = SomeProgress(12);
  SaveTrainState(path, net, adam, saved, "options");
  const torch::Tensor torch_draw = torch::rand({4});  // Torch's generator after the save

  torch::manual_seed(6);
  TrfeNet other(test::SmallNetOptions());
  auto other_adam = AdamOf(other);
  TrainProgress loaded = SomeProgress(12);
  loaded.epochs_done = 0;
  loaded.rng.seed(1);
  std::iota(loaded.order.begin(), loaded.order.end(), 0);
  LoadTrainState(path, "options", other, other_adam, loaded);
  EXPECT_EQ(loaded.epochs_done, 3);
  EXPECT_EQ(loaded.order, saved.order);
  TrainProgress expected = saved;
  EXPECT_EQ(loaded.rng(), expected.rng());
  EXPECT_TRUE(torch::equal(torch::rand({4}), torch_draw)) << "Torch's generator restored";
  const auto a = net->parameters(), b = other->parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << i;
}

TEST(TrfeTrainState, AnOrderThatIsNotAPermutationOrOfOtherShapesIsNamed) {
  test::ScopedTempDir temp;
  const fs::path path = temp.path() / "bad.state";
  TrfeNet net(test::SmallNetOptions());
  auto adam = AdamOf(net);
  TrainProgress progress = SomeProgress(6);
  progress.order[0] = progress.order[1];
  SaveTrainState(path, net, adam, progress, "options");
  TrainProgress loaded = SomeProgress(6);
  const std::string what =
      test::ErrorOf([&] { LoadTrainState(path, "options", net, adam, loaded); });
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  EXPECT_NE(what.find("not a permutation"), std::string::npos) << what;

  SaveTrainState(path, net, adam, SomeProgress(6), "options");
  TrainProgress more = SomeProgress(9);
  const std::string other =
      test::ErrorOf([&] { LoadTrainState(path, "options", net, adam, more); });
  EXPECT_NE(other.find("6 training shapes, not 9"), std::string::npos) << other;
}

TEST(TrfeTrainState, AStateWithMoreEpochsThanTheTrainingIsRefused) {
  test::ScopedTempDir temp;
  TrfeTrainOptions o = test::TinyRun();
  o.checkpoint = temp.path() / "w.pt";
  o.resume = true;
  o.fingerprint = "options";
  o.net.num_categories = kNumCategories;  // as the trainer builds its network
  TrfeNet net(o.net);
  auto adam = AdamOf(net);
  TrainProgress progress = SomeProgress(32);  // 8 shapes x 4 categories
  progress.epochs_done = 99;
  SaveTrainState(TrainStatePath(o.checkpoint), net, adam, progress, "options");
  const std::string what = test::ErrorOf([&] { TrainTrfeNet(o); });
  EXPECT_NE(what.find("w.pt.state"), std::string::npos) << what;
  EXPECT_NE(what.find("99 epochs done, not 0 to 4"), std::string::npos) << what;
}

}  // namespace
}  // namespace ncslam::trfe
