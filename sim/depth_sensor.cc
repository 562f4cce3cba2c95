#include "ncslam/sim/depth_sensor.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "ncslam/sim/local_contrast.h"

namespace ncslam::sim {
namespace {

void ValidateParams(const DepthSensorParams& p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("depth sensor: ") + what);
  };
  require(p.stereo_baseline > 0.0, "stereo_baseline must be > 0 metres");
  require(p.stereo_sigma_disparity >= 0.0, "stereo_sigma_disparity must be >= 0 pixels");
  require(p.stereo_max_range > 0.0, "stereo_max_range must be > 0 metres");
  require(p.grazing_cos >= 0.0 && p.grazing_cos <= 1.0, "grazing_cos must be in [0, 1]");
  require(p.texture_threshold >= 0.0, "texture_threshold must be >= 0");
  require(p.texture_window >= 1 && p.texture_window % 2 == 1, "texture_window must be odd, >= 1");
  require(p.lidar_sigma_range >= 0.0, "lidar_sigma_range must be >= 0 metres");
  require(p.lidar_row_step >= 1, "lidar_row_step must be >= 1");
  require(p.lidar_dropout >= 0.0 && p.lidar_dropout <= 1.0, "lidar_dropout must be in [0, 1]");
  require(p.lidar_max_range > 0.0, "lidar_max_range must be > 0 metres");
  require(p.auto_switch_range > 0.0, "auto_switch_range must be > 0 metres");
}

void ValidateFrame(const RenderedFrame& frame) {
  const std::size_t n = static_cast<std::size_t>(std::max(frame.width, 0)) *
                        static_cast<std::size_t>(std::max(frame.height, 0));
  if (frame.width <= 0 || frame.height <= 0 || frame.depth.size() != n || frame.mask.size() != n ||
      frame.incidence_cos.size() != n || frame.rgb.size() != 3 * n) {
    throw std::invalid_argument(
        "depth sensor: the frame's rgb/depth/mask/incidence_cos sizes do not match " +
        std::to_string(frame.width) + " x " + std::to_string(frame.height));
  }
}

// Median z of the target's pixels with a return; 0 when there are none.
double MedianTargetDepth(const RenderedFrame& frame) {
  std::vector<float> depths;
  for (std::size_t i = 0; i < frame.depth.size(); ++i) {
    if (frame.mask[i] != 0 && frame.depth[i] > 0.0f) depths.push_back(frame.depth[i]);
  }
  if (depths.empty()) return 0.0;
  const auto middle = depths.begin() + depths.size() / 2;
  std::nth_element(depths.begin(), middle, depths.end());
  return *middle;
}

// sigma_z = z^2 sigma_d / (f b): the disparity d = f b / z, so dz = z^2 / (f b) dd.
void ApplyStereo(const DepthSensorParams& params, const RenderedFrame& frame, double fx,
                 unsigned seed, std::vector<float>* depth_out) {
  const std::vector<float> texture =
      LocalIntensityStd(frame.rgb, frame.width, frame.height, params.texture_window);
  const double sigma_per_z2 = params.stereo_sigma_disparity / (fx * params.stereo_baseline);
  std::mt19937 rng(seed);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  for (std::size_t i = 0; i < frame.depth.size(); ++i) {
    const double z = frame.depth[i];
    if (!(z > 0.0) || z > params.stereo_max_range) continue;
    if (frame.incidence_cos[i] < params.grazing_cos) continue;
    if (texture[i] < params.texture_threshold) continue;
    const double z_measured = z + z * z * sigma_per_z2 * standard_normal(rng);
    if (z_measured > 0.0) (*depth_out)[i] = static_cast<float>(z_measured);
  }
}

// Noise along the ray: range r = z |K^-1 [u v 1]| (the ray has unit z), r' = r + n, and the
// z of the noisy return is r' z / r, so the z noise is the range noise scaled by z / r.
void ApplyLidar(const DepthSensorParams& params, const RenderedFrame& frame, unsigned seed,
                std::vector<float>* depth_out) {
  const Eigen::Matrix3d K_inv = frame.K.inverse();
  if (!K_inv.allFinite()) throw std::invalid_argument("depth sensor: the frame's K is singular");
  std::mt19937 rng(seed);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int v = 0; v < frame.height; v += params.lidar_row_step) {
    for (int u = 0; u < frame.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * frame.width + u;
      const double z = frame.depth[i];
      if (!(z > 0.0)) continue;
      const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(u, v, 1.0);
      const double range_per_z = ray.norm() / ray.z();
      const double range = z * range_per_z;
      if (range > params.lidar_max_range) continue;
      if (unit(rng) < params.lidar_dropout) continue;
      const double range_measured = range + params.lidar_sigma_range * standard_normal(rng);
      if (range_measured > 0.0) (*depth_out)[i] = static_cast<float>(range_measured / range_per_z);
    }
  }
}

}  // namespace

SensorKind ParseSensorKind(const std::string& name) {
  for (SensorKind kind :
       {SensorKind::kIdeal, SensorKind::kStereo, SensorKind::kLidar, SensorKind::kAuto}) {
    if (name == SensorKindName(kind)) return kind;
  }
  throw std::invalid_argument("unknown depth sensor model '" + name +
                              "'; expected one of: ideal, stereo, lidar, auto");
}

std::string SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kIdeal:
      return "ideal";
    case SensorKind::kStereo:
      return "stereo";
    case SensorKind::kLidar:
      return "lidar";
    case SensorKind::kAuto:
      return "auto";
  }
  throw std::invalid_argument("SensorKindName: invalid SensorKind value");
}

SensorKind ApplyDepthSensor(SensorKind kind, const DepthSensorParams& params,
                            const RenderedFrame& frame, double fx, unsigned seed,
                            std::vector<float>* depth_out) {
  if (depth_out == nullptr) throw std::invalid_argument("depth sensor: depth_out is null");
  if (!(fx > 0.0)) throw std::invalid_argument("depth sensor: fx must be > 0 pixels");
  ValidateParams(params);
  ValidateFrame(frame);
  if (kind == SensorKind::kAuto) {
    // No target pixel at all (out of view or too far to see): treat as long range.
    const double median = MedianTargetDepth(frame);
    kind = (median > 0.0 && median < params.auto_switch_range) ? SensorKind::kStereo
                                                               : SensorKind::kLidar;
  }
  // Written to a local buffer first: depth_out may be the frame's own depth.
  std::vector<float> measured(frame.depth.size(), 0.0f);
  switch (kind) {
    case SensorKind::kIdeal:
      measured = frame.depth;
      break;
    case SensorKind::kStereo:
      ApplyStereo(params, frame, fx, seed, &measured);
      break;
    case SensorKind::kLidar:
      ApplyLidar(params, frame, seed, &measured);
      break;
    case SensorKind::kAuto:
      break;  // resolved above
  }
  *depth_out = std::move(measured);
  return kind;
}

}  // namespace ncslam::sim
