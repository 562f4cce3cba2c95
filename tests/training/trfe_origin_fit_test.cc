#include "ncslam/training/trfe_origin_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/training/trfe_rendered_cloud.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

// The fit (training path: Encode, the input frame, the offsets) and the prediction (inference
// path: PredictEnsemble) agree on every frame: fitted on a few rendered clouds with a tiny ridge
// weight, the regression interpolates them, so the learned origin on those same clouds is far
// nearer the truth than the seen centroid. A frame mixed up on one side would not be.
TEST(FitTrfeOrigin, InterpolatesItsTrainingCloudsThroughTheInferencePath) {
  std::vector<sim::TrfeCloud> clouds =
      MakeRenderedTrfeClouds(sim::TrfeSplit::kTrain, 3, 1, {}, /*seed=*/4);
  ASSERT_EQ(clouds.size(), 12u);
  torch::manual_seed(3);
  TrfeNet net(test::SmallNetOptions());
  net->eval();
  // The untrained classifier's answers become the labels, so that inference picks the very
  // regression each cloud was fitted in.
  std::vector<CloudMatrix6f> inputs;
  for (const sim::TrfeCloud& c : clouds) inputs.push_back(c.points_normals);
  const std::vector<TrfePrediction> predicted = PredictBatch(*net, inputs);
  for (size_t i = 0; i < clouds.size(); ++i) {
    clouds[i].category = static_cast<sim::ShapeCategory>(predicted[i].category);
  }
  const TrfeOriginScores before = ScoreTrfeOrigin({net.get()}, clouds);
  EXPECT_TRUE(std::isnan(before.all.learned));  // no learned origin yet
  EXPECT_GT(before.all.seen, 0.03);
  int progress_calls = 0;
  const TrfeOriginRegressor r =
      FitTrfeOrigin(*net, clouds, 1e-9, 4, [&](int, int) { ++progress_calls; });
  EXPECT_EQ(progress_calls, 3);
  ASSERT_EQ(r.weights.size(), static_cast<size_t>(net->options().num_categories));
  EXPECT_FALSE(net->origin_regressor().empty());
  const TrfeOriginScores after = ScoreTrfeOrigin({net.get()}, clouds);
  EXPECT_EQ(after.all.clouds, 12);
  int counted = 0;
  for (const TrfeOriginScore& s : after.per_category) counted += s.clouds;
  EXPECT_EQ(counted, 12);
  EXPECT_LT(after.all.learned, 0.1 * after.all.seen);
  EXPECT_EQ(after.all.seen, before.all.seen);
  if (after.per_category[0].clouds > 0) {  // nosym centres no axis: centring changes nothing
    EXPECT_NEAR(after.per_category[0].learned_centred, after.per_category[0].learned, 1e-12);
  }
  // A three-category network (no `square`) leaves the square clouds out.
  TrfeNetOptions three = test::SmallNetOptions();
  three.num_categories = 3;
  TrfeNet net3(three);
  const std::vector<sim::TrfeCloud> truth =
      MakeRenderedTrfeClouds(sim::TrfeSplit::kTrain, 3, 1, {}, /*seed=*/4);
  const TrfeOriginRegressor r3 = FitTrfeOrigin(*net3, truth, 1e-3);
  EXPECT_EQ(r3.clouds, (std::vector<int>{3, 3, 3}));
  EXPECT_THROW(FitTrfeOrigin(*net, {}, 1e-3), std::invalid_argument);
  EXPECT_THROW(FitTrfeOrigin(*net, clouds, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::trfe
