#include "ncslam/training/trfe_part_evaluation.h"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/sim/spacecraft_model.h"
#include "ncslam/training/trfe_evaluation.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

std::vector<sim::TrfeCloud> TestClouds() {
  sim::TrfeCloudOptions options;
  options.num_points = 256;
  options.augment = false;
  return MakeTrfeClouds(sim::TrfeSplit::kTest, 2, 1, options, 3);
}

TEST(EvaluatePartHead, CountsEachKnownCentreOnceAndMatchesTheHeadsArgmax) {
  torch::manual_seed(7);
  TrfeNetOptions options = test::SmallNetOptions();
  options.part_classes = sim::kNumSpacecraftParts;
  TrfeNet net(options);
  net->eval();
  std::vector<sim::TrfeCloud> clouds = TestClouds();
  ASSERT_EQ(clouds.size(), 8u);
  clouds[1].part.clear();  // as a rendered cloud: no parts, not counted
  const TrfePartScores scores = EvaluatePartHead(*net, clouds, 3);
  ASSERT_EQ(scores.centres.size(), static_cast<size_t>(sim::kNumSpacecraftParts));
  // By hand: one batch of all clouds but the second.
  long centres = 0, right = 0;
  std::vector<long> per_part(sim::kNumSpacecraftParts, 0);
  {
    torch::NoGradGuard no_grad;
    std::vector<CloudMatrix6f> inputs;
    std::vector<sim::TrfeCloud> kept;
    for (size_t i = 0; i < clouds.size(); ++i) {
      if (i == 1) continue;
      inputs.push_back(clouds[i].points_normals);
      kept.push_back(clouds[i]);
    }
    std::vector<Eigen::Matrix3d> R;
    const TrfeNetOutput out = net->forward(StackInput(inputs, InputFrameOf(options), &R));
    const auto named = out.part_logits.argmax(1);
    for (size_t b = 0; b < kept.size(); ++b) {
      for (int64_t s = 0; s < named.size(1); ++s) {
        const int truth = kept[b].part[out.centre_index[b][s].item<int64_t>()];
        if (truth < 0) continue;
        ++centres;
        ++per_part[truth];
        right += named[b][s].item<int64_t>() == truth;
      }
    }
  }
  EXPECT_EQ(std::accumulate(scores.centres.begin(), scores.centres.end(), 0L), centres);
  EXPECT_EQ(std::accumulate(scores.named.begin(), scores.named.end(), 0L), centres);
  EXPECT_EQ(std::accumulate(scores.right.begin(), scores.right.end(), 0L), right);
  EXPECT_EQ(scores.centres, per_part);
  EXPECT_GT(scores.centres[static_cast<int>(sim::SpacecraftPart::kSolarPanel)], 0);
  const std::string text = DescribePartScores(scores);
  EXPECT_NE(text.find("solar_panel     recall"), std::string::npos) << text;
  EXPECT_NE(text.find(std::to_string(per_part[0]) + " centres"), std::string::npos) << text;
}

TEST(EvaluatePartHead, NeedsAPartHead) {
  TrfeNet net(test::SmallNetOptions());
  EXPECT_THROW(EvaluatePartHead(*net, TestClouds()), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::trfe
