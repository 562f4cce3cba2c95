#include "factors/match_set_factor.h"

#include <ceres/cost_function.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "factors/normal_angle_factor.h"
#include "factors/point_to_point_factor.h"

namespace ncslam {
namespace {

using Mat3 = Eigen::Matrix3d;

// Same thresholds as NormalAngleFactor's AutoDiff form, so both agree to rounding.
constexpr double kSmallChordSquared = 1e-12;
constexpr double kTaylorChordSquared = 1e-6;

// A 3-vector term r (Jacobian J) under Huber of width `delta`, written as 4 residual rows
//
//   r' = [ sqrt(rho') r ; sqrt(rho - rho' s) ],   J' = [ sqrt(rho') J ; 0 ]     (s = |r|^2)
//
// so that |r'|^2 = rho(s) (the robust cost), J'^T r' = rho' J^T r (its exact gradient) and
// J'^T J' = rho' J^T J, the iteratively reweighted Gauss-Newton model that Ceres' Corrector uses
// for a per-block Huber loss. The fourth row carries the rest of the cost and has no Jacobian.
// Why not r' = sqrt(rho / s) r with its exact derivative: that model has half the true
// curvature along r, overshoots, and took 20 instead of 7 iterations on the benchmark window.
template <int Cols>
void HuberRows(double delta, const Eigen::Vector3d& r, const Eigen::Matrix<double, 3, Cols>& J,
               Eigen::Vector4d& r_out, Eigen::Matrix<double, 4, Cols>& J_out) {
  const double s = r.squaredNorm();
  if (s <= delta * delta) {
    r_out << r, 0.0;
    J_out << J, Eigen::Matrix<double, 1, Cols>::Zero();
    return;
  }
  const double norm = std::sqrt(s);
  const double rho = 2.0 * delta * norm - delta * delta;
  const double sqrt_rho_prime = std::sqrt(delta / norm);
  r_out << sqrt_rho_prime * r, std::sqrt(std::max(0.0, rho - delta * norm));
  J_out << sqrt_rho_prime * J, Eigen::Matrix<double, 1, Cols>::Zero();
}

// theta / d and (d(theta / d) / dd) / d for the chord d = |a - b| of two unit vectors, with
// s = |a + b| (theta = 2 atan2(d, s), d theta / dd = 2 / s).
void ChordAngleRatio(double d2, double s2, double* f, double* fprime_over_d) {
  if (d2 < kTaylorChordSquared) {
    // theta = d + d^3/24 + 3 d^5/640 + ...
    *f = 1.0 + d2 / 24.0 + 3.0 * d2 * d2 / 640.0;
    *fprime_over_d = 1.0 / 12.0 + 3.0 * d2 / 160.0;
    return;
  }
  const double d = std::sqrt(d2);
  const double s = std::sqrt(s2 < kSmallChordSquared ? kSmallChordSquared : s2);
  const double theta = 2.0 * std::atan2(d, s);
  *f = theta / d;
  *fprime_over_d = (2.0 * d / s - theta) / (d2 * d);
}

class MatchSetCost : public ceres::CostFunction {
 public:
  MatchSetCost(std::shared_ptr<const std::vector<PointMatch>> matches,
               const MatchSetOptions& options)
      : matches_(std::move(matches)), options_(options) {
    set_num_residuals(static_cast<int>(matches_->size()) * RowsPerMatch());
    *mutable_parameter_block_sizes() = {4, 3, 4, 3};
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Quaterniond q_i(parameters[0][3], parameters[0][0], parameters[0][1],
                                 parameters[0][2]);
    const Eigen::Quaterniond q_j(parameters[2][3], parameters[2][0], parameters[2][1],
                                 parameters[2][2]);
    const Eigen::Map<const Eigen::Vector3d> t_i(parameters[1]), t_j(parameters[3]);
    const Mat3 R_i = q_i.normalized().toRotationMatrix();
    const Mat3 R_j = q_j.normalized().toRotationMatrix();
    const Mat3 R_ji = R_j * R_i.transpose();
    // Ambient quaternion Jacobians from tangent ones: J_q = J_phi * 4 P^T, P = PlusJacobian
    // (P^T P = I / 4, and Ceres only ever uses J_q * P).
    const Eigen::Matrix<double, 3, 4> lift_i = 4.0 * PlusJacobianTransposed(q_i);
    const Eigen::Matrix<double, 3, 4> lift_j = 4.0 * PlusJacobianTransposed(q_j);
    const int rows = RowsPerMatch();
    const double delta = options_.huber_width;

    for (size_t m = 0; m < matches_->size(); ++m) {
      const PointMatch& match = (*matches_)[m];
      // Point term (eq. 2); tangent Jacobian columns: [phi_i, t_i, phi_j, t_j].
      const Eigen::Vector3d p_obj = R_i.transpose() * (match.p_i - t_i);
      Eigen::Vector3d r = R_j * p_obj + t_j - match.p_j;
      Eigen::Matrix<double, 3, 12> J;
      const Mat3 RjHp = R_j * Hat(p_obj);
      J << RjHp, -R_ji, -RjHp, Mat3::Identity();
      Eigen::Vector4d r4;
      Eigen::Matrix<double, 4, 12> J4;
      HuberRows(delta, r, J, r4, J4);
      Store(m * rows, r4, J4, residuals, jacobians, lift_i, lift_j);
      if (!options_.use_normals) continue;

      // Normal term (eq. 3), chord form of NormalAngleFactor.
      const Eigen::Vector3d n_obj = R_i.transpose() * match.n_i;
      const Eigen::Vector3d a = R_j * n_obj;
      const Eigen::Vector3d c = a - match.n_j;
      double f, fprime_over_d;
      ChordAngleRatio(c.squaredNorm(), (a + match.n_j).squaredNorm(), &f, &fprime_over_d);
      const double kappa = (0.5 * (match.p_i + match.p_j)).norm() / M_PI;
      const Eigen::Vector3d rn = kappa * f * c;
      const Mat3 dr_da = kappa * (f * Mat3::Identity() + fprime_over_d * c * c.transpose());
      const Mat3 da_dphi_i = R_j * Hat(n_obj);
      Eigen::Matrix<double, 3, 12> Jn;
      Jn << dr_da * da_dphi_i, Mat3::Zero(), -dr_da * da_dphi_i, Mat3::Zero();
      HuberRows(delta, rn, Jn, r4, J4);
      Store(m * rows + 4, r4, J4, residuals, jacobians, lift_i, lift_j);
    }
    return true;
  }

 private:
  int RowsPerMatch() const { return options_.use_normals ? 8 : 4; }

  static Eigen::Matrix<double, 3, 4> PlusJacobianTransposed(const Eigen::Quaterniond& q) {
    // Transpose of RightQuaternionManifold::PlusJacobian (4x3, rows x, y, z, w).
    Eigen::Matrix<double, 4, 3> P;
    P.topRows<3>() = 0.5 * (q.w() * Mat3::Identity() + Hat(q.vec()));
    P.row(3) = -0.5 * q.vec().transpose();
    return P.transpose();
  }

  static void Store(size_t row, const Eigen::Vector4d& r, const Eigen::Matrix<double, 4, 12>& J,
                    double* residuals, double** jacobians,
                    const Eigen::Matrix<double, 3, 4>& lift_i,
                    const Eigen::Matrix<double, 3, 4>& lift_j) {
    using RowJ4x4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
    using RowJ4x3 = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
    Eigen::Map<Eigen::Vector4d>(residuals + row) = r;
    if (jacobians == nullptr) return;
    if (jacobians[0]) Eigen::Map<RowJ4x4>(jacobians[0] + row * 4) = J.block<4, 3>(0, 0) * lift_i;
    if (jacobians[1]) Eigen::Map<RowJ4x3>(jacobians[1] + row * 3) = J.block<4, 3>(0, 3);
    if (jacobians[2]) Eigen::Map<RowJ4x4>(jacobians[2] + row * 4) = J.block<4, 3>(0, 6) * lift_j;
    if (jacobians[3]) Eigen::Map<RowJ4x3>(jacobians[3] + row * 3) = J.block<4, 3>(0, 9);
  }

  std::shared_ptr<const std::vector<PointMatch>> matches_;  // shared with the factor
  MatchSetOptions options_;
};

void Validate(const std::vector<PointMatch>& matches, const MatchSetOptions& options) {
  if (matches.empty()) throw std::invalid_argument("MatchSetFactor: no matches");
  if (!(options.huber_width > 0.0)) {
    throw std::invalid_argument("MatchSetFactor: huber_width must be positive");
  }
  for (size_t m = 0; m < matches.size(); ++m) {
    const PointMatch& x = matches[m];
    const bool finite = x.p_i.allFinite() && x.p_j.allFinite() &&
                        (!options.use_normals || (x.n_i.allFinite() && x.n_j.allFinite()));
    if (!finite) {
      throw std::invalid_argument("MatchSetFactor: match " + std::to_string(m) +
                                  " has non-finite coordinates");
    }
    if (options.use_normals && (x.n_i.norm() < 1e-9 || x.n_j.norm() < 1e-9)) {
      throw std::invalid_argument("MatchSetFactor: match " + std::to_string(m) +
                                  " has a zero normal");
    }
  }
}

}  // namespace

MatchSetFactor::MatchSetFactor(Key pose_i, Key pose_j, std::vector<PointMatch> matches,
                               const MatchSetOptions& options)
    : Factor({pose_i, pose_j}, RobustKernel::None()), options_(options) {
  Validate(matches, options_);
  if (options_.use_normals) {
    for (PointMatch& m : matches) {
      m.n_i.normalize();
      m.n_j.normalize();
    }
  }
  matches_ = std::make_shared<const std::vector<PointMatch>>(std::move(matches));
}

int MatchSetFactor::ResidualSize() const {
  return static_cast<int>(matches_->size()) * (options_.use_normals ? 8 : 4);
}

double MatchSetFactor::Cost(const SE3& T_i, const SE3& T_j) const {
  const RobustKernel huber = RobustKernel::Huber(options_.huber_width);
  double cost = 0.0;
  for (const PointMatch& m : *matches_) {
    cost += huber.Evaluate(PointToPointFactor::Residual(T_i, T_j, m.p_i, m.p_j).squaredNorm());
    if (options_.use_normals) {
      cost += huber.Evaluate(
          NormalAngleFactor::Residual(T_i, T_j, m.p_i, m.n_i, m.p_j, m.n_j).squaredNorm());
    }
  }
  return 0.5 * cost;
}

std::unique_ptr<ceres::CostFunction> MatchSetFactor::CreateCost() const {
  return std::make_unique<MatchSetCost>(matches_, options_);
}

}  // namespace ncslam
