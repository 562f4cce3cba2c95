#include "ncslam/factors/match_set_factor.h"

#include <ceres/cost_function.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ncslam/factors/normal_angle_factor.h"
#include "ncslam/factors/point_to_plane_factor.h"
#include "ncslam/factors/point_to_point_factor.h"

namespace ncslam {
namespace {

using Mat3 = Eigen::Matrix3d;

// Below this |a - b|^2 the analytic ratio theta / d takes its Taylor series (its closed form
// cancels digits there); the floor of |a + b|^2 is kNormalAngleSmallChordSquared.
constexpr double kTaylorChordSquared = 1e-6;

// The kernel on a squared norm s: rho(s) and the reweighting rho'(s), as Ceres' HuberLoss and
// CauchyLoss compute them (RobustKernel::Create). Both have rho'' <= 0, where Ceres' Corrector
// reduces to scaling by sqrt(rho'), so H = sum rho' J^T J is its Gauss-Newton model too.
void Rho(const RobustKernel& kernel, double s, double* rho, double* rho_prime) {
  switch (kernel.type) {
    case RobustKernel::Type::kNone:
      *rho = s;
      *rho_prime = 1.0;
      return;
    case RobustKernel::Type::kHuber: {
      const double delta = kernel.width;
      if (s <= delta * delta) {
        *rho = s;
        *rho_prime = 1.0;
        return;
      }
      const double norm = std::sqrt(s);
      *rho = 2.0 * delta * norm - delta * delta;
      *rho_prime = delta / norm;
      return;
    }
    case RobustKernel::Type::kCauchy: {
      const double b = kernel.width * kernel.width;
      const double sum = 1.0 + s * (1.0 / b);
      *rho = b * std::log(sum);
      *rho_prime = std::max(std::numeric_limits<double>::min(), 1.0 / sum);
      return;
    }
  }
}

// What the cost needs of the options, resolved when a cost is made: the kernels and, for a
// point noise that is not unit, its square-root information.
struct MatchWeights {
  RobustKernel point_kernel;
  RobustKernel normal_kernel;
  bool point_unit = true;
  Mat3 L = Mat3::Identity();
};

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
  const double s =
      std::sqrt(s2 < kNormalAngleSmallChordSquared ? kNormalAngleSmallChordSquared : s2);
  const double theta = 2.0 * std::atan2(d, s);
  *f = theta / d;
  *fprime_over_d = (2.0 * d / s - theta) / (d2 * d);
}

// The reweighted normal equations of one pair, accumulated over its matches in the tangent space
// of the relative pose T_ji = T_j T_i^-1 under a left perturbation Exp([v; w]) T_ji (the
// residuals depend on the two poses only through T_ji): H = sum rho' J^T J, g = sum rho' J^T r,
// cost2 = sum rho. Six dimensions instead of twelve: four times less work per match, and no
// gauge null space to handle.
struct PairSystem {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  double cost2 = 0.0;

  void Add(const RobustKernel& kernel, const Eigen::Vector3d& r,
           const Eigen::Matrix<double, 3, 6>& J) {
    double rho, rho_prime;
    Rho(kernel, r.squaredNorm(), &rho, &rho_prime);
    H.noalias() += rho_prime * J.transpose() * J;
    g.noalias() += rho_prime * J.transpose() * r;
    cost2 += rho;
  }
  void Add(const RobustKernel& kernel, double r, const Eigen::Matrix<double, 1, 6>& J) {
    double rho, rho_prime;
    Rho(kernel, r * r, &rho, &rho_prime);
    H.noalias() += rho_prime * J.transpose() * J;
    g.noalias() += (rho_prime * r) * J.transpose();
    cost2 += rho;
  }
};

class MatchSetCost : public ceres::CostFunction {
 public:
  static constexpr int kRows = 7;

  MatchSetCost(std::shared_ptr<const std::vector<PointMatch>> matches,
               std::shared_ptr<const std::vector<double>> plane_weights,
               const MatchSetOptions& options, const MatchWeights& weights)
      : matches_(std::move(matches)),
        plane_weights_(std::move(plane_weights)),
        options_(options),
        weights_(weights) {
    set_num_residuals(kRows);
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
    const Eigen::Vector3d t_ji = t_j - R_ji * t_i;
    Eigen::Map<Eigen::Matrix<double, kRows, 1>> r(residuals);
    r.setZero();

    if (jacobians == nullptr) {
      // Ceres asks for residuals alone only to price a candidate step, from |r|^2; skip the
      // normal equations and put the whole cost in the last row.
      r[kRows - 1] = std::sqrt(CostOnly(R_ji, t_ji));
      return true;
    }
    const PairSystem system = Accumulate(R_ji, t_ji);

    // Square root of the system over the eigenpairs (l_k, v_k) of H: rows sqrt(l_k) v_k^T, with
    // residuals v_k^T g / sqrt(l_k), so that R^T R = H and R^T r_c = g (directions with l_k = 0,
    // degenerate geometry, give zero rows); then one row sqrt(cost2 - |r_c|^2) with no Jacobian.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(system.H);
    const Eigen::Matrix<double, 6, 1>& lambda = eigen.eigenvalues();
    const double floor = kRelativeEigenFloor * std::max(lambda.maxCoeff(), 1e-300);
    Eigen::Matrix<double, 6, 6> R_rel = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 6; ++k) {
      if (lambda[k] <= floor) continue;
      const double sqrt_lambda = std::sqrt(lambda[k]);
      r[k] = eigen.eigenvectors().col(k).dot(system.g) / sqrt_lambda;
      R_rel.row(k) = sqrt_lambda * eigen.eigenvectors().col(k).transpose();
    }
    r[kRows - 1] = std::sqrt(std::max(0.0, system.cost2 - r.head<6>().squaredNorm()));
    StoreJacobians(R_rel * RelativeJacobian(R_j, R_ji, t_j), q_i, q_j, jacobians);
    return true;
  }

 private:
  // Eigenvalues below this fraction of the largest are treated as zero.
  static constexpr double kRelativeEigenFloor = 1e-12;

  // d [v; w] / d [phi_i, t_i, phi_j, t_j] for right perturbations of the rotations and additive
  // ones of the translations: w = R_j (phi_j - phi_i), v = dt_j - R_ji dt_i + Hat(t_j) w.
  static Eigen::Matrix<double, 6, 12> RelativeJacobian(const Mat3& R_j, const Mat3& R_ji,
                                                       const Eigen::Vector3d& t_j) {
    const Mat3 HtRj = Hat(t_j) * R_j;
    Eigen::Matrix<double, 6, 12> M;
    M << -HtRj, -R_ji, HtRj, Mat3::Identity(),  //
        -R_j, Mat3::Zero(), R_j, Mat3::Zero();
    return M;
  }

  // Point residual q - p_j (q = T_ji p_i) and angle residual of a = R_ji n_i against n_j.
  struct MatchTerms {
    Eigen::Vector3d q, r_point, a, c, r_normal;
    double kappa, f, fprime_over_d;
  };
  MatchTerms Terms(const PointMatch& m, const Mat3& R_ji, const Eigen::Vector3d& t_ji) const {
    MatchTerms t;
    t.q = R_ji * m.p_i + t_ji;
    t.r_point = t.q - m.p_j;
    if (!options_.use_normals || options_.point_to_plane) return t;
    t.a = R_ji * m.n_i;
    t.c = t.a - m.n_j;
    ChordAngleRatio(t.c.squaredNorm(), (t.a + m.n_j).squaredNorm(), &t.f, &t.fprime_over_d);
    t.kappa = options_.normal_weight * (0.5 * (m.p_i + m.p_j)).norm() / M_PI;
    t.r_normal = t.kappa * t.f * t.c;
    return t;
  }

  // The loops below whiten the point terms only for a point noise that is not unit, so that
  // the default (unit) options keep the arithmetic, and the numbers, of the unweighted form.
  double CostOnly(const Mat3& R_ji, const Eigen::Vector3d& t_ji) const {
    double cost2 = 0.0, rho, rho_prime;
    for (size_t k = 0; k < matches_->size(); ++k) {
      const PointMatch& m = (*matches_)[k];
      const MatchTerms t = Terms(m, R_ji, t_ji);
      if (options_.point_to_plane) {
        double r = m.n_j.dot(t.r_point);
        if (!weights_.point_unit) r *= (*plane_weights_)[k];
        Rho(weights_.point_kernel, r * r, &rho, &rho_prime);
        cost2 += rho;
        continue;
      }
      if (weights_.point_unit) {
        Rho(weights_.point_kernel, t.r_point.squaredNorm(), &rho, &rho_prime);
      } else {
        Rho(weights_.point_kernel, (weights_.L * t.r_point).squaredNorm(), &rho, &rho_prime);
      }
      cost2 += rho;
      if (!options_.use_normals) continue;
      Rho(weights_.normal_kernel, t.r_normal.squaredNorm(), &rho, &rho_prime);
      cost2 += rho;
    }
    return cost2;
  }

  PairSystem Accumulate(const Mat3& R_ji, const Eigen::Vector3d& t_ji) const {
    PairSystem system;
    Eigen::Matrix<double, 3, 6> J;
    for (size_t k = 0; k < matches_->size(); ++k) {
      const PointMatch& m = (*matches_)[k];
      const MatchTerms t = Terms(m, R_ji, t_ji);
      // Point term (eq. 2): d q / d [v; w] = [I, -Hat(q)].
      J << Mat3::Identity(), -Hat(t.q);
      if (options_.point_to_plane) {
        if (weights_.point_unit) {
          system.Add(weights_.point_kernel, m.n_j.dot(t.r_point), m.n_j.transpose() * J);
        } else {
          const double w = (*plane_weights_)[k];
          system.Add(weights_.point_kernel, w * m.n_j.dot(t.r_point), (w * m.n_j).transpose() * J);
        }
        continue;
      }
      if (weights_.point_unit) {
        system.Add(weights_.point_kernel, t.r_point, J);
      } else {
        system.Add(weights_.point_kernel, weights_.L * t.r_point, weights_.L * J);
      }
      if (!options_.use_normals) continue;
      // Normal term (eq. 3), the chord form of NormalAngleFactor: d a / d w = -Hat(a).
      const Mat3 dr_da =
          t.kappa * (t.f * Mat3::Identity() + t.fprime_over_d * t.c * t.c.transpose());
      J << Mat3::Zero(), -dr_da * Hat(t.a);
      system.Add(weights_.normal_kernel, t.r_normal, J);
    }
    return system;
  }

  // Ambient quaternion Jacobians from tangent ones: J_q = J_phi * 4 P^T with P the manifold's
  // PlusJacobian (P^T P = I / 4, and Ceres only ever uses J_q * P).
  static void StoreJacobians(const Eigen::Matrix<double, 6, 12>& J, const Eigen::Quaterniond& q_i,
                             const Eigen::Quaterniond& q_j, double** jacobians) {
    using RowQ = Eigen::Matrix<double, kRows, 4, Eigen::RowMajor>;
    using RowT = Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>;
    auto rows = [](const Eigen::Matrix<double, 6, Eigen::Dynamic>& top, int cols) {
      Eigen::Matrix<double, kRows, Eigen::Dynamic> out(kRows, cols);
      out << top, Eigen::RowVectorXd::Zero(cols);
      return out;
    };
    if (jacobians[0]) Eigen::Map<RowQ>{jacobians[0]} = rows(J.middleCols<3>(0) * Lift(q_i), 4);
    if (jacobians[1]) Eigen::Map<RowT>{jacobians[1]} = rows(J.middleCols<3>(3), 3);
    if (jacobians[2]) Eigen::Map<RowQ>{jacobians[2]} = rows(J.middleCols<3>(6) * Lift(q_j), 4);
    if (jacobians[3]) Eigen::Map<RowT>{jacobians[3]} = rows(J.middleCols<3>(9), 3);
  }

  static Eigen::Matrix<double, 3, 4> Lift(const Eigen::Quaterniond& q) {
    // 4 x transpose of RightQuaternionManifold::PlusJacobian (4x3, rows x, y, z, w).
    Eigen::Matrix<double, 4, 3> P;
    P.topRows<3>() = 0.5 * (q.w() * Mat3::Identity() + Hat(q.vec()));
    P.row(3) = -0.5 * q.vec().transpose();
    return 4.0 * P.transpose();
  }

  std::shared_ptr<const std::vector<PointMatch>> matches_;    // shared with the factor
  std::shared_ptr<const std::vector<double>> plane_weights_;  // likewise
  MatchSetOptions options_;
  MatchWeights weights_;
};

bool ValidWidth(const RobustKernel& kernel) {
  return kernel.type == RobustKernel::Type::kNone ||
         (kernel.width > 0.0 && std::isfinite(kernel.width));
}

void Validate(const std::vector<PointMatch>& matches, const MatchSetOptions& options) {
  if (matches.empty()) throw std::invalid_argument("MatchSetFactor: no matches");
  if (!(options.huber_width > 0.0)) {
    throw std::invalid_argument("MatchSetFactor: huber_width must be positive");
  }
  if (!(options.normal_weight >= 0.0)) {
    throw std::invalid_argument("MatchSetFactor: normal_weight must be >= 0");
  }
  if (options.point_noise && options.point_noise->dim() != 3) {
    throw std::invalid_argument("MatchSetFactor: point_noise " + options.point_noise->ToString() +
                                " is not 3-D");
  }
  if (options.normal_kernel && !ValidWidth(*options.normal_kernel)) {
    throw std::invalid_argument("MatchSetFactor: normal_kernel " +
                                options.normal_kernel->ToString() +
                                " (width must be positive and finite)");
  }
  for (size_t m = 0; m < matches.size(); ++m) {
    const PointMatch& x = matches[m];
    const bool plane = options.point_to_plane;
    const bool finite = x.p_i.allFinite() && x.p_j.allFinite() &&
                        (plane ? x.n_j.allFinite()
                               : !options.use_normals || (x.n_i.allFinite() && x.n_j.allFinite()));
    if (!finite) {
      throw std::invalid_argument("MatchSetFactor: match " + std::to_string(m) +
                                  " has non-finite coordinates");
    }
    const bool zero_normal =
        plane ? x.n_j.norm() < 1e-9
              : options.use_normals && (x.n_i.norm() < 1e-9 || x.n_j.norm() < 1e-9);
    if (zero_normal) {
      throw std::invalid_argument("MatchSetFactor: match " + std::to_string(m) +
                                  " has a zero normal");
    }
  }
}

// Validates everything before the base is built (PointNoise() would reject a bad huber_width
// less clearly) and returns the factor's noise model.
NoiseModel ValidatedPointNoise(const std::vector<PointMatch>& matches,
                               const MatchSetOptions& options) {
  Validate(matches, options);
  return options.PointNoise();
}

MatchWeights Weights(const MatchSetOptions& options) {
  MatchWeights weights;
  const NoiseModel point = options.PointNoise();
  weights.point_kernel = point.kernel();
  weights.normal_kernel = options.NormalKernel();
  weights.point_unit = point.IsUnit();
  weights.L = point.sqrt_information();
  return weights;
}

// A point noise sigma^2 = n^T Sigma n along the unit normal n, Sigma = (L^T L)^-1: the variance
// of the point-to-plane residual n . r when r has covariance Sigma. 1 / sigma = 1 / |L^-T n|.
double PlaneWeight(const Mat3& L, const Eigen::Vector3d& n) {
  return 1.0 / L.transpose().fullPivLu().solve(n).norm();
}

}  // namespace

NoiseModel MatchSetOptions::PointNoise() const {
  if (point_noise) return *point_noise;
  return NoiseModel::Unit(3).Robust(RobustKernel::Huber(huber_width));
}

RobustKernel MatchSetOptions::NormalKernel() const {
  return normal_kernel ? *normal_kernel : RobustKernel::Huber(huber_width);
}

MatchSetFactor::MatchSetFactor(Key pose_i, Key pose_j, std::vector<PointMatch> matches,
                               const MatchSetOptions& options)
    : Factor({pose_i, pose_j}, ValidatedPointNoise(matches, options)), options_(options) {
  if (options_.point_to_plane) {
    for (PointMatch& m : matches) m.n_j.normalize();
  } else if (options_.use_normals) {
    for (PointMatch& m : matches) {
      m.n_i.normalize();
      m.n_j.normalize();
    }
  }
  if (options_.point_to_plane && !noise().IsUnit()) {
    const Mat3 L = noise().sqrt_information();
    std::vector<double> weights;
    weights.reserve(matches.size());
    for (const PointMatch& m : matches) weights.push_back(PlaneWeight(L, m.n_j));
    plane_weights_ = std::make_shared<const std::vector<double>>(std::move(weights));
  }
  matches_ = std::make_shared<const std::vector<PointMatch>>(std::move(matches));
}

int MatchSetFactor::ResidualSize() const { return MatchSetCost::kRows; }

double MatchSetFactor::Cost(const SE3& T_i, const SE3& T_j) const {
  const RobustKernel& point_kernel = noise().kernel();
  const RobustKernel normal_kernel = options_.NormalKernel();
  const bool unit = noise().IsUnit();
  const Mat3 L = noise().sqrt_information();
  double cost = 0.0;
  for (size_t k = 0; k < matches_->size(); ++k) {
    const PointMatch& m = (*matches_)[k];
    if (options_.point_to_plane) {
      double r = PointToPlaneFactor::Residual(T_i, T_j, m.p_i, m.p_j, m.n_j);
      if (!unit) r *= (*plane_weights_)[k];
      cost += point_kernel.Evaluate(r * r);
      continue;
    }
    const Eigen::Vector3d r = PointToPointFactor::Residual(T_i, T_j, m.p_i, m.p_j);
    cost += point_kernel.Evaluate(unit ? r.squaredNorm() : (L * r).squaredNorm());
    if (options_.use_normals) {
      cost +=
          normal_kernel.Evaluate((options_.normal_weight *
                                  NormalAngleFactor::Residual(T_i, T_j, m.p_i, m.n_i, m.p_j, m.n_j))
                                     .squaredNorm());
    }
  }
  return 0.5 * cost;
}

std::unique_ptr<ceres::CostFunction> MatchSetFactor::CreateResidualCost() const {
  return std::make_unique<MatchSetCost>(matches_, plane_weights_, options_, Weights(options_));
}

}  // namespace ncslam
