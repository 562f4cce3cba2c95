// TRFE in the pipeline (frontends/trf_estimation.h): the view coverage of the memory pool, the
// merged keyframe cloud in the SRF, and the estimate of T_srf_trf through the TrfAlignment
// factor graph.
#include "ncslam/frontends/trf_estimation.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(EstimateTrf, SolvesTheAlignmentFactorAtThePredictionAndTheCentroid) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  const MemoryPool pool = BoxPool();
  FactorGraph graph;
  const TrfEstimate e = EstimateTrf(pool, predictor, TrfeConfig{}, 41, "coverage", graph);
  EXPECT_EQ(e.frame_index, 41);
  EXPECT_EQ(e.trigger, "coverage");
  EXPECT_EQ(e.keyframes, 3);
  EXPECT_EQ(e.cloud_points, 3 * 2400);
  EXPECT_GT(e.coverage, 0.3);
  // One factor only: the solution is the predicted rotation (up to the category's accepted
  // answers) and the merged cloud's centroid.
  const Eigen::Matrix3d R = e.T_srf_trf.rotation().toRotationMatrix();
  EXPECT_LT(trfe::CategoryRotationError(R, e.prediction.R_cloud_trf, e.prediction.category), 1e-4);
  const Eigen::Vector3d centroid =
      MergeKeyframeClouds(pool).leftCols<3>().cast<double>().colwise().mean();
  EXPECT_LT((e.T_srf_trf.translation() - centroid).norm(), 1e-5);
  // The estimate is the keyframe graph's T_srf_trf variable, held by one alignment factor.
  EXPECT_EQ(e.alignment_factors, 1);
  EXPECT_TRUE(graph.PoseValue(kTrfFrameKey).Matrix().isApprox(e.T_srf_trf.Matrix()));
}

// Each run adds one alignment factor to the same T_srf_trf: a second prediction is fused with
// the first (here the same cloud, so the estimate stays), not started afresh, and the frame
// variable is not re-created.
TEST(EstimateTrf, EveryPredictionJoinsTheOneTrfVariable) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  const MemoryPool pool = BoxPool();
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());  // a keyframe: untouched by the TRF's window
  const TrfEstimate first = EstimateTrf(pool, predictor, TrfeConfig{}, 41, "coverage", graph);
  const TrfEstimate second = EstimateTrf(pool, predictor, TrfeConfig{}, 60, "coverage", graph);
  EXPECT_EQ(second.alignment_factors, 2);
  EXPECT_EQ(graph.NumVariables(), 2u);
  EXPECT_EQ(graph.FactorsOf(kTrfFrameKey).size(), 2u);
  EXPECT_LT(RotationGeodesicDistance(first.T_srf_trf.rotation(), second.T_srf_trf.rotation()),
            1e-6);
  EXPECT_LT((first.T_srf_trf.translation() - second.T_srf_trf.translation()).norm(), 1e-6);
  EXPECT_EQ(graph.PoseValue(PoseKey(0)).Matrix(), SE3().Matrix());
}

TEST(EstimateTrf, AnEmptyPoolIsAClearError) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  MemoryPool pool(MemoryPoolConfig{});
  pool.Insert(KeyframeAt(0, LookingAt(Eigen::Vector3d::UnitZ(), 5.0), {{0, 0, 0}}, {{0, 0, 1}}));
  try {
    FactorGraph graph;
    EstimateTrf(pool, predictor, TrfeConfig{}, 0, "end of sequence", graph);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("target points"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam
