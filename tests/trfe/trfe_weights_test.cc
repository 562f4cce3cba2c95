#include "ncslam/frontends/trfe/trfe_weights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/io/atomic_file.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

namespace fs = std::filesystem;

class TrfeWeights : public ::testing::Test {
 protected:
  // Throws a std::runtime_error whose message names the file and the reason, or fails.
  void ExpectLoadErrorNaming(const fs::path& path, const std::string& reason) {
    try {
      LoadTrfeWeights(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }

  test::ScopedTempDir temp_;
  const fs::path dir_ = temp_.path();
};

// The parameters are random and the batch-norm statistics moved away from their defaults by a
// few training-mode passes, so that both must be saved for the outputs to match.
TrfeNet TrainedLookingNet(const TrfeNetOptions& options) {
  torch::manual_seed(11);
  TrfeNet net(options);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->parameters()) p.uniform_(-0.5, 0.5);
    net->train();
    for (int i = 0; i < 3; ++i) net->forward(torch::randn({4, 80, 6}) * 2.0 + 0.5);
  }
  return net;
}

TEST_F(TrfeWeights, SaveThenLoadGivesIdenticalOutputsInEvalMode) {
  TrfeNetOptions options = test::SmallNetOptions();
  options.rotation_output = RotationOutput::kQuaternion;
  options.direction_head = false;
  options.pca_input_frame = false;
  TrfeNet net = TrainedLookingNet(options);
  const fs::path path = dir_ / "sub" / "net.pt";  // the folder is created
  SaveTrfeWeights(net, path);
  ASSERT_TRUE(fs::is_regular_file(path));

  TrfeNet loaded = LoadTrfeWeights(path);
  EXPECT_FALSE(loaded->is_training());
  EXPECT_EQ(DescribeOptions(loaded->options()), DescribeOptions(options));
  net->eval();
  torch::NoGradGuard no_grad;
  auto cloud = torch::randn({3, 90, 6});
  const TrfeNetOutput a = net->forward(cloud), b = loaded->forward(cloud);
  EXPECT_TRUE(torch::equal(a.logits, b.logits));
  EXPECT_TRUE(torch::equal(a.raw, b.raw));
  // A fresh network of the same options does not give these outputs: the test can fail.
  TrfeNet fresh(options);
  fresh->eval();
  EXPECT_FALSE(torch::allclose(fresh->forward(cloud).raw, a.raw));
}

// An ensemble file keeps its members apart: each comes back with its own options and tensors;
// a plain file loads as an ensemble of one, and LoadTrfeWeights refuses an ensemble of two.
TEST_F(TrfeWeights, AnEnsembleFileRoundTripsEachMember) {
  TrfeNetOptions other = test::SmallNetOptions();
  other.direction_head = false;
  std::vector<TrfeNet> nets = {TrainedLookingNet(test::SmallNetOptions()),
                               TrainedLookingNet(other)};
  {
    torch::NoGradGuard no_grad;
    for (auto& p : nets[1]->parameters()) p.mul_(0.5);  // not the first member's tensors
  }
  const fs::path path = dir_ / "ensemble.pt";
  SaveTrfeEnsemble(nets, path);
  std::vector<TrfeNet> loaded = LoadTrfeEnsemble(path);
  ASSERT_EQ(loaded.size(), 2u);
  torch::NoGradGuard no_grad;
  auto cloud = torch::randn({2, 90, 6});
  for (int i = 0; i < 2; ++i) {
    nets[i]->eval();
    EXPECT_FALSE(loaded[i]->is_training());
    EXPECT_EQ(DescribeOptions(loaded[i]->options()), DescribeOptions(nets[i]->options()));
    EXPECT_TRUE(torch::equal(loaded[i]->forward(cloud).raw, nets[i]->forward(cloud).raw)) << i;
  }
  ExpectLoadErrorNaming(path, "an ensemble of 2 networks");

  const fs::path single = dir_ / "single.pt";
  SaveTrfeWeights(nets[0], single);
  ASSERT_EQ(LoadTrfeEnsemble(single).size(), 1u);
  std::vector<TrfeNet> none;
  EXPECT_THROW(SaveTrfeEnsemble(none, dir_ / "none.pt"), std::invalid_argument);
}

// A member without its options record is named.
TEST_F(TrfeWeights, ABrokenEnsembleMemberIsNamed) {
  torch::serialize::OutputArchive archive, member;
  member.write("something", torch::zeros({2}));
  archive.write("ncslam_trfe_members", torch::tensor(int64_t{1}));
  archive.write("member0", member);
  const fs::path path = dir_ / "broken.pt";
  archive.save_to(path.string());
  try {
    LoadTrfeEnsemble(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("member 0"), std::string::npos) << e.what();
  }
}

TEST_F(TrfeWeights, AMissingFileNamesTheFile) {
  ExpectLoadErrorNaming(dir_ / "absent.pt", "no such file");
  ExpectLoadErrorNaming(dir_, "no such file");  // a folder is not a weights file
}

TEST_F(TrfeWeights, AGarbageFileNamesTheFile) {
  const fs::path path = dir_ / "garbage.pt";
  std::ofstream(path) << "this is not a torch archive\n";
  ExpectLoadErrorNaming(path, "not a readable torch archive");
  const fs::path empty = dir_ / "empty.pt";
  std::ofstream{empty};
  ExpectLoadErrorNaming(empty, "not a readable torch archive");
}

TEST_F(TrfeWeights, ATorchArchiveWithoutTheOptionsRecordNamesTheFile) {
  const fs::path path = dir_ / "other.pt";
  torch::serialize::OutputArchive archive;
  archive.write("something_else", torch::ones({3}));
  archive.save_to(path.string());
  ExpectLoadErrorNaming(path, "ncslam_trfe_options");
}

TEST_F(TrfeWeights, ParametersOfAnotherArchitectureAreRejectedAtLoad) {
  // The options record says one architecture, the parameters are of a wider one.
  TrfeNetOptions wide = test::SmallNetOptions();
  wide.embed_dim = 12;
  TrfeNet net(wide);
  const fs::path path = dir_ / "mismatch.pt";
  torch::serialize::OutputArchive archive;
  archive.write("ncslam_trfe_options", EncodeOptions(test::SmallNetOptions()));
  net->save(archive);
  archive.save_to(path.string());
  ExpectLoadErrorNaming(path, "embedding.0.weight");
}

// A random learned origin of the right shape for `net`.
TrfeOriginRegressor RandomOrigin(const TrfeNetImpl& net) {
  TrfeOriginRegressor r;
  r.lambda = 0.25;
  const int rows = static_cast<int>(net.FeatureWidth()) + kOriginQuantileFeatures + 1;
  for (int k = 0; k < net.options().num_categories; ++k) {
    r.weights.push_back(Eigen::MatrixXd::Random(rows, 3));
    r.clouds.push_back(10 + k);
  }
  return r;
}

// The learned origin travels with the weights (plain files and ensemble members); a file
// without one loads without one.
TEST_F(TrfeWeights, TheLearnedOriginRoundTrips) {
  TrfeNet plain(test::SmallNetOptions());
  SaveTrfeWeights(plain, dir_ / "plain.pt");
  EXPECT_TRUE(LoadTrfeWeights(dir_ / "plain.pt")->origin_regressor().empty());

  TrfeNet net(test::SmallNetOptions());
  net->set_origin_regressor(RandomOrigin(*net));
  SaveTrfeWeights(net, dir_ / "origin.pt");
  const TrfeNet loaded = LoadTrfeWeights(dir_ / "origin.pt");
  const TrfeOriginRegressor& a = net->origin_regressor();
  const TrfeOriginRegressor& b = loaded->origin_regressor();
  ASSERT_EQ(b.weights.size(), a.weights.size());
  for (size_t k = 0; k < a.weights.size(); ++k) EXPECT_EQ(b.weights[k], a.weights[k]);
  EXPECT_EQ(b.clouds, a.clouds);
  EXPECT_EQ(b.lambda, a.lambda);

  std::vector<TrfeNet> members{net, plain};
  SaveTrfeEnsemble(members, dir_ / "ensemble.pt");
  const std::vector<TrfeNet> back = LoadTrfeEnsemble(dir_ / "ensemble.pt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0]->origin_regressor().weights[1], a.weights[1]);
  EXPECT_TRUE(back[1]->origin_regressor().empty());
}

TEST_F(TrfeWeights, ALearnedOriginOfTheWrongShapeIsRejectedAtLoad) {
  TrfeNet net(test::SmallNetOptions());
  TrfeOriginRegressor r = RandomOrigin(*net);
  for (Eigen::MatrixXd& W : r.weights) W.conservativeResize(W.rows() - 1, 3);
  net->set_origin_regressor(r);
  SaveTrfeWeights(net, dir_ / "short.pt");
  ExpectLoadErrorNaming(dir_ / "short.pt", "learned origin");
}

TEST_F(TrfeWeights, AnUnwritablePathNamesTheFile) {
  TrfeNet net(test::SmallNetOptions());
  const fs::path blocker = dir_ / "file";
  std::ofstream(blocker) << "x";
  const fs::path path = blocker / "net.pt";  // a parent that is a file
  try {
    SaveTrfeWeights(net, path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

// `trfe train` rewrites its weights after every epoch: a write that fails part-way (here: the
// temporary name taken by a folder) must leave the previous epoch's file whole.
TEST_F(TrfeWeights, AFailedSaveKeepsThePreviousFile) {
  TrfeNet first = TrainedLookingNet(test::SmallNetOptions());
  const fs::path path = dir_ / "net.pt";
  SaveTrfeWeights(first, path);
  first->eval();
  torch::NoGradGuard no_grad;
  torch::manual_seed(3);
  const torch::Tensor input = torch::randn({2, 80, 6});
  const TrfeNetOutput expected = first->forward(input);

  TrfeNet second(test::SmallNetOptions());
  fs::create_directories(io::TemporaryPathFor(path));
  try {
    SaveTrfeWeights(second, path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  const TrfeNetOutput loaded = LoadTrfeWeights(path)->forward(input);
  EXPECT_TRUE(torch::equal(loaded.raw, expected.raw));
  EXPECT_TRUE(torch::equal(loaded.logits, expected.logits));
}

TEST_F(TrfeWeights, ASaveLeavesNoTemporaryFileBehind) {
  TrfeNet net(test::SmallNetOptions());
  std::vector<TrfeNet> nets = {net, TrfeNet(test::SmallNetOptions())};
  SaveTrfeWeights(net, dir_ / "one.pt");
  SaveTrfeWeights(net, dir_ / "one.pt");  // over an existing file
  SaveTrfeEnsemble(nets, dir_ / "two.pt");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"one.pt", "two.pt"}));
}

}  // namespace
}  // namespace ncslam::trfe
