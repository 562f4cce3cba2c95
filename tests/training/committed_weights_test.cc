// The committed weights (models/trfe_net.pt, made by the command in models/README.md): they
// load, and on held-out procedural shapes they classify and orient the clouds better than the
// PCA baseline, within bounds measured on them with margin (docs/TRFE.md has the full table).
#include <gtest/gtest.h>

#include <vector>

#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/training/trfe_evaluation.h"

namespace ncslam::trfe {
namespace {

// Measured on these 48 clouds (four categories) with the committed weights (recipe 7: recipe 6
// trained with the back faces of open surfaces sampled, seed 1; 2026-12-25): accuracy 1.000,
// median 0.34 deg, mean 3.2 deg (PCA baseline: mean 65.5 deg). Recipe 6 (models/
// trfe_net_recipe6.pt, the default before it) on the same clouds: accuracy 0.979, median 0.22
// deg, mean 7.0 deg; recipe 3 (models/trfe_net_recipe3.pt): 0.92, 0.48 deg, 12.5 deg. The bounds
// were set for recipe 6 and are kept.
constexpr double kMinAccuracy = 0.9;
constexpr double kMaxMedianErrorDeg = 1.5;
constexpr double kMaxMeanErrorDeg = 12.0;

TEST(CommittedWeights, BeatThePcaBaselineOnHeldOutShapes) {
  const std::filesystem::path weights = DefaultTrfeWeights();
  ASSERT_FALSE(weights.empty()) << "models/trfe_net.pt is part of the source tree";
  torch::set_num_threads(1);
  std::vector<TrfeNet> members = LoadTrfeEnsemble(weights);
  std::vector<TrfeNetImpl*> nets;
  for (TrfeNet& member : members) nets.push_back(member.get());
  sim::TrfeCloudOptions options;
  options.augment = false;
  // Weights made before a category existed are scored on the categories they know.
  std::vector<sim::TrfeCloud> clouds;
  for (sim::TrfeCloud& cloud : MakeTrfeClouds(sim::TrfeSplit::kTest, 12, 1, options, /*seed=*/5)) {
    if (static_cast<int64_t>(cloud.category) < nets.front()->options().num_categories) {
      clouds.push_back(std::move(cloud));
    }
  }
  const TrfeScores network = EvaluateTrfeEnsemble(nets, clouds);
  const TrfeScores pca = EvaluatePcaBaseline(clouds);
  EXPECT_GT(network.all.accuracy, kMinAccuracy);
  EXPECT_LT(network.all.median_error_deg, kMaxMedianErrorDeg);
  EXPECT_LT(network.all.mean_error_deg, kMaxMeanErrorDeg);
  EXPECT_LT(network.all.mean_error_deg, pca.all.mean_error_deg);
}

}  // namespace
}  // namespace ncslam::trfe
