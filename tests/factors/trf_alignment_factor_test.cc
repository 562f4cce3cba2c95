#include "ncslam/factors/trf_alignment_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

const Key kTrf = MakeKey(kTrfKey, 0);

Eigen::Quaterniond About(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}
Eigen::Quaterniond Rx(double theta) { return About(Eigen::Vector3d::UnitX(), theta); }

// X or -X, Y or -Y (the two-fold category): {I, Rx(pi), Ry(pi), Rz(pi)}.
std::vector<Eigen::Quaterniond> TwoFold() {
  return {Eigen::Quaterniond::Identity(), Rx(M_PI), About(Eigen::Vector3d::UnitY(), M_PI),
          About(Eigen::Vector3d::UnitZ(), M_PI)};
}

TrfAlignmentOptions Options(std::vector<Eigen::Quaterniond> symmetries, bool axial) {
  TrfAlignmentOptions options;
  options.symmetries = std::move(symmetries);
  options.axial = axial;
  options.sigma_translation = 0.02;
  options.sigma_rotation = 0.05;
  return options;
}

// Axial about X, both ends alike (a cylinder): {I, Rz(pi)} times any Rx(theta).
TrfAlignmentOptions Cylinder() {
  return Options({Eigen::Quaterniond::Identity(), About(Eigen::Vector3d::UnitZ(), M_PI)}, true);
}

TEST(TrfAlignmentFactor, ZeroAtTruthAndAtEverySymmetricAnswer) {
  std::mt19937 rng(70);
  const SE3 T_m = test::RandomPose(rng, 3.0, 2.0);
  const Eigen::Quaterniond& q_m = T_m.rotation();
  const Eigen::Vector3d& t_m = T_m.translation();
  const TrfAlignmentOptions two_fold = Options(TwoFold(), false);
  for (const Eigen::Quaterniond& S : TwoFold()) {
    Eigen::Quaterniond q = q_m * S;
    EXPECT_LT(TrfAlignmentFactor::Residual(SE3(q, t_m), q_m, t_m, two_fold).norm(), 1e-12);
    q.coeffs() = -q.coeffs();  // the same rotation stored as -q
    EXPECT_LT(TrfAlignmentFactor::Residual(SE3(q, t_m), q_m, t_m, two_fold).norm(), 1e-12);
  }
  for (const Eigen::Quaterniond& S : Cylinder().symmetries) {
    for (double theta : {0.0, 0.4, -1.3, 2.9, M_PI}) {
      const SE3 T(q_m * S * Rx(theta), t_m);
      EXPECT_LT(TrfAlignmentFactor::Residual(T, q_m, t_m, Cylinder()).norm(), 1e-12) << theta;
    }
  }
  // Not an answer of the non-symmetric shape, nor of the discrete set.
  const SE3 T_turned(q_m * Rx(0.4), t_m);
  const TrfAlignmentOptions none = Options({Eigen::Quaterniond::Identity()}, false);
  EXPECT_NEAR(TrfAlignmentFactor::Residual(T_turned, q_m, t_m, none).norm(), 0.4, 1e-9);
  EXPECT_NEAR(TrfAlignmentFactor::Residual(T_turned, q_m, t_m, two_fold).norm(), 0.4, 1e-9);
}

TEST(TrfAlignmentFactor, PicksTheNearestAnswer) {
  std::mt19937 rng(71);
  const SE3 T_m = test::RandomPose(rng, 3.0, 2.0);
  const Eigen::Quaterniond& q_m = T_m.rotation();
  const Eigen::Vector3d d(0.02, -0.03, 0.01), dt(0.01, 0.0, -0.02);
  TrfAlignmentFactor two_fold(kTrf, q_m, T_m.translation(), Options(TwoFold(), false));
  const SE3 T(q_m * TwoFold()[2] * SO3Exp(d), T_m.translation() + dt);
  Vector6d expected, expected_whitened;
  expected << dt, d;
  expected_whitened << dt / 0.02, d / 0.05;  // the sigmas of Options()
  const Vector6d r = TrfAlignmentFactor::Residual(T, q_m, T_m.translation(), two_fold.options());
  EXPECT_LT((r - expected).norm(), 1e-9) << r.transpose();
  EXPECT_LT((two_fold.noise().Whiten(r) - expected_whitened).norm(), 1e-9);
  const TrfAnswer answer = two_fold.NearestAnswer(T.rotation());
  EXPECT_EQ(answer.symmetry, 2);
  EXPECT_NEAR(answer.angle, d.norm(), 1e-12);
  EXPECT_LT(RotationGeodesicDistance(answer.q_srf_trf, q_m * TwoFold()[2]), 1e-12);

  // Axial: a tilt orthogonal to X from the answer of the far end at theta = 1.1 is the
  // residual; a further turn about X moves the answer with it and leaves the residual alone.
  TrfAlignmentFactor cylinder(kTrf, q_m, T_m.translation(), Cylinder());
  const Eigen::Vector3d d_yz(0.0, 0.04, -0.03);
  for (double turn : {0.0, 0.5}) {
    const SE3 T_axial(q_m * Cylinder().symmetries[1] * Rx(1.1 + turn) * SO3Exp(d_yz),
                      T_m.translation());
    const Vector6d r_axial =
        TrfAlignmentFactor::Residual(T_axial, q_m, T_m.translation(), Cylinder());
    EXPECT_LT(r_axial.head<3>().norm(), 1e-12);
    EXPECT_LT((r_axial.tail<3>() - d_yz).norm(), 1e-9) << r_axial.transpose();
    const TrfAnswer a = cylinder.NearestAnswer(T_axial.rotation());
    EXPECT_EQ(a.symmetry, 1);
    EXPECT_NEAR(a.theta, 1.1 + turn, 1e-12);
    EXPECT_NEAR(a.angle, d_yz.norm(), 1e-12);
  }
}

TEST(TrfAlignmentFactor, RejectsBadInput) {
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const double nan = std::nan("");
  EXPECT_NO_THROW(TrfAlignmentFactor(kTrf, I, t, {}));
  EXPECT_THROW(TrfAlignmentFactor(kTrf, Eigen::Quaterniond(0, 0, 0, 0), t, {}),
               std::invalid_argument);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, Eigen::Quaterniond(nan, 0, 0, 1), t, {}),
               std::invalid_argument);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, Eigen::Vector3d(0, nan, 0), {}), std::invalid_argument);
  for (double sigma : {0.0, -0.1, nan, std::numeric_limits<double>::infinity()}) {
    TrfAlignmentOptions bad_t, bad_r;
    bad_t.sigma_translation = sigma;
    bad_r.sigma_rotation = sigma;
    EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, bad_t), std::invalid_argument) << sigma;
    EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, bad_r), std::invalid_argument) << sigma;
  }
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, Options({}, false)), std::invalid_argument);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, Options({Rx(M_PI), I}, false)),
               std::invalid_argument);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, Options({I, Eigen::Quaterniond(0, 0, 0, 0)}, true)),
               std::invalid_argument);
  TrfAlignmentOptions bad_kernel;
  bad_kernel.kernel = RobustKernel::Huber(0.0);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, bad_kernel), std::invalid_argument);
  EXPECT_THROW(TrfAlignmentFactor::Residual(SE3(), I, t, Options({}, false)),
               std::invalid_argument);
  TrfAlignmentOptions wrong_dim;
  wrong_dim.noise = NoiseModel::Unit(3);
  EXPECT_THROW(TrfAlignmentFactor(kTrf, I, t, wrong_dim), std::invalid_argument);
}

// The options' sigmas and kernel are a diagonal noise model; an explicit one replaces them.
TEST(TrfAlignmentFactor, NoiseModelFromSigmasOrGiven) {
  const TrfAlignmentFactor from_sigmas(kTrf, Eigen::Quaterniond::Identity(),
                                       Eigen::Vector3d::Zero(), Options(TwoFold(), false));
  Vector6d inverse_sigmas;
  inverse_sigmas << Eigen::Vector3d::Constant(1 / 0.02), Eigen::Vector3d::Constant(1 / 0.05);
  EXPECT_TRUE(from_sigmas.noise().IsDiagonal());
  EXPECT_LT((from_sigmas.noise().sqrt_information().diagonal() - inverse_sigmas).norm(), 1e-12);
  EXPECT_EQ(from_sigmas.noise().kernel().type, RobustKernel::Type::kNone);
  TrfAlignmentOptions given = Options(TwoFold(), false);
  Matrix6d L = Matrix6d::Identity() * 7.0;
  L(0, 4) = 2.0;
  given.noise = NoiseModel::SqrtInformation(L).Robust(RobustKernel::Cauchy(1.0));
  const TrfAlignmentFactor explicit_noise(kTrf, Eigen::Quaterniond::Identity(),
                                          Eigen::Vector3d::Zero(), given);
  EXPECT_TRUE(explicit_noise.noise().sqrt_information().isApprox(L));
  EXPECT_EQ(explicit_noise.noise().kernel().type, RobustKernel::Type::kCauchy);
}

TEST(TrfAlignmentFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(72);
  const TrfAlignmentOptions cases[] = {Options({Eigen::Quaterniond::Identity()}, false),
                                       Options(TwoFold(), false), Cylinder()};
  for (const TrfAlignmentOptions& options : cases) {
    for (int trial = 0; trial < 20; ++trial) {
      const SE3 T_m = test::RandomPose(rng, 3.0, 2.0);
      FactorGraph graph;
      // Up to 2.5 rad from an answer: Log's Jacobian grows towards pi.
      graph.AddPose(kTrf, SE3(T_m.rotation() * options.symmetries.back(), T_m.translation()) *
                              test::RandomPose(rng, 2.5, 0.5));
      TrfAlignmentFactor factor(kTrf, T_m.rotation(), T_m.translation(), options);
      test::ExpectJacobiansMatch(factor, graph);
    }
  }
}

// One prior on a free T_srf_trf starting at T_start; the solved value.
SE3 SolveOne(const SE3& T_m, const TrfAlignmentOptions& options, const SE3& T_start) {
  FactorGraph graph;
  graph.AddPose(kTrf, T_start);
  graph.AddFactor(
      std::make_unique<TrfAlignmentFactor>(kTrf, T_m.rotation(), T_m.translation(), options));
  const SolveReport report = CeresBackend().Solve(graph);
  EXPECT_TRUE(report.usable) << report.message;
  return graph.Get<PoseVariable>(kTrf).value();
}

TEST(TrfAlignmentFactor, RecoversTheNearestAnswerFromThirtyDegreesOff) {
  std::mt19937 rng(73);
  const double thirty = 30.0 * M_PI / 180;
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 T_m = test::RandomPose(rng, 3.0, 2.0);
    const Eigen::Vector3d t_start = T_m.translation() + 0.3 * test::RandomUnit(rng);
    // Two-fold: 30 degrees off R_m * S_2 (the other answers are 150 degrees or more away).
    const Eigen::Quaterniond q_answer = T_m.rotation() * TwoFold()[2];
    const SE3 T = SolveOne(T_m, Options(TwoFold(), false),
                           SE3(q_answer * SO3Exp(thirty * test::RandomUnit(rng)), t_start));
    EXPECT_LT(RotationGeodesicDistance(T.rotation(), q_answer), 1e-6);
    EXPECT_LT((T.translation() - T_m.translation()).norm(), 1e-6);
    // Cylinder: 30 degrees off the far end's answer at theta = 0.8, tilted and turned at once;
    // it ends on an answer of the far end (of zero residual).
    TrfAlignmentFactor cylinder(kTrf, T_m.rotation(), T_m.translation(), Cylinder());
    const Eigen::Quaterniond q_start = T_m.rotation() * Cylinder().symmetries[1] * Rx(0.8) *
                                       SO3Exp(thirty * test::RandomUnit(rng));
    const SE3 T_axial = SolveOne(T_m, Cylinder(), SE3(q_start, t_start));
    const TrfAnswer start = cylinder.NearestAnswer(q_start);
    const TrfAnswer end = cylinder.NearestAnswer(T_axial.rotation());
    EXPECT_EQ(end.symmetry, 1);
    EXPECT_LT(end.angle, 1e-6);
    // The twist about X is free; the solve moves it only through the tilt's second-order
    // coupling (measured: up to 0.02 rad for a 30 degree start).
    EXPECT_NEAR(end.theta, start.theta, 0.05);
  }
}

// 20 noisy TRFE answers of one truth (1 cm / 2 degrees per axis; each reported as any of the
// four accepted answers, as the network may) and 3 gross outliers (any rotation, 30 cm off),
// solved from 30 degrees off the answer R_true * S_1. Returns the errors to that answer.
struct AlignmentError {
  double rotation = 0.0;
  double translation = 0.0;
};
AlignmentError SolveNoisyWithOutliers(std::mt19937& rng, RobustKernel kernel) {
  const double deg = M_PI / 180;
  std::normal_distribution<double> n_t(0.0, 0.01), n_r(0.0, 2.0 * deg);
  std::uniform_int_distribution<int> any_answer(0, 3);
  const SE3 T_true = test::RandomPose(rng, 3.0, 2.0);
  TrfAlignmentOptions options = Options(TwoFold(), false);
  options.sigma_translation = 0.01;
  options.sigma_rotation = 2.0 * deg;
  options.kernel = kernel;
  FactorGraph graph;
  const Eigen::Quaterniond q_answer = T_true.rotation() * TwoFold()[1];
  graph.AddPose(kTrf, SE3(q_answer * SO3Exp(30 * deg * test::RandomUnit(rng)),
                          T_true.translation() + 0.3 * test::RandomUnit(rng)));
  for (int k = 0; k < 23; ++k) {
    const Eigen::Vector3d d_r(n_r(rng), n_r(rng), n_r(rng)), d_t(n_t(rng), n_t(rng), n_t(rng));
    Eigen::Quaterniond q = T_true.rotation() * TwoFold()[any_answer(rng)] * SO3Exp(d_r);
    Eigen::Vector3d t = T_true.translation() + d_t;
    if (k >= 20) {
      q = T_true.rotation() * test::RandomPose(rng, M_PI, 0.0).rotation();
      t = T_true.translation() + 0.3 * test::RandomUnit(rng);
    }
    graph.AddFactor(std::make_unique<TrfAlignmentFactor>(kTrf, q, t, options));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  EXPECT_TRUE(report.usable) << report.message;
  const SE3 T = graph.Get<PoseVariable>(kTrf).value();
  return {RotationGeodesicDistance(T.rotation(), q_answer),
          (T.translation() - T_true.translation()).norm()};
}

// Bounds: the mean of 20 inliers errs by 2 / sqrt(20) = 0.45 degrees per axis (0.72 mean angle,
// 1.5 at the 99th percentile of 0.45 chi_3) and 2.2 mm per axis (7.5 mm at the 99th
// percentile); Huber caps each outlier's pull at width / N = 0.1 sigma, so 3 outliers shift the
// answer by at most 0.6 degrees and 3 mm. Measured over 300 trials: mean 0.79 degrees, max 2.0,
// max 9 mm; without the kernel the outliers pull the mean to 5.3 degrees (max 13).
TEST(TrfAlignmentFactor, RobustAlignmentOfNoisyAnswersWithOutliers) {
  std::mt19937 rng(74);
  const double deg = M_PI / 180;
  const int trials = 50;
  double robust_mean = 0.0, plain_mean = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    std::mt19937 rng_plain = rng;  // the same data without the kernel
    const AlignmentError robust = SolveNoisyWithOutliers(rng, RobustKernel::Huber(2.0));
    const AlignmentError plain = SolveNoisyWithOutliers(rng_plain, RobustKernel::None());
    EXPECT_LT(robust.rotation, 2.5 * deg) << "trial " << trial;
    EXPECT_LT(robust.translation, 0.012) << "trial " << trial;
    robust_mean += robust.rotation / trials;
    plain_mean += plain.rotation / trials;
  }
  EXPECT_LT(robust_mean, 1.0 * deg);
  EXPECT_GT(plain_mean, 3.0 * deg);
}

}  // namespace
}  // namespace ncslam
