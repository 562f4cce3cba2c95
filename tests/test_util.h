// Shared helpers for the tests: seeded random poses and scenes, and a Jacobian check of a
// factor through the manifolds of its variables.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <random>
#include <vector>

#include "ncslam/core/factor_graph.h"
#include "ncslam/core/se3.h"

namespace ncslam::test {

inline SE3 RandomPose(std::mt19937& rng, double max_angle, double max_translation) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  axis.normalize();
  const double angle = max_angle * std::abs(u(rng));
  const Eigen::Vector3d t(u(rng), u(rng), u(rng));
  return SE3(SO3Exp(angle * axis), max_translation * t);
}

inline Eigen::Vector3d RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// A point on the surface of an axis-aligned box of half-sizes h, with its outward normal.
struct SurfacePoint {
  Eigen::Vector3d p;
  Eigen::Vector3d n;
};
inline SurfacePoint RandomBoxSurfacePoint(std::mt19937& rng, const Eigen::Vector3d& h) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 5);
  const int f = face(rng);
  const int axis = f / 2;
  const double sign = (f % 2 == 0) ? 1.0 : -1.0;
  SurfacePoint s;
  s.p = Eigen::Vector3d(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
  s.p[axis] = sign * h[axis];
  s.n = Eigen::Vector3d::Zero();
  s.n[axis] = sign;
  return s;
}

// A factor's Ceres cost with its parameter blocks (pointing into the graph's variables), their
// manifolds and one evaluation's residuals and ambient Jacobians.
struct CostProbe {
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<std::unique_ptr<ceres::Manifold>> manifolds;
  std::vector<double*> blocks;
  std::vector<int> sizes;
  Eigen::VectorXd r;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J_ambient;

  CostProbe(const Factor& factor, FactorGraph& graph) : cost(factor.CreateCost()) {
    for (Key key : factor.keys()) {
      Variable& v = graph.variable(key);
      for (int b = 0; b < v.NumBlocks(); ++b) {
        manifolds.push_back(v.CreateManifold(b));
        blocks.push_back(v.BlockData(b));
        sizes.push_back(v.BlockSize(b));
      }
    }
    r.resize(cost->num_residuals());
    std::vector<double*> jacobians;
    for (int size : sizes) {
      J_ambient.emplace_back(cost->num_residuals(), size);
      jacobians.push_back(J_ambient.back().data());
    }
    ok = cost->Evaluate(blocks.data(), r.data(), jacobians.data());
  }
  int TangentSize(size_t b) const { return manifolds[b] ? manifolds[b]->TangentSize() : sizes[b]; }
  // d Plus(x, d) / d d at the block's value (identity for a Euclidean block).
  Eigen::MatrixXd PlusJacobian(size_t b) const {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> P(sizes[b],
                                                                             TangentSize(b));
    if (manifolds[b]) {
      manifolds[b]->PlusJacobian(blocks[b], P.data());
    } else {
      P.setIdentity();
    }
    return P;
  }
  // Sets block b to Plus(x0, delta).
  void Move(size_t b, const std::vector<double>& x0, const Eigen::VectorXd& delta) {
    if (manifolds[b]) {
      manifolds[b]->Plus(x0.data(), delta.data(), blocks[b]);
    } else {
      for (int a = 0; a < sizes[b]; ++a) blocks[b][a] = x0[a] + delta[a];
    }
  }
  bool ok = false;
};

// Checks the factor's Ceres Jacobians against central differences taken in the tangent space of
// each block's manifold (x +/- h e_k through Manifold::Plus), at the graph's current values.
// Hand-written rather than ceres::GradientChecker: its numeric reference was measured to be off
// by ~1e-4 (relative) on the normal-angle factor at large angles, where central differences
// agree with AutoDiff to 1e-10; and its verdict is relative per entry, which fails on entries
// that are zero up to rounding.
inline void ExpectJacobiansMatch(const Factor& factor, FactorGraph& graph, double tolerance = 1e-7,
                                 double step = 1e-6) {
  CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  ASSERT_TRUE(probe.r.allFinite());
  const int n = probe.cost->num_residuals();
  for (size_t b = 0; b < probe.blocks.size(); ++b) {
    const Eigen::MatrixXd J = probe.J_ambient[b] * probe.PlusJacobian(b);
    ASSERT_TRUE(J.allFinite()) << "block " << b;
    const std::vector<double> x0(probe.blocks[b], probe.blocks[b] + probe.sizes[b]);
    Eigen::MatrixXd J_numeric(n, probe.TangentSize(b));
    for (int k = 0; k < probe.TangentSize(b); ++k) {
      Eigen::VectorXd r_side[2] = {Eigen::VectorXd(n), Eigen::VectorXd(n)};
      for (int side = 0; side < 2; ++side) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(probe.TangentSize(b));
        delta[k] = side == 0 ? step : -step;
        probe.Move(b, x0, delta);
        ASSERT_TRUE(probe.cost->Evaluate(probe.blocks.data(), r_side[side].data(), nullptr));
      }
      std::copy(x0.begin(), x0.end(), probe.blocks[b]);
      J_numeric.col(k) = (r_side[0] - r_side[1]) / (2.0 * step);
    }
    const double scale = std::max(1.0, J_numeric.cwiseAbs().maxCoeff());
    EXPECT_LE((J - J_numeric).cwiseAbs().maxCoeff(), tolerance * scale)
        << "block " << b << "\nAutoDiff/analytic:\n"
        << J << "\ncentral differences:\n"
        << J_numeric;
  }
}

// Checks the gradient J^T r of the factor's Ceres cost against central differences of its value
// 0.5 |r|^2 in the tangent space of each block. For costs whose Jacobian is a Gauss-Newton model
// rather than the exact derivative of r (robust kernels applied inside the cost), the gradient
// must still be exact.
inline void ExpectGradientMatches(const Factor& factor, FactorGraph& graph, double tolerance = 1e-6,
                                  double step = 1e-6) {
  CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  auto value = [&]() {
    Eigen::VectorXd rr(probe.cost->num_residuals());
    EXPECT_TRUE(probe.cost->Evaluate(probe.blocks.data(), rr.data(), nullptr));
    return 0.5 * rr.squaredNorm();
  };
  for (size_t b = 0; b < probe.blocks.size(); ++b) {
    const Eigen::VectorXd gradient =
        (probe.J_ambient[b] * probe.PlusJacobian(b)).transpose() * probe.r;
    const std::vector<double> x0(probe.blocks[b], probe.blocks[b] + probe.sizes[b]);
    Eigen::VectorXd numeric(probe.TangentSize(b));
    for (int k = 0; k < probe.TangentSize(b); ++k) {
      double f[2];
      for (int side = 0; side < 2; ++side) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(probe.TangentSize(b));
        delta[k] = side == 0 ? step : -step;
        probe.Move(b, x0, delta);
        f[side] = value();
      }
      std::copy(x0.begin(), x0.end(), probe.blocks[b]);
      numeric[k] = (f[0] - f[1]) / (2.0 * step);
    }
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LE((gradient - numeric).cwiseAbs().maxCoeff(), tolerance * scale)
        << "block " << b << "\ngradient: " << gradient.transpose()
        << "\nnumeric:  " << numeric.transpose();
  }
}

}  // namespace ncslam::test
