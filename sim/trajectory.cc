#include "ncslam/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace ncslam::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSubsteps = 10;  // integration steps per frame

Eigen::Vector3d RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(n(rng), n(rng), n(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& d) {
  const Eigen::Vector3d a =
      std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(a).normalized();
}

// Camera rotation R_w_cam looking along `forward` with `up` towards the top of the image
// (OpenCV camera: x right, y down, z forward).
Eigen::Matrix3d LookRotation(const Eigen::Vector3d& forward, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d y = -(up - up.dot(z) * z);
  if (y.norm() < 1e-9) y = AnyOrthogonal(z);
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

}  // namespace

std::vector<TrajectoryFrame> MakeTrajectory(const TrajectorySpec& spec, const PinholeCamera& camera,
                                            unsigned seed) {
  if (spec.frames <= 0 || !(spec.fps > 0.0)) {
    throw std::invalid_argument("trajectory: frames and fps must be positive");
  }
  if (!(spec.start_range > 0.0) || !(spec.end_range > 0.0)) {
    throw std::invalid_argument("trajectory: ranges must be positive");
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Target attitude and spin.
  Eigen::Quaterniond q_w_obj = SO3Exp(M_PI * uniform(rng) * RandomUnit(rng));
  Eigen::Vector3d omega_w = spec.spin_rate_deg_s * kDeg * RandomUnit(rng);
  Eigen::Vector3d alpha_w = Eigen::Vector3d::Zero();
  const double max_rate = spec.max_spin_rate_deg_s * kDeg;

  // Chaser geometry.
  const Eigen::Vector3d los0 = RandomUnit(rng);  // target -> chaser at t = 0
  const Eigen::Vector3d flyaround_axis = AnyOrthogonal(los0);
  const Eigen::Vector3d up_w = flyaround_axis;  // image "up" stays on the fly-around axis
  const Eigen::Vector3d sun_w =
      (SO3Exp(spec.sun_phase_deg * kDeg * AnyOrthogonal(los0).cross(los0).normalized()) * los0)
          .normalized();
  const Eigen::Vector3d earth_w = -up_w;
  const double half_fov = std::atan2(0.5 * camera.width, camera.K(0, 0));

  std::vector<TrajectoryFrame> frames;
  const double dt = 1.0 / (spec.fps * kSubsteps);
  const double duration = (spec.frames - 1) / spec.fps;
  for (int k = 0; k < spec.frames; ++k) {
    const double t = k / spec.fps;
    if (k > 0) {
      for (int s = 0; s < kSubsteps; ++s) {
        // Sudden changes of angular acceleration: Poisson events.
        if (uniform(rng) < spec.accel_changes_per_s * dt) {
          alpha_w = spec.max_accel_deg_s2 * kDeg * uniform(rng) * RandomUnit(rng);
        }
        omega_w += alpha_w * dt;
        if (omega_w.norm() > max_rate) omega_w *= max_rate / omega_w.norm();
        q_w_obj = (SO3Exp(omega_w * dt) * q_w_obj).normalized();
      }
    }
    const double fraction = duration > 0.0 ? t / duration : 0.0;
    const double range = spec.start_range * std::pow(spec.end_range / spec.start_range, fraction);
    const Eigen::Vector3d los =
        SO3Exp(spec.flyaround_rate_deg_s * kDeg * t * flyaround_axis) * los0;
    const Eigen::Vector3d p_w_cam = range * los;
    Eigen::Matrix3d R_w_cam = LookRotation(-los, up_w);
    if (spec.pointing_swing != 0.0) {
      const double swing =
          spec.pointing_swing * half_fov * std::sin(2.0 * M_PI * t / spec.pointing_period_s);
      R_w_cam = R_w_cam * SO3Exp(Eigen::Vector3d(0.0, swing, 0.0)).toRotationMatrix();
    }
    const SE3 T_w_cam(R_w_cam, p_w_cam);
    const SE3 T_w_obj(q_w_obj, Eigen::Vector3d::Zero());
    TrajectoryFrame f;
    f.time_s = t;
    f.T_cam_obj = T_w_cam.Inverse() * T_w_obj;
    f.sun_direction_cam = R_w_cam.transpose() * sun_w;
    f.earth_direction_cam = R_w_cam.transpose() * earth_w;
    f.range = range;
    frames.push_back(f);
  }
  return frames;
}

}  // namespace ncslam::sim
