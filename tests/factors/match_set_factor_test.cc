#include "ncslam/factors/match_set_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/factors/point_to_plane_factor.h"
#include "tests/synthetic_window.h"

namespace ncslam {
namespace {

// Matches between two views of a box, some displaced by `outlier` metres.
std::vector<PointMatch> BoxMatches(const SE3& T_i, const SE3& T_j, int count, double outlier,
                                   std::mt19937& rng) {
  std::vector<PointMatch> matches;
  for (int k = 0; k < count; ++k) {
    const test::SurfacePoint s = test::RandomBoxSurfacePoint(rng, {0.8, 0.5, 0.4});
    PointMatch m{T_i * s.p, T_i.rotation() * s.n, T_j * s.p, T_j.rotation() * s.n};
    if (k % 3 == 0) m.p_j += outlier * test::RandomUnit(rng);
    if (k % 4 == 0) m.n_j = SO3Exp(0.5 * test::RandomUnit(rng)) * m.n_j;
    matches.push_back(m);
  }
  return matches;
}

TEST(MatchSetFactor, ZeroAtTruth) {
  std::mt19937 rng(60);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
  MatchSetFactor factor(PoseKey(0), PoseKey(1), BoxMatches(T_i, T_j, 30, 0.0, rng), {});
  // Every 4th normal was turned by 0.5 rad: only those contribute.
  MatchSetFactor clean(PoseKey(0), PoseKey(1),
                       [&] {
                         auto m = BoxMatches(T_i, T_j, 30, 0.0, rng);
                         for (auto& x : m)
                           x.n_j = T_j.rotation() * (T_i.rotation().conjugate() * x.n_i);
                         return m;
                       }(),
                       {});
  EXPECT_LT(clean.Cost(T_i, T_j), 1e-20);
  EXPECT_GT(factor.Cost(T_i, T_j), 0.0);
  EXPECT_EQ(clean.ResidualSize(), 7);
}

// The factor's cost is exactly the sum of the per-match PointToPoint and NormalAngle factors'.
TEST(MatchSetFactor, CostEqualsPerMatchFactors) {
  std::mt19937 rng(61);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
  const std::vector<PointMatch> matches = BoxMatches(T_i, T_j, 60, 0.3, rng);
  const SE3 T_j_off = T_j * test::RandomPose(rng, 0.05, 0.02);
  MatchSetOptions options;
  options.huber_width = 0.02;
  FactorGraph aggregated, per_match;
  for (FactorGraph* g : {&aggregated, &per_match}) {
    g->AddPose(PoseKey(0), T_i);
    g->AddPose(PoseKey(1), T_j_off);
  }
  aggregated.AddFactor(std::make_unique<MatchSetFactor>(PoseKey(0), PoseKey(1), matches, options));
  for (const PointMatch& m : matches) {
    per_match.AddFactor(
        std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), m.p_i, m.p_j, 0.02));
    per_match.AddFactor(
        std::make_unique<NormalAngleFactor>(PoseKey(0), PoseKey(1), m.p_i, m.n_i, m.p_j, m.n_j,
                                            NoiseModel::Unit(3).Robust(RobustKernel::Huber(0.02))));
  }
  const CeresBackend backend;
  const double expected = backend.EvaluateCost(per_match);
  EXPECT_NEAR(backend.EvaluateCost(aggregated), expected, 1e-12 * expected);
  const MatchSetFactor factor(PoseKey(0), PoseKey(1), matches, options);
  EXPECT_NEAR(factor.Cost(T_i, T_j_off), expected, 1e-12 * expected);
}

// Cost, gradient and Gauss-Newton Hessian are those of the per-match factors under Ceres' own
// Huber loss, at random states with some matches inside and most outside the quadratic zone;
// for the point-to-plane form, those of per-match PointToPlane factors (the box matches are
// perturbed along and across the surface, as ICP associations are).
TEST(MatchSetFactor, LinearizationEqualsPerMatchFactors) {
  enum class Form { kPointAndNormal, kPointOnly, kPointToPlane };
  std::mt19937 rng(62);
  for (Form form : {Form::kPointAndNormal, Form::kPointOnly, Form::kPointToPlane}) {
    for (int trial = 0; trial < 10; ++trial) {
      const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
      const std::vector<PointMatch> matches = BoxMatches(T_i, T_j, 20, 0.3, rng);
      const SE3 T_i_off = T_i * test::RandomPose(rng, 0.05, 0.03);
      MatchSetOptions options;
      options.huber_width = 0.02;
      options.use_normals = form == Form::kPointAndNormal;
      options.point_to_plane = form == Form::kPointToPlane;
      FactorGraph aggregated, per_match;
      for (FactorGraph* g : {&aggregated, &per_match}) {
        g->AddPose(PoseKey(0), T_i_off);
        g->AddPose(PoseKey(1), T_j);
      }
      aggregated.AddFactor(
          std::make_unique<MatchSetFactor>(PoseKey(0), PoseKey(1), matches, options));
      for (const PointMatch& m : matches) {
        if (form == Form::kPointToPlane) {
          per_match.AddFactor(std::make_unique<PointToPlaneFactor>(PoseKey(0), PoseKey(1), m.p_i,
                                                                   m.p_j, m.n_j, 0.02));
          continue;
        }
        per_match.AddFactor(
            std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), m.p_i, m.p_j, 0.02));
        if (form != Form::kPointAndNormal) continue;
        per_match.AddFactor(std::make_unique<NormalAngleFactor>(
            PoseKey(0), PoseKey(1), m.p_i, m.n_i, m.p_j, m.n_j,
            NoiseModel::Unit(3).Robust(RobustKernel::Huber(0.02))));
      }
      const CeresBackend backend;
      const Linearization a = backend.Linearize(aggregated), b = backend.Linearize(per_match);
      EXPECT_NEAR(a.cost, b.cost, 1e-10 * b.cost);
      const MatchSetFactor factor(PoseKey(0), PoseKey(1), matches, options);
      EXPECT_NEAR(factor.Cost(T_i_off, T_j), b.cost, 1e-10 * b.cost);
      const double g_scale = b.gradient.cwiseAbs().maxCoeff();
      EXPECT_LT((a.gradient - b.gradient).cwiseAbs().maxCoeff(), 1e-9 * g_scale);
      const double h_scale = b.hessian.cwiseAbs().maxCoeff();
      EXPECT_LT((a.hessian - b.hessian).cwiseAbs().maxCoeff(), 1e-9 * h_scale);
    }
  }
}

// With noise models instead of the default Huber widths -- a full 3x3 point noise under
// Cauchy, the normal term under its own Huber width and weight -- the factor still equals the
// per-match factors built with the same models: PointToPointFactor(point_noise),
// NormalAngleFactor(Isotropic(1 / w).Robust(normal_kernel)) and, for point-to-plane,
// PointToPlaneFactor(Isotropic(sigma_m)) with the point noise projected on the normal,
// sigma_m^2 = n^T Sigma n (computed here from the covariance, independently of the factor).
TEST(MatchSetFactor, NoiseModelsEqualPerMatchFactors) {
  enum class Form { kPointAndNormal, kPointOnly, kPointToPlane };
  std::mt19937 rng(66);
  Eigen::Matrix3d L;
  L << 80.0, 30.0, -20.0,  //
      0.0, 50.0, 10.0,     //
      0.0, 0.0, 120.0;     // 1 / metres: sigmas of about 1-2 cm, correlated
  const Eigen::Matrix3d covariance = (L.transpose() * L).inverse();
  const NoiseModel point_noise = NoiseModel::SqrtInformation(L).Robust(RobustKernel::Cauchy(1.5));
  const double weight = 0.5;
  const RobustKernel normal_kernel = RobustKernel::Huber(0.03);
  for (Form form : {Form::kPointAndNormal, Form::kPointOnly, Form::kPointToPlane}) {
    for (int trial = 0; trial < 5; ++trial) {
      const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
      const std::vector<PointMatch> matches = BoxMatches(T_i, T_j, 20, 0.3, rng);
      const SE3 T_i_off = T_i * test::RandomPose(rng, 0.05, 0.03);
      MatchSetOptions options;
      options.point_noise = point_noise;
      options.normal_kernel = normal_kernel;
      options.normal_weight = weight;
      options.use_normals = form == Form::kPointAndNormal;
      options.point_to_plane = form == Form::kPointToPlane;
      FactorGraph aggregated, per_match;
      for (FactorGraph* g : {&aggregated, &per_match}) {
        g->AddPose(PoseKey(0), T_i_off);
        g->AddPose(PoseKey(1), T_j);
      }
      aggregated.AddFactor(
          std::make_unique<MatchSetFactor>(PoseKey(0), PoseKey(1), matches, options));
      for (const PointMatch& m : matches) {
        if (form == Form::kPointToPlane) {
          const Eigen::Vector3d n = m.n_j.normalized();
          const double sigma = std::sqrt(n.dot(covariance * n));
          per_match.AddFactor(std::make_unique<PointToPlaneFactor>(
              PoseKey(0), PoseKey(1), m.p_i, m.p_j, m.n_j,
              NoiseModel::Isotropic(1, sigma).Robust(point_noise.kernel())));
          continue;
        }
        per_match.AddFactor(std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), m.p_i,
                                                                 m.p_j, point_noise));
        if (form != Form::kPointAndNormal) continue;
        per_match.AddFactor(std::make_unique<NormalAngleFactor>(
            PoseKey(0), PoseKey(1), m.p_i, m.n_i, m.p_j, m.n_j,
            NoiseModel::Isotropic(3, 1.0 / weight).Robust(normal_kernel)));
      }
      const CeresBackend backend;
      const Linearization a = backend.Linearize(aggregated), b = backend.Linearize(per_match);
      EXPECT_NEAR(a.cost, b.cost, 1e-10 * b.cost);
      const MatchSetFactor factor(PoseKey(0), PoseKey(1), matches, options);
      EXPECT_NEAR(factor.Cost(T_i_off, T_j), b.cost, 1e-10 * b.cost);
      EXPECT_EQ(factor.CreateLoss(), nullptr);  // the kernels are inside the cost
      const double g_scale = b.gradient.cwiseAbs().maxCoeff();
      EXPECT_LT((a.gradient - b.gradient).cwiseAbs().maxCoeff(), 1e-9 * g_scale);
      const double h_scale = b.hessian.cwiseAbs().maxCoeff();
      EXPECT_LT((a.hessian - b.hessian).cwiseAbs().maxCoeff(), 1e-9 * h_scale);
      test::ExpectGradientMatches(factor, aggregated);
    }
  }
}

// The default options are the unit point noise under Huber(huber_width), the normal term under
// the same width; the options' fields keep that meaning.
TEST(MatchSetFactor, DefaultNoiseIsUnitUnderHuberWidth) {
  MatchSetOptions options;
  options.huber_width = 0.02;
  const NoiseModel noise = options.PointNoise();
  EXPECT_TRUE(noise.IsUnit());
  EXPECT_EQ(noise.dim(), 3);
  EXPECT_EQ(noise.kernel().type, RobustKernel::Type::kHuber);
  EXPECT_EQ(noise.kernel().width, 0.02);
  EXPECT_EQ(options.NormalKernel().width, 0.02);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const MatchSetFactor factor(PoseKey(0), PoseKey(1), {{x, x, x, x}}, options);
  EXPECT_TRUE(factor.noise().IsUnit());
  EXPECT_EQ(factor.noise().kernel().width, 0.02);
  EXPECT_EQ(factor.CreateLoss(), nullptr);
  EXPECT_EQ(factor.CreateCost()->num_residuals(), 7);
}

// The gradient is also checked against central differences of the cost itself.
TEST(MatchSetFactor, GradientMatchesNumericAtRandomStates) {
  std::mt19937 rng(64);
  for (double width : {0.05, 100.0}) {
    for (int trial = 0; trial < 10; ++trial) {
      const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
      FactorGraph graph;
      graph.AddPose(PoseKey(0), T_i * test::RandomPose(rng, 0.3, 0.1));
      graph.AddPose(PoseKey(1), T_j);
      MatchSetOptions options;
      options.huber_width = width;
      MatchSetFactor factor(PoseKey(0), PoseKey(1), BoxMatches(T_i, T_j, 12, 0.3, rng), options);
      test::ExpectGradientMatches(factor, graph);
    }
  }
}

// The normal term's weight scales its residual before the kernel: w = 0 is point-to-point only,
// and inside the quadratic zone the normal cost scales with w^2.
TEST(MatchSetFactor, NormalWeightScalesTheNormalTerm) {
  std::mt19937 rng(65);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
  const std::vector<PointMatch> matches = BoxMatches(T_i, T_j, 30, 0.0, rng);
  const SE3 T_j_off = T_j * test::RandomPose(rng, 0.01, 0.005);
  MatchSetOptions wide;
  wide.huber_width = 100.0;  // quadratic everywhere
  MatchSetOptions points = wide, half = wide, zero = wide;
  points.use_normals = false;
  half.normal_weight = 0.5;
  zero.normal_weight = 0.0;
  const auto cost = [&](const MatchSetOptions& o) {
    return MatchSetFactor(PoseKey(0), PoseKey(1), matches, o).Cost(T_i, T_j_off);
  };
  const double point_cost = cost(points), normal_cost = cost(wide) - point_cost;
  EXPECT_GT(normal_cost, 0.0);
  EXPECT_NEAR(cost(zero), point_cost, 1e-12 * point_cost);
  EXPECT_NEAR(cost(half), point_cost + 0.25 * normal_cost, 1e-9 * cost(wide));
  MatchSetOptions negative;
  negative.normal_weight = -1.0;
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), matches, negative), std::invalid_argument);
}

TEST(MatchSetFactor, RecoversWindowFromPerturbedStart) {
  test::WindowSpec spec;
  spec.num_poses = 6;
  spec.matches_per_pair = 100;
  spec.match_sets = true;
  spec.seed = 63;
  test::Window w = test::MakeWindow(spec);
  const SolveReport report = CeresBackend().Solve(w.graph);
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_EQ(report.residual_blocks, 15);
  for (int k = 0; k < spec.num_poses; ++k) {
    const SE3 T = w.graph.Get<PoseVariable>(PoseKey(k)).value();
    EXPECT_LT(RotationGeodesicDistance(T.rotation(), w.truth[k].rotation()), 0.1 * M_PI / 180);
    EXPECT_LT((T.translation() - w.truth[k].translation()).norm(), 0.002);
  }
}

TEST(MatchSetFactor, RejectsBadInput) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {}, {}), std::invalid_argument);
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{x, z, x, x}}, {}), std::invalid_argument);
  const Eigen::Vector3d nan(std::nan(""), 0, 0);
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{nan, x, x, x}}, {}), std::invalid_argument);
  MatchSetOptions bad;
  bad.huber_width = 0.0;
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{x, x, x, x}}, bad), std::invalid_argument);
  MatchSetOptions no_normals;
  no_normals.use_normals = false;
  EXPECT_NO_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{x, z, x, z}}, no_normals));
  MatchSetOptions wrong_dim;
  wrong_dim.point_noise = NoiseModel::Unit(1);
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{x, x, x, x}}, wrong_dim),
               std::invalid_argument);
  MatchSetOptions bad_normal_kernel;
  bad_normal_kernel.normal_kernel = RobustKernel::Huber(-1.0);
  EXPECT_THROW(MatchSetFactor(PoseKey(0), PoseKey(1), {{x, x, x, x}}, bad_normal_kernel),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
