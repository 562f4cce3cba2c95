// TRFE in the pipeline (frontends/trf_estimation.h): the view coverage of the memory pool, the
// merged keyframe cloud in the SRF, and the estimate of T_srf_trf through the TrfAlignment
// factor graph.
#include "ncslam/frontends/trf_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A camera `range` metres from the SRF origin along the unit direction `view`, looking at it.
SE3 LookingAt(const Eigen::Vector3d& view, double range) {
  const Eigen::Vector3d z = -view.normalized();  // optical axis towards the origin
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized(), y = z.cross(x);
  Eigen::Matrix3d R_srf_cam;
  R_srf_cam << x, y, z;
  const SE3 T_srf_cam(R_srf_cam, range * view.normalized());
  return T_srf_cam.Inverse();
}

std::shared_ptr<Keyframe> KeyframeAt(int index, const SE3& T_cam_srf,
                                     const std::vector<Eigen::Vector3d>& p_srf,
                                     const std::vector<Eigen::Vector3d>& n_srf) {
  auto kf = std::make_shared<Keyframe>();
  kf->frame_index = index;
  kf->T_cam_srf = T_cam_srf;
  const Eigen::Matrix3d R_cam_srf = T_cam_srf.rotation().toRotationMatrix();
  for (size_t i = 0; i < p_srf.size(); ++i) {
    kf->p_cam.push_back(T_cam_srf * p_srf[i]);
    kf->n_cam.push_back(R_cam_srf * n_srf[i]);
  }
  return kf;
}

TEST(ViewCoverage, OneViewCoversACapAndOppositeViewsAddUp) {
  MemoryPool pool(MemoryPoolConfig{});
  EXPECT_EQ(ViewCoverage(pool, 45.0), 0.0);
  pool.Insert(KeyframeAt(0, LookingAt(Eigen::Vector3d::UnitZ(), 10.0), {}, {}));
  const double cap = (1.0 - std::cos(45.0 * kDeg)) / 2.0;  // 0.146 of the sphere
  EXPECT_NEAR(ViewCoverage(pool, 45.0), cap, 0.03);
  // A second camera 5 degrees away adds (almost) nothing; the opposite side doubles it.
  pool.Insert(KeyframeAt(1, LookingAt(Eigen::Vector3d(0.087, 0, 1), 10.0), {}, {}));
  EXPECT_NEAR(ViewCoverage(pool, 45.0), cap, 0.04);
  pool.Insert(KeyframeAt(2, LookingAt(-Eigen::Vector3d::UnitZ(), 10.0), {}, {}));
  EXPECT_NEAR(ViewCoverage(pool, 45.0), 2 * cap, 0.05);
  // Six views along the axes cover most of the sphere; the range does not matter.
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                   Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)}) {
    pool.Insert(KeyframeAt(pool.size(), LookingAt(v, 40.0), {}, {}));
  }
  EXPECT_GT(ViewCoverage(pool, 45.0), 0.8);
  EXPECT_EQ(ViewCoverage(pool, 180.0), 1.0);
}

TEST(MergeKeyframeClouds, PointsAndNormalsReturnToTheSrf) {
  MemoryPool pool(MemoryPoolConfig{});
  const std::vector<Eigen::Vector3d> p = {{0.1, 0.2, 0.3}, {-0.5, 0.0, 0.2}};
  const std::vector<Eigen::Vector3d> n = {Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, 0.6, 0.8)};
  pool.Insert(KeyframeAt(0, LookingAt(Eigen::Vector3d(1, 2, 3), 7.0), p, n));
  pool.Insert(KeyframeAt(1, LookingAt(Eigen::Vector3d(-3, 1, 0.5), 9.0), p, n));
  const trfe::CloudMatrix6f cloud = MergeKeyframeClouds(pool);
  ASSERT_EQ(cloud.rows(), 4);
  for (int row = 0; row < 4; ++row) {
    EXPECT_LT((cloud.block<1, 3>(row, 0).transpose().cast<double>() - p[row % 2]).norm(), 1e-5);
    EXPECT_LT((cloud.block<1, 3>(row, 3).transpose().cast<double>() - n[row % 2]).norm(), 1e-5);
  }
}

// A box-shaped target seen from three sides, as a pool would hold it.
MemoryPool BoxPool() {
  std::vector<Eigen::Vector3d> p, n;
  const Eigen::Vector3d half(1.5, 0.8, 0.4);
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      for (int i = 0; i < 400; ++i) {
        Eigen::Vector3d q = Eigen::Vector3d::Random().cwiseProduct(half);
        q[axis] = sign * half[axis];
        p.push_back(q);
        n.push_back(sign * Eigen::Vector3d::Unit(axis));
      }
    }
  }
  MemoryPool pool(MemoryPoolConfig{});
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, 0.5, -1), Eigen::Vector3d(0.2, -1, 0.4)}) {
    pool.Insert(KeyframeAt(pool.size(), LookingAt(v, 12.0), p, n));
  }
  return pool;
}

// A predictor with a small untrained network (its answers are arbitrary but deterministic).
trfe::TrfePredictor SmallPredictor() {
  test::ScopedTempDir dir;
  trfe::TrfeNet net(test::SmallNetOptions());
  trfe::SaveTrfeWeights(net, dir.path() / "w.pt");
  return trfe::TrfePredictor(dir.path() / "w.pt");
}

TEST(TrfFusion, OnePredictionGivesItsRotationAndTheAreaUniformCentroid) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  const MemoryPool pool = BoxPool();
  FactorGraph graph;
  TrfFusion fusion(TrfeConfig{}, graph);
  EXPECT_TRUE(fusion.Due(pool) == (pool.size() >= TrfeConfig{}.min_keyframes));
  const TrfEstimate e = fusion.Predict(pool, predictor, 41, "coverage");
  ASSERT_EQ(e.predictions.size(), 1u);
  EXPECT_EQ(e.latest().frame_index, 41);
  EXPECT_EQ(e.latest().trigger, "coverage");
  EXPECT_EQ(e.latest().keyframes, 3);
  EXPECT_EQ(e.latest().cloud_points, 3 * 2400);
  EXPECT_GT(e.latest().coverage, 0.3);
  // One prediction: the solution is its rotation (up to the category's accepted answers) and
  // the cloud's area-uniform centroid, which for this box is its centre.
  const Eigen::Matrix3d R = e.T_srf_trf.rotation().toRotationMatrix();
  EXPECT_LT(trfe::CategoryRotationError(R, e.latest().prediction.R_cloud_trf,
                                        e.latest().prediction.category),
            1e-4);
  EXPECT_LT(e.T_srf_trf.translation().norm(), 0.05);
  // Alone it is not confident (the rule asks for two agreeing predictions).
  EXPECT_FALSE(e.confident);
  EXPECT_EQ(e.supporting, 1);
  // The estimate is the keyframe graph's T_srf_trf variable: one rotation factor and the origin.
  EXPECT_EQ(e.alignment_factors, 2);
  EXPECT_TRUE(graph.PoseValue(kTrfFrameKey).Matrix().isApprox(e.T_srf_trf.Matrix()));
  EXPECT_FALSE(fusion.HasNewKeyframes(pool));
}

// A known answer from predictions with an outlier: three predictions near R_true (a few degrees
// of noise), one of them reported as a symmetric (two-fold) answer, and two flipped ones (X
// reversed). The fused rotation is the majority's, the flipped ones do not support it, and the
// estimate is confident; the first prediction made being a flipped one changes nothing.
TrfPrediction Record(const Eigen::Matrix3d& R, int category, double confidence, int frame) {
  TrfPrediction r;
  r.frame_index = frame;
  r.trigger = "test";
  r.prediction.R_cloud_trf = R;
  r.prediction.category = category;
  r.prediction.category_name = trfe::CategoryName(category);
  r.prediction.confidence = confidence;
  r.prediction.direction_confidence = 1.0;
  r.prediction.scale = 2.0;
  r.origin = Eigen::Vector3d(1, 2, 3);
  return r;
}

TEST(TrfFusion, TheMajorityWinsOverFlippedPredictionsWhicheverComesFirst) {
  const Eigen::Matrix3d R_true = test::AngleAxis(0.8, Eigen::Vector3d(1, -2, 0.5).normalized());
  const Eigen::Matrix3d flip = test::AngleAxis(M_PI, Eigen::Vector3d::UnitZ());  // X reversed
  auto noisy = [&](double deg, const Eigen::Vector3d& axis) -> Eigen::Matrix3d {
    return R_true * test::AngleAxis(deg * kDeg, axis.normalized());
  };
  for (bool flipped_first : {false, true}) {
    FactorGraph graph;
    TrfFusion fusion(TrfeConfig{}, graph);
    if (flipped_first) fusion.Add(Record(R_true * flip, trfe::kNoSymmetry, 0.9, 10));
    fusion.Add(Record(noisy(3, {1, 0, 0}), trfe::kNoSymmetry, 0.9, 20));
    fusion.Add(Record(noisy(2, {0, 1, 1}) * test::AngleAxis(M_PI, Eigen::Vector3d::UnitX()),
                      trfe::kTwoFold, 0.8, 30));
    if (!flipped_first) fusion.Add(Record(R_true * flip, trfe::kNoSymmetry, 0.9, 40));
    fusion.Add(Record(noisy(4, {0, 0, 1}), trfe::kNoSymmetry, 0.9, 50));
    const TrfEstimate& e =
        fusion.Add(Record(R_true * flip * test::AngleAxis(0.05, Eigen::Vector3d::UnitY()),
                          trfe::kNoSymmetry, 0.7, 60));
    EXPECT_LT(RotationGeodesicDistance(e.T_srf_trf.rotation(), Eigen::Quaterniond(R_true)),
              4.0 * kDeg)
        << "flipped first: " << flipped_first;
    EXPECT_EQ(e.supporting, 3);
    EXPECT_TRUE(e.confident);
    for (const TrfPrediction& r : e.predictions) {
      EXPECT_EQ(r.supports, r.angle_deg <= TrfeConfig{}.agree_deg);
      // The answer the fusion took from it is angle_deg from the fused rotation.
      EXPECT_NEAR(RotationGeodesicDistance(r.answer_srf_trf, e.T_srf_trf.rotation()),
                  r.angle_deg * kDeg, 1e-9);
    }
    // The two-fold prediction was given as its X-flipped twin; the fusion took the other one.
    const TrfPrediction& twofold = e.predictions[flipped_first ? 2 : 1];
    ASSERT_EQ(twofold.prediction.category, trfe::kTwoFold);
    EXPECT_LT(RotationGeodesicDistance(twofold.answer_srf_trf, Eigen::Quaterniond(R_true)),
              3.0 * kDeg);
    EXPECT_GT(RotationGeodesicDistance(Eigen::Quaterniond(twofold.prediction.R_cloud_trf),
                                       Eigen::Quaterniond(R_true)),
              170.0 * kDeg);
    EXPECT_NEAR(e.T_srf_trf.translation().x(), 1.0, 1e-3);
    EXPECT_EQ(e.alignment_factors, 6);
  }
}

// Predictions that disagree everywhere are fused but never confident.
TEST(TrfFusion, DisagreeingPredictionsAreNotConfident) {
  FactorGraph graph;
  TrfFusion fusion(TrfeConfig{}, graph);
  const TrfEstimate* e = nullptr;
  for (int k = 0; k < 4; ++k) {
    e = &fusion.Add(Record(test::AngleAxis(0.7 * k, Eigen::Vector3d(1, 1, k).normalized()),
                           trfe::kNoSymmetry, 0.9, k));
  }
  EXPECT_FALSE(e->confident);
  EXPECT_LE(e->supporting, 1);
}

// A prediction from a better input (input_weight, trfe.model_weight for the model mesh) counts
// that many times: alone it outweighs two agreeing pool predictions, at weight 1 it does not.
TEST(TrfFusion, TheInputWeightScalesAPredictionsPull) {
  const Eigen::Matrix3d R_pool = test::AngleAxis(0.4, Eigen::Vector3d(1, 0, 1).normalized());
  const Eigen::Matrix3d R_model = R_pool * test::AngleAxis(M_PI, Eigen::Vector3d::UnitZ());
  for (const double input_weight : {1.0, 4.0}) {
    FactorGraph graph;
    TrfFusion fusion(TrfeConfig{}, graph);
    fusion.Add(Record(R_pool, trfe::kNoSymmetry, 0.9, 10));
    fusion.Add(Record(R_pool * test::AngleAxis(2.0 * kDeg, Eigen::Vector3d::UnitX()),
                      trfe::kNoSymmetry, 0.9, 20));
    TrfPrediction model = Record(R_model, trfe::kNoSymmetry, 0.9, 30);
    model.input_weight = input_weight;
    const TrfEstimate& e = fusion.Add(model);
    EXPECT_NEAR(e.latest().weight, 0.9 * input_weight, 1e-12);
    const Eigen::Matrix3d& winner = input_weight > 1.0 ? R_model : R_pool;
    EXPECT_LT(RotationGeodesicDistance(e.T_srf_trf.rotation(), Eigen::Quaterniond(winner)),
              3.0 * kDeg)
        << "input weight " << input_weight;
  }
}

// The origin from the model replaces the cloud's centroid; the rotation stays.
TEST(TrfFusion, SetOriginMovesOnlyTheTranslation) {
  FactorGraph graph;
  TrfFusion fusion(TrfeConfig{}, graph);
  EXPECT_THROW(fusion.SetOrigin(Eigen::Vector3d::Zero(), 0.01, "mesh"), std::logic_error);
  const Eigen::Matrix3d R = test::AngleAxis(0.3, Eigen::Vector3d::UnitY());
  const TrfEstimate before = fusion.Add(Record(R, trfe::kNoSymmetry, 0.9, 1));
  const TrfEstimate& after = fusion.SetOrigin(Eigen::Vector3d(-1, 0.5, 4), 0.01, "mesh");
  EXPECT_LT((after.T_srf_trf.translation() - Eigen::Vector3d(-1, 0.5, 4)).norm(), 1e-6);
  EXPECT_LT(RotationGeodesicDistance(after.T_srf_trf.rotation(), before.T_srf_trf.rotation()),
            1e-6);
  EXPECT_EQ(after.origin_source, "mesh");
  EXPECT_EQ(after.alignment_factors, 2);  // the origin factor was replaced, not added
  // Later predictions keep the mesh's origin.
  const TrfEstimate& later = fusion.Add(Record(R, trfe::kNoSymmetry, 0.9, 2));
  EXPECT_LT((later.T_srf_trf.translation() - Eigen::Vector3d(-1, 0.5, 4)).norm(), 1e-6);
  EXPECT_THROW(fusion.SetOrigin(Eigen::Vector3d(NAN, 0, 0), 0.01, "mesh"), std::invalid_argument);
}

// The faces of a box (half extents 1.5, 0.8, 0.4 along its body axes R, centre c) that face
// +X, +Y and +Z: a target seen from one corner, as three keyframes from that side hold it.
MemoryPool OneSidedBoxPool(const Eigen::Matrix3d& R, const Eigen::Vector3d& c) {
  const Eigen::Vector3d half(1.5, 0.8, 0.4);
  std::vector<Eigen::Vector3d> p, n;
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < 1500; ++i) {
      Eigen::Vector3d q = Eigen::Vector3d::Random().cwiseProduct(half);
      q[axis] = half[axis];
      p.push_back(R * q + c);
      n.push_back(R.col(axis));
    }
  }
  MemoryPool pool(MemoryPoolConfig{});
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 0.5, 0.8), Eigen::Vector3d(0.6, 1, 1)}) {
    pool.Insert(KeyframeAt(pool.size(), LookingAt(R * v, 12.0), p, n));
  }
  return pool;
}

// symmetric_origin: once the predictions supporting the fused frame call it symmetric, the
// origin moves from the centroid of the side seen to the middle of the box; predictions that
// call it asymmetric keep the centroid.
TEST(TrfFusion, SymmetricPredictionsCentreTheOriginOnTheExtent) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  const Eigen::Matrix3d R = test::AngleAxis(0.8, Eigen::Vector3d(1, -2, 0.5).normalized());
  const Eigen::Vector3d centre(0.3, -0.2, 0.5);
  const MemoryPool pool = OneSidedBoxPool(R, centre);
  for (int category : {trfe::kSquare, trfe::kNoSymmetry}) {
    FactorGraph graph;
    TrfFusion fusion(TrfeConfig{}, graph);
    const Eigen::Vector3d centroid =
        fusion.Predict(pool, predictor, 10, "coverage").latest().origin;
    ASSERT_GT((centroid - centre).norm(), 0.3);
    for (int frame : {20, 30}) {
      TrfPrediction record = Record(R, category, 0.9, frame);
      record.origin = centroid;
      fusion.Add(record);
    }
    const TrfEstimate& e = fusion.estimate();
    // (The small network's own prediction pulls a little.)
    ASSERT_LT(trfe::CategoryRotationError(e.T_srf_trf.rotation().toRotationMatrix(), R, category),
              1.0 * kDeg);
    if (category == trfe::kSquare) {
      EXPECT_LT((e.T_srf_trf.translation() - centre).norm(), 0.05);
      EXPECT_NE(e.origin_source.find("centred along X, Y, Z"), std::string::npos)
          << e.origin_source;
    } else {
      EXPECT_LT((e.T_srf_trf.translation() - centroid).norm(), 1e-3);
      EXPECT_EQ(e.origin_source, "area-uniform centroid of the merged keyframe cloud");
    }
  }
  // Off: the centroid whatever the category.
  TrfeConfig off;
  off.symmetric_origin = false;
  FactorGraph graph;
  TrfFusion fusion(off, graph);
  const Eigen::Vector3d centroid = fusion.Predict(pool, predictor, 10, "coverage").latest().origin;
  for (int frame : {20, 30}) {
    TrfPrediction record = Record(R, trfe::kSquare, 0.9, frame);
    record.origin = centroid;
    fusion.Add(record);
  }
  EXPECT_LT((fusion.estimate().T_srf_trf.translation() - centroid).norm(), 1e-3);
}

// learned_origin: with weights that have a learned origin the fused origin is the prediction's
// (here a known offset from the seen centroid, from a regressor's bias alone); off, or with
// weights without one, the area-uniform centroid.
TEST(TrfFusion, TheLearnedOriginIsUsedWhereTheWeightsHaveOne) {
  test::ScopedTempDir dir;
  trfe::TrfeNet net(test::SmallNetOptions());
  trfe::TrfeOriginRegressor r;
  const int rows = static_cast<int>(net->FeatureWidth()) + trfe::kOriginQuantileFeatures + 1;
  for (int k = 0; k < net->options().num_categories; ++k) {
    r.weights.push_back(Eigen::MatrixXd::Zero(rows, 3));
    r.weights.back()(rows - 1, 0) = 0.4;  // 0.4 radii along the input frame's first axis
  }
  net->set_origin_regressor(r);
  trfe::SaveTrfeWeights(net, dir.path() / "w.pt");
  const trfe::TrfePredictor predictor(dir.path() / "w.pt");
  const MemoryPool pool = BoxPool();
  TrfeConfig config;
  EXPECT_FALSE(config.learned_origin);  // off by default
  config.learned_origin = true;
  config.symmetric_origin = false;  // whatever category the untrained network answers
  FactorGraph graph;
  TrfFusion fusion(config, graph);
  const TrfEstimate e = fusion.Predict(pool, predictor, 41, "coverage");
  ASSERT_TRUE(e.latest().prediction.has_origin);
  EXPECT_LT((e.latest().origin - e.latest().prediction.origin).norm(), 1e-12);
  EXPECT_LT((e.T_srf_trf.translation() - e.latest().prediction.origin).norm(), 1e-3);
  const double scale = e.latest().prediction.scale;
  EXPECT_NEAR(e.T_srf_trf.translation().norm(), 0.4 * scale, 0.05 * scale);  // box centre: 0
  EXPECT_EQ(e.origin_source.rfind("learned origin", 0), 0u) << e.origin_source;

  config.learned_origin = false;
  FactorGraph graph_off;
  TrfFusion off(config, graph_off);
  const TrfEstimate e_off = off.Predict(pool, predictor, 41, "coverage");
  EXPECT_LT(e_off.T_srf_trf.translation().norm(), 0.05);
  EXPECT_EQ(e_off.origin_source, "area-uniform centroid of the merged keyframe cloud");
}

// The schedule: the first prediction needs min_keyframes and min_coverage; the next one
// rerun_keyframes new keyframes.
TEST(TrfFusion, PredictsAgainAfterNewKeyframes) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  MemoryPool pool = BoxPool();
  TrfeConfig config;
  config.min_keyframes = 3;
  config.rerun_keyframes = 2;
  config.rerun_coverage = 1.0;  // only new keyframes count here
  FactorGraph graph;
  TrfFusion fusion(config, graph);
  ASSERT_TRUE(fusion.Due(pool));
  fusion.Predict(pool, predictor, 10, "coverage");
  EXPECT_FALSE(fusion.Due(pool));
  const Keyframe& any = *pool.keyframes().front();
  pool.Insert(KeyframeAt(100, LookingAt(Eigen::Vector3d(1, 1, 1.1), 12.0), {}, {}));
  EXPECT_TRUE(fusion.HasNewKeyframes(pool));
  EXPECT_FALSE(fusion.Due(pool));
  pool.Insert(KeyframeAt(101, LookingAt(Eigen::Vector3d(1, 1.1, 1), 12.0), {}, {}));
  EXPECT_TRUE(fusion.Due(pool));
  (void)any;
}

TEST(TrfFusion, AnEmptyPoolIsAClearError) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  MemoryPool pool(MemoryPoolConfig{});
  pool.Insert(KeyframeAt(0, LookingAt(Eigen::Vector3d::UnitZ(), 5.0), {{0, 0, 0}}, {{0, 0, 1}}));
  try {
    FactorGraph graph;
    TrfFusion(TrfeConfig{}, graph).Predict(pool, predictor, 0, "end of sequence");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("target points"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam
