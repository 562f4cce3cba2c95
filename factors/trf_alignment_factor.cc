#include "ncslam/factors/trf_alignment_factor.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

using factors::Vec3;
template <typename T>
using Vec6 = Eigen::Matrix<T, 6, 1>;

// |vec(q)| below which Log uses its Taylor series, as SO3Log does.
constexpr double kSmallVector = 1e-6;
// |(w, x)|^2 below which the twist about X is undefined (the estimate is a half turn about an
// axis orthogonal to X from every answer: all theta are equally near); theta = 0 is taken.
constexpr double kTinyTwistSquared = 1e-20;
// How far from the identity (radians) the first symmetry may be.
constexpr double kIdentityTolerance = 1e-6;

double ScalarPart(double x) { return x; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& x) {
  return x.a;
}

// SO3Log for jets: the rotation vector of a unit quaternion, angle in [0, pi].
template <typename T>
Vec3<T> QuaternionLog(Eigen::Quaternion<T> q) {
  using std::atan2;
  using std::sqrt;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const T s2 = q.vec().squaredNorm();
  if (s2 < T(kSmallVector * kSmallVector)) {
    return (T(2) / q.w()) * (T(1) - s2 / (T(3) * q.w() * q.w())) * q.vec();
  }
  const T s = sqrt(s2);
  return (T(2) * atan2(s, q.w()) / s) * q.vec();
}

// The twist of dq about X, (w, x, 0, 0) / |(w, x)| (header); identity where it is undefined.
template <typename T>
Eigen::Quaternion<T> TwistAboutX(const Eigen::Quaternion<T>& dq) {
  using std::sqrt;
  const T n2 = dq.w() * dq.w() + dq.x() * dq.x();
  if (n2 < T(kTinyTwistSquared)) return Eigen::Quaternion<T>::Identity();
  const T n = sqrt(n2);
  return Eigen::Quaternion<T>(dq.w() / n, dq.x() / n, T(0), T(0));
}

// Index of the answer nearest q: the largest cos^2 of the half angle to it (to its nearest
// theta when axial).
int NearestIndex(const std::vector<Eigen::Quaterniond>& answers, bool axial,
                 const Eigen::Quaterniond& q) {
  int best = 0;
  double best_score = -1.0;
  for (size_t k = 0; k < answers.size(); ++k) {
    const Eigen::Quaterniond dq = answers[k].conjugate() * q;
    const double score = dq.w() * dq.w() + (axial ? dq.x() * dq.x() : 0.0);
    if (score > best_score) {
      best_score = score;
      best = static_cast<int>(k);
    }
  }
  return best;
}

template <typename T>
Vec6<T> AlignmentResidual(const Eigen::Quaternion<T>& q, const Vec3<T>& t,
                          const std::vector<Eigen::Quaterniond>& answers, bool axial,
                          const Eigen::Vector3d& t_measured) {
  const Eigen::Quaterniond q_value(ScalarPart(q.w()), ScalarPart(q.x()), ScalarPart(q.y()),
                                   ScalarPart(q.z()));
  const int k = NearestIndex(answers, axial, q_value);
  Eigen::Quaternion<T> dq = answers[k].conjugate().cast<T>() * q;
  if (axial) dq = TwistAboutX(dq).conjugate() * dq;  // the swing
  Vec6<T> r;
  r << t - t_measured.cast<T>(), QuaternionLog(dq);
  return r;
}

struct TrfAlignmentCost {
  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    Eigen::Map<Vec6<T>> r(residual);
    r = AlignmentResidual<T>(factors::QuatMap<T>(q), factors::Vec3Map<T>(t), *answers, axial,
                             t_measured);
    return true;
  }
  std::shared_ptr<const std::vector<Eigen::Quaterniond>> answers;
  bool axial;
  Eigen::Vector3d t_measured;
};

Eigen::Quaterniond CheckedUnit(const Eigen::Quaterniond& q, const std::string& what) {
  const double n = q.norm();
  if (!q.coeffs().allFinite() || !(n > 0.0)) {
    throw std::invalid_argument("TrfAlignmentFactor: " + what + " is zero or non-finite");
  }
  return Eigen::Quaterniond(q.coeffs() / n);
}

// Checks everything the header lists; returns the options with normalised symmetries.
TrfAlignmentOptions Validated(const Eigen::Vector3d& t_measured, TrfAlignmentOptions options) {
  if (!t_measured.allFinite()) {
    throw std::invalid_argument("TrfAlignmentFactor: measured translation is non-finite");
  }
  options.Noise();  // throws for bad sigmas, kernel or dimension
  if (options.symmetries.empty()) {
    throw std::invalid_argument("TrfAlignmentFactor: empty symmetry list (identity expected)");
  }
  for (size_t k = 0; k < options.symmetries.size(); ++k) {
    options.symmetries[k] = CheckedUnit(options.symmetries[k], "symmetry " + std::to_string(k));
  }
  if (RotationGeodesicDistance(options.symmetries[0], Eigen::Quaterniond::Identity()) >
      kIdentityTolerance) {
    throw std::invalid_argument("TrfAlignmentFactor: the first symmetry must be the identity");
  }
  return options;
}

std::vector<Eigen::Quaterniond> Answers(const Eigen::Quaterniond& q_measured,
                                        const std::vector<Eigen::Quaterniond>& symmetries) {
  std::vector<Eigen::Quaterniond> answers;
  answers.reserve(symmetries.size());
  for (const Eigen::Quaterniond& S : symmetries) answers.push_back(q_measured * S);
  return answers;
}

}  // namespace

NoiseModel TrfAlignmentOptions::Noise() const {
  if (noise) {
    if (noise->dim() != 6) {
      throw std::invalid_argument("TrfAlignmentFactor: noise model " + noise->ToString() +
                                  " is not 6-D");
    }
    return *noise;
  }
  const double sigmas[2] = {sigma_translation, sigma_rotation};
  for (double sigma : sigmas) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument(
          "TrfAlignmentFactor: sigma_translation and sigma_rotation must be positive and finite");
    }
  }
  if (kernel.type != RobustKernel::Type::kNone && !(kernel.width > 0.0)) {
    throw std::invalid_argument("TrfAlignmentFactor: robust kernel width must be positive");
  }
  Vector6d s;
  s << Eigen::Vector3d::Constant(sigma_translation), Eigen::Vector3d::Constant(sigma_rotation);
  return NoiseModel::Diagonal(s).Robust(kernel);
}

TrfAlignmentFactor::TrfAlignmentFactor(Key trf, const Eigen::Quaterniond& q_srf_trf_measured,
                                       const Eigen::Vector3d& t_srf_trf_measured,
                                       const TrfAlignmentOptions& options)
    : Factor({trf}, options.Noise()),
      q_measured_(CheckedUnit(q_srf_trf_measured, "measured rotation")),
      t_measured_(t_srf_trf_measured),
      options_(Validated(t_srf_trf_measured, options)),
      answers_(std::make_shared<const std::vector<Eigen::Quaterniond>>(
          Answers(q_measured_, options_.symmetries))) {}

Vector6d TrfAlignmentFactor::Residual(const SE3& T_srf_trf,
                                      const Eigen::Quaterniond& q_srf_trf_measured,
                                      const Eigen::Vector3d& t_srf_trf_measured,
                                      const TrfAlignmentOptions& options) {
  const TrfAlignmentOptions checked = Validated(t_srf_trf_measured, options);
  const std::vector<Eigen::Quaterniond> answers =
      Answers(CheckedUnit(q_srf_trf_measured, "measured rotation"), checked.symmetries);
  return AlignmentResidual<double>(T_srf_trf.rotation(), T_srf_trf.translation(), answers,
                                   checked.axial, t_srf_trf_measured);
}

TrfAnswer TrfAlignmentFactor::NearestAnswer(const Eigen::Quaterniond& q_srf_trf) const {
  const Eigen::Quaterniond q = CheckedUnit(q_srf_trf, "estimate");
  TrfAnswer answer;
  answer.symmetry = NearestIndex(*answers_, options_.axial, q);
  const Eigen::Quaterniond& A = (*answers_)[answer.symmetry];
  Eigen::Quaterniond twist = Eigen::Quaterniond::Identity();
  if (options_.axial) {
    twist = TwistAboutX<double>(A.conjugate() * q);
    if (twist.w() < 0.0) twist.coeffs() = -twist.coeffs();
    answer.theta = 2.0 * std::atan2(twist.x(), twist.w());
  }
  answer.q_srf_trf = A * twist;
  answer.angle = RotationGeodesicDistance(answer.q_srf_trf, q);
  return answer;
}

std::unique_ptr<ceres::CostFunction> TrfAlignmentFactor::CreateResidualCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<TrfAlignmentCost, 6, 4, 3>>(
      new TrfAlignmentCost{answers_, options_.axial, t_measured_});
}

}  // namespace ncslam
