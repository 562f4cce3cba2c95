#include "ncslam/training/trfe_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_inference.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

using sim::ShapeCategory;

std::vector<sim::TrfeCloud> CloudsOf(const std::vector<ShapeCategory>& categories) {
  std::vector<sim::TrfeCloud> clouds(categories.size());
  for (size_t i = 0; i < categories.size(); ++i) clouds[i].category = categories[i];
  return clouds;
}

std::vector<double> Radians(const std::vector<double>& degrees) {
  std::vector<double> out;
  for (double d : degrees) out.push_back(d * M_PI / 180.0);
  return out;
}

TEST(Summarise, GivesMeanMedianWithin10DegAndAccuracyPerCategory) {
  const auto clouds =
      CloudsOf({ShapeCategory::kNoSymmetry, ShapeCategory::kTwoFold, ShapeCategory::kNoSymmetry,
                ShapeCategory::kAxial, ShapeCategory::kNoSymmetry, ShapeCategory::kTwoFold,
                ShapeCategory::kTwoFold, ShapeCategory::kTwoFold});
  const auto errors = Radians({30.0, 2.0, 4.0, 9.9, 8.0, 150.0, 10.0, 6.0});
  const std::vector<bool> correct = {true, true, false, false, true, false, true, true};
  const auto line_errors = Radians({10.0, 2.0, 4.0, 9.9, 8.0, 30.0, 10.0, 6.0});
  const TrfeScores s = Summarise(clouds, errors, line_errors, correct, 12.5);
  ASSERT_EQ(s.per_cloud.size(), clouds.size());
  EXPECT_EQ(s.per_cloud[5].category, kTwoFold);
  EXPECT_FALSE(s.per_cloud[5].correct);
  EXPECT_NEAR(s.per_cloud[5].error_deg, 150.0, 1e-9);
  EXPECT_NEAR(s.per_cloud[5].line_error_deg, 30.0, 1e-9);
  EXPECT_EQ(s.per_cloud[5].confidence, -1.0);  // Summarise knows no prediction

  const TrfeScore& nosym = s.per_category[kNoSymmetry];  // 30, 4, 8
  EXPECT_EQ(nosym.count, 3);
  EXPECT_NEAR(nosym.mean_error_deg, 14.0, 1e-9);
  EXPECT_NEAR(nosym.median_error_deg, 8.0, 1e-9);
  EXPECT_NEAR(nosym.within_10deg, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(nosym.accuracy, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(nosym.mean_line_error_deg, 22.0 / 3.0, 1e-9);  // 10, 4, 8

  const TrfeScore& twofold = s.per_category[kTwoFold];  // 2, 150, 10, 6: even count
  EXPECT_EQ(twofold.count, 4);
  EXPECT_NEAR(twofold.mean_error_deg, 42.0, 1e-9);
  EXPECT_NEAR(twofold.median_error_deg, 8.0, 1e-9);  // the mean of the middle two, 6 and 10
  EXPECT_NEAR(twofold.within_10deg, 0.5, 1e-12);     // 10 itself is not within
  EXPECT_NEAR(twofold.beyond_90deg, 0.25, 1e-12);    // 150
  EXPECT_NEAR(nosym.beyond_90deg, 0.0, 1e-12);
  EXPECT_NEAR(twofold.accuracy, 0.75, 1e-12);
  EXPECT_NEAR(twofold.mean_line_error_deg, 12.0, 1e-9);  // 2, 30, 10, 6

  const TrfeScore& axial = s.per_category[kAxial];
  EXPECT_EQ(axial.count, 1);
  EXPECT_NEAR(axial.mean_error_deg, 9.9, 1e-9);
  EXPECT_NEAR(axial.median_error_deg, 9.9, 1e-9);
  EXPECT_NEAR(axial.within_10deg, 1.0, 1e-12);
  EXPECT_NEAR(axial.accuracy, 0.0, 1e-12);

  EXPECT_EQ(s.all.count, 8);
  EXPECT_NEAR(s.all.mean_error_deg, 219.9 / 8.0, 1e-9);
  EXPECT_NEAR(s.all.beyond_90deg, 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(s.all.median_error_deg, (8.0 + 9.9) / 2.0, 1e-9);
  EXPECT_NEAR(s.all.within_10deg, 5.0 / 8.0, 1e-12);
  EXPECT_NEAR(s.all.accuracy, 5.0 / 8.0, 1e-12);
  EXPECT_EQ(s.milliseconds_per_cloud, 12.5);
}

TEST(Summarise, ACategoryWithoutCloudsScoresZeroWithCountZero) {
  const TrfeScores s =
      Summarise(CloudsOf({ShapeCategory::kAxial}), Radians({3.0}), Radians({3.0}), {true}, 0);
  EXPECT_EQ(s.per_category[kNoSymmetry].count, 0);
  EXPECT_EQ(s.per_category[kNoSymmetry].mean_error_deg, 0.0);
  EXPECT_EQ(s.per_category[kAxial].count, 1);
  EXPECT_NEAR(s.all.median_error_deg, 3.0, 1e-12);
  EXPECT_EQ(s.per_category[kNoSymmetry].mean_line_error_deg, 0.0);
}

TEST(Summarise, RejectsVectorsOfAnotherLength) {
  const auto clouds = CloudsOf({ShapeCategory::kAxial, ShapeCategory::kTwoFold});
  EXPECT_THROW(Summarise(clouds, Radians({1.0}), Radians({1.0, 2.0}), {true, true}, 0),
               std::invalid_argument);
  EXPECT_THROW(Summarise(clouds, Radians({1.0, 2.0}), Radians({1.0}), {true, true}, 0),
               std::invalid_argument);
  EXPECT_THROW(Summarise(clouds, Radians({1.0, 2.0}), Radians({1.0, 2.0}), {true}, 0),
               std::invalid_argument);
}

// A cloud whose body frame is known exactly: largest spread along body Y, the second along X,
// each with the skewness sign `skew_x`, `skew_y`, rotated by a random R_cloud_trf.
sim::TrfeCloud KnownFrameCloud(ShapeCategory category, double skew_x, double skew_y,
                               std::mt19937& rng) {
  sim::TrfeCloud cloud;
  cloud.category = category;
  cloud.R_cloud_trf = test::RandomRotation(rng);
  // Local frame of SkewedCloud (x largest, y second, positive skew on both): x = skew_y Y,
  // y = skew_x X, z = their cross product.
  Eigen::Matrix3d R_trf_L;
  R_trf_L.col(0) = skew_y * Eigen::Vector3d::UnitY();
  R_trf_L.col(1) = skew_x * Eigen::Vector3d::UnitX();
  R_trf_L.col(2) = R_trf_L.col(0).cross(R_trf_L.col(1));
  cloud.points_normals =
      test::SkewedCloud(3000, Eigen::Vector3d(3.0, 1.0, 0.3), cloud.R_cloud_trf * R_trf_L, rng);
  return cloud;
}

TEST(EvaluatePcaBaseline, IsNearZeroWhereTheSignHeuristicIsRight) {
  std::mt19937 rng(1);
  std::vector<sim::TrfeCloud> clouds = {
      KnownFrameCloud(ShapeCategory::kNoSymmetry, 1, 1, rng),   // right
      KnownFrameCloud(ShapeCategory::kNoSymmetry, -1, 1, rng),  // X reversed: pi
      KnownFrameCloud(ShapeCategory::kTwoFold, -1, -1, rng),    // both reversed: accepted
      KnownFrameCloud(ShapeCategory::kTwoFold, -1, 1, rng),     // X reversed: accepted
      KnownFrameCloud(ShapeCategory::kAxial, 1, -1, rng),       // Y reversed: only X counts
      KnownFrameCloud(ShapeCategory::kAxial, -1, 1, rng),       // X reversed: pi
  };
  const TrfeScores s = EvaluatePcaBaseline(clouds);
  const double tolerance_deg = 2.0;
  // nosym: 0 and 180 degrees
  EXPECT_EQ(s.per_category[kNoSymmetry].count, 2);
  EXPECT_NEAR(s.per_category[kNoSymmetry].mean_error_deg, 90.0, tolerance_deg);
  EXPECT_NEAR(s.per_category[kNoSymmetry].within_10deg, 0.5, 1e-12);
  EXPECT_NEAR(s.per_category[kTwoFold].mean_error_deg, 0.0, tolerance_deg);
  EXPECT_NEAR(s.per_category[kTwoFold].within_10deg, 1.0, 1e-12);
  EXPECT_NEAR(s.per_category[kAxial].mean_error_deg, 90.0, tolerance_deg);
  EXPECT_NEAR(s.per_category[kAxial].within_10deg, 0.5, 1e-12);
  for (const TrfeScore& score : s.per_category) {
    if (score.count > 0) {
      EXPECT_EQ(score.accuracy, 1.0);
    }
  }
  EXPECT_EQ(s.all.count, 6);

  // The right ones one by one.
  for (size_t i : {0u, 2u, 3u, 4u}) {
    const TrfeScores one = EvaluatePcaBaseline({clouds[i]});
    EXPECT_LT(one.all.mean_error_deg, tolerance_deg) << "cloud " << i;
  }
}

TEST(EvaluateTrfeNet, ScoresThePredictionsAgainstTheAcceptedAnswers) {
  torch::manual_seed(3);
  TrfeNet net(test::SmallNetOptions());
  std::mt19937 rng(2);
  std::vector<sim::TrfeCloud> clouds;
  for (auto category : {ShapeCategory::kNoSymmetry, ShapeCategory::kTwoFold, ShapeCategory::kAxial,
                        ShapeCategory::kTwoFold, ShapeCategory::kAxial}) {
    clouds.push_back(KnownFrameCloud(category, 1, 1, rng));
    clouds.back().points_normals.conservativeResize(200, 6);
  }
  int calls = 0, last_done = 0;
  const TrfeScores s = EvaluateTrfeNet(*net, clouds, /*batch_size=*/2, [&](int done, int total) {
    ++calls;
    EXPECT_GT(done, last_done);
    EXPECT_EQ(total, 5);
    last_done = done;
  });
  EXPECT_EQ(calls, 3);  // batches of 2, 2, 1
  EXPECT_EQ(last_done, 5);

  std::vector<CloudMatrix6f> inputs;
  for (const auto& c : clouds) inputs.push_back(c.points_normals);
  const std::vector<TrfePrediction> predictions = PredictBatch(*net, inputs);
  double mean_deg = 0.0;
  int right = 0;
  for (size_t i = 0; i < clouds.size(); ++i) {
    const int truth = static_cast<int>(clouds[i].category);
    mean_deg += CategoryRotationError(predictions[i].R_cloud_trf, clouds[i].R_cloud_trf, truth) *
                180.0 / M_PI / clouds.size();
    right += predictions[i].category == truth;
  }
  EXPECT_EQ(s.all.count, 5);
  EXPECT_NEAR(s.all.mean_error_deg, mean_deg, 1e-3);
  EXPECT_NEAR(s.all.accuracy, right / 5.0, 1e-12);
  EXPECT_GT(s.milliseconds_per_cloud, 0.0);
  ASSERT_EQ(s.per_cloud.size(), clouds.size());
  for (size_t i = 0; i < clouds.size(); ++i) {
    const int truth = static_cast<int>(clouds[i].category);
    EXPECT_EQ(s.per_cloud[i].category, truth);
    EXPECT_EQ(s.per_cloud[i].correct, predictions[i].category == truth);
    EXPECT_NEAR(s.per_cloud[i].confidence, predictions[i].confidence, 1e-6);
    EXPECT_NEAR(s.per_cloud[i].direction_confidence, predictions[i].direction_confidence, 1e-6);
  }
}

TEST(MakeTrfeClouds, OrdersCategoryThenShapeThenCloud) {
  sim::TrfeCloudOptions options;
  options.num_points = 128;
  const auto clouds = MakeTrfeClouds(sim::TrfeSplit::kTest, 2, 2, options, 4);
  ASSERT_EQ(clouds.size(), 4u * kNumCategories);
  for (size_t i = 0; i < clouds.size(); ++i) {
    EXPECT_EQ(static_cast<int>(clouds[i].category), static_cast<int>(i / 4)) << i;
    EXPECT_EQ(clouds[i].points_normals.rows(), 128);
  }
  // Two clouds of one shape share the name; the next shape has another.
  EXPECT_EQ(clouds[0].shape_name, clouds[1].shape_name);
  EXPECT_NE(clouds[1].shape_name, clouds[2].shape_name);
  EXPECT_NE(clouds[0].points_normals, clouds[1].points_normals);
  // Seeded.
  const auto again = MakeTrfeClouds(sim::TrfeSplit::kTest, 2, 2, options, 4);
  EXPECT_EQ(again[5].points_normals, clouds[5].points_normals);
}

TEST(MakeTrfeShapes, SelectionChangesOnlyTheShapesItNames) {
  const auto plain = MakeTrfeShapes(sim::TrfeSplit::kValidation, 3);
  sim::TrfeShapeSelection selection;
  selection.telescope_share = 1.0;
  const auto telescopes = MakeTrfeShapes(sim::TrfeSplit::kValidation, 3, selection);
  ASSERT_EQ(telescopes.size(), 3u * kNumCategories);
  // nosym: seeds 500001, 500004, 500007 (the telescopes) instead of 500000 .. 500002.
  EXPECT_EQ(telescopes[0].name, "random_nosym_500001");
  EXPECT_EQ(telescopes[2].name, "random_nosym_500007");
  EXPECT_EQ(plain[0].name, "random_nosym_500000");
  for (size_t i = 3; i < telescopes.size(); ++i) EXPECT_EQ(telescopes[i].name, plain[i].name);
  // A category with none of the selected families has no shapes.
  selection = {};
  selection.only_families = {"cylinder"};
  const auto cylinders = MakeTrfeShapes(sim::TrfeSplit::kValidation, 3, selection);
  ASSERT_EQ(cylinders.size(), 3u);
  for (const sim::TrfeShape& shape : cylinders) {
    EXPECT_EQ(static_cast<int>(shape.category), static_cast<int>(sim::ShapeCategory::kAxial));
  }
}

}  // namespace
}  // namespace ncslam::trfe
