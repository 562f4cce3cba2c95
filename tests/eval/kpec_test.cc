#include "ncslam/eval/kpec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/test_util.h"

namespace ncslam::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A ground-truth sequence: the target 5-10 m in front of the camera, rotating.
io::PoseMap MakeGroundTruth(int num_frames, unsigned seed) {
  std::mt19937 rng(seed);
  io::PoseMap T_cam_obj;
  for (int k = 0; k < num_frames; ++k) {
    SE3 T = test::RandomPose(rng, M_PI, 1.0);
    T_cam_obj[k] = SE3(T.rotation(), T.translation() + Eigen::Vector3d(0.0, 0.0, 7.5));
  }
  return T_cam_obj;
}

KpecOptions Options(Alignment alignment) {
  KpecOptions options;
  options.alignment = alignment;
  return options;
}

TEST(KpecTest, TenDegreesAboutOneAxisIsTenDegrees) {
  const Eigen::Vector3d t(0.3, -0.2, 6.0);
  const Eigen::Quaterniond q_gt(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i);
    const Eigen::Quaterniond q = q_gt * Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDeg, axis));
    EXPECT_NEAR(RotationError(q, q_gt), 10.0 * kDeg, 1e-9 * kDeg);
    EXPECT_NEAR(RotationError(q_gt, q), 10.0 * kDeg, 1e-9 * kDeg);
  }
  io::PoseMap gt = {{0, SE3(q_gt, t)}};
  io::PoseMap est = {
      {0, SE3(q_gt * Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitZ())),
              t)}};
  const KpecResult result = ScoreKpec(gt, est, Options(Alignment::kTrf));
  EXPECT_NEAR(result.e_r / kDeg, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(result.e_t, 0.0);
  EXPECT_NEAR(result.e_p, 10.0 * kDeg, 1e-12);
}

TEST(KpecTest, SmallAnglesAreExact) {
  // acos(|w|) would lose half the digits here; the score must not.
  const Eigen::Quaterniond q_gt = Eigen::Quaterniond::Identity();
  for (double angle : {1e-3, 1e-6, 1e-9}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
    EXPECT_NEAR(RotationError(q, q_gt), angle, 1e-6 * angle);
  }
}

TEST(KpecTest, QuaternionSignDoesNotMatter) {
  const Eigen::Quaterniond q_gt(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0, 1, 1).normalized()));
  const Eigen::Quaterniond q =
      q_gt * Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()));
  Eigen::Quaterniond minus_q;
  minus_q.coeffs() = -q.coeffs();
  EXPECT_NEAR(RotationError(q, q_gt), 0.25, 1e-12);
  EXPECT_NEAR(RotationError(minus_q, q_gt), 0.25, 1e-12);
  Eigen::Quaterniond minus_q_gt;
  minus_q_gt.coeffs() = -q_gt.coeffs();
  EXPECT_NEAR(RotationError(q, minus_q_gt), 0.25, 1e-12);
}

TEST(KpecTest, TranslationOffsetOfKnownRelativeSize) {
  const Eigen::Vector3d t_gt(3.0, 0.0, 4.0);  // |t_gt| = 5
  EXPECT_NEAR(TranslationError(t_gt + Eigen::Vector3d(0.0, 0.1, 0.0), t_gt), 0.02, 1e-15);
  EXPECT_NEAR(TranslationError(t_gt * 1.1, t_gt), 0.1, 1e-15);
  EXPECT_THROW(TranslationError(t_gt, Eigen::Vector3d::Zero()), std::invalid_argument);

  const io::PoseMap gt = MakeGroundTruth(10, 1);
  io::PoseMap est;
  for (const auto& [k, T] : gt) {  // 3% of the range along the line of sight, at every frame
    est[k] = SE3(T.rotation(), 1.03 * T.translation());
  }
  const KpecResult result = ScoreKpec(gt, est, Options(Alignment::kTrf));
  EXPECT_NEAR(result.e_t, 0.03, 1e-12);
  EXPECT_NEAR(result.e_r, 0.0, 1e-12);
  EXPECT_NEAR(result.e_p, 0.03, 1e-12);
  ASSERT_EQ(result.frames.size(), 10u);
  for (const FrameScore& f : result.frames) EXPECT_NEAR(f.e_t, 0.03, 1e-12);
}

TEST(KpecTest, FirstFrameRemovesAConstantOffsetExactly) {
  const io::PoseMap gt = MakeGroundTruth(20, 2);
  std::mt19937 rng(3);
  const SE3 T_obj_srf = test::RandomPose(rng, 3.0, 2.0);  // the tracker's own frame
  io::PoseMap est;
  for (const auto& [k, T_cam_obj] : gt) est[k] = T_cam_obj * T_obj_srf;  // T_cam_srf

  const KpecResult aligned = ScoreKpec(gt, est, Options(Alignment::kFirstFrame));
  EXPECT_EQ(aligned.reference_frame, 0);
  EXPECT_LT(aligned.e_t, 1e-12);
  EXPECT_LT(aligned.e_r, 1e-12);
  EXPECT_LT((aligned.T_est_obj.Matrix() - T_obj_srf.Inverse().Matrix()).norm(), 1e-12);

  // The same estimates scored without alignment are far off: the test can fail.
  const KpecResult direct = ScoreKpec(gt, est, Options(Alignment::kTrf));
  EXPECT_GT(direct.e_p, 0.1);
}

TEST(KpecTest, FirstFrameIsTheFirstGroundTruthFrameWithAnEstimate) {
  const io::PoseMap gt = MakeGroundTruth(6, 4);
  std::mt19937 rng(5);
  const SE3 offset = test::RandomPose(rng, 1.0, 1.0);
  io::PoseMap est;
  for (const auto& [k, T] : gt) {
    if (k >= 2) est[k] = T * offset;
  }
  const KpecResult result = ScoreKpec(gt, est, Options(Alignment::kFirstFrame));
  EXPECT_EQ(result.reference_frame, 2);
  EXPECT_EQ(result.missing_frames, (std::vector<int>{0, 1}));
  EXPECT_LT(result.e_p, 1e-12);
}

TEST(KpecTest, TrfSymmetryCandidateScoresZero) {
  const io::PoseMap gt = MakeGroundTruth(8, 6);
  // A model symmetric under a half-turn about its X axis (e.g. a cylinder bus).
  const SE3 S(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())),
              Eigen::Vector3d::Zero());
  io::PoseMap est;
  for (const auto& [k, T] : gt) est[k] = (k % 2 == 0) ? T * S : T;

  KpecOptions options = Options(Alignment::kTrf);
  const KpecResult without = ScoreKpec(gt, est, options);
  EXPECT_NEAR(without.e_r, 0.5 * M_PI, 1e-9);  // half the frames are off by 180 degrees

  options.symmetries = {SE3::Identity(), S};
  const KpecResult with = ScoreKpec(gt, est, options);
  EXPECT_LT(with.e_r, 1e-12);
  EXPECT_LT(with.e_t, 1e-12);
  for (const FrameScore& f : with.frames) EXPECT_EQ(f.symmetry, f.frame % 2 == 0 ? 1 : 0);
}

TEST(KpecTest, MissingFramesAndIgnoredEstimatesAreCounted) {
  const io::PoseMap gt = MakeGroundTruth(10, 7);
  io::PoseMap est = gt;
  est.erase(3);
  est.erase(7);
  est[42] = gt.at(0);  // no ground truth for this one
  est[43] = gt.at(0);
  const KpecResult result = ScoreKpec(gt, est, Options(Alignment::kTrf));
  EXPECT_EQ(result.frames.size(), 8u);
  EXPECT_EQ(result.missing_frames, (std::vector<int>{3, 7}));
  EXPECT_EQ(result.num_ignored_estimates, 2);
  EXPECT_LT(result.e_p, 1e-12);
}

TEST(KpecTest, MeanOverFrames) {
  const Eigen::Vector3d t(0.0, 0.0, 10.0);
  const io::PoseMap gt = {{0, SE3(Eigen::Quaterniond::Identity(), t)},
                          {1, SE3(Eigen::Quaterniond::Identity(), t)}};
  const io::PoseMap est = {
      {0, SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())), t)},
      {1, SE3(Eigen::Quaterniond::Identity(), t + Eigen::Vector3d(0.5, 0.0, 0.0))}};
  const KpecResult result = ScoreKpec(gt, est, Options(Alignment::kTrf));
  EXPECT_NEAR(result.e_r, 0.1, 1e-12);
  EXPECT_NEAR(result.e_t, 0.025, 1e-12);
  EXPECT_NEAR(result.e_p, 0.125, 1e-12);
}

TEST(KpecTest, UnscorableInputsThrow) {
  const io::PoseMap gt = MakeGroundTruth(3, 8);
  EXPECT_THROW(ScoreKpec({}, gt, Options(Alignment::kTrf)), std::runtime_error);
  EXPECT_THROW(ScoreKpec(gt, {{10, gt.at(0)}}, Options(Alignment::kTrf)), std::runtime_error);
  const io::PoseMap at_camera = {{0, SE3()}};
  EXPECT_THROW(ScoreKpec(at_camera, at_camera, Options(Alignment::kTrf)), std::runtime_error);
}

TEST(KpecTest, AlignmentNames) {
  EXPECT_EQ(AlignmentName(Alignment::kFirstFrame), "first-frame");
  EXPECT_EQ(AlignmentName(Alignment::kTrf), "trf");
  EXPECT_EQ(ParseAlignment("first-frame"), Alignment::kFirstFrame);
  EXPECT_EQ(ParseAlignment("trf"), Alignment::kTrf);
  EXPECT_THROW(ParseAlignment("icp"), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
