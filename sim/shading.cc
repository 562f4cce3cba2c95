#include "ncslam/sim/shading.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ncslam::sim {
namespace {

double SrgbDecode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// thresholds[k]: the linear value where the rounded code changes from k to k + 1. Encoding
// then is a binary search (exact, and far cheaper than three pow() calls per pixel).
const std::array<double, 255>& CodeThresholds() {
  static const std::array<double, 255> thresholds = [] {
    std::array<double, 255> t{};
    for (int k = 0; k < 255; ++k) t[k] = SrgbDecode((k + 0.5) / 255.0);
    return t;
  }();
  return thresholds;
}

}  // namespace

Eigen::Vector3d ShadeBlinnPhong(const SurfaceSample& sample, const Eigen::Vector3d& n_geom,
                                const Eigen::Vector3d& view, const LightRig& lights,
                                bool sun_visible) {
  const Eigen::Vector3d& n = sample.normal;
  double irradiance = lights.ambient;
  double specular = 0.0;
  if (n_geom.dot(lights.earth_direction) > 0.0) {
    irradiance += lights.earthshine * std::max(0.0, n.dot(lights.earth_direction));
  }
  if (sun_visible && n_geom.dot(lights.sun_direction) > 0.0) {
    const double n_dot_l = n.dot(lights.sun_direction);
    if (n_dot_l > 0.0) {
      irradiance += lights.sun_irradiance * n_dot_l;
      const Eigen::Vector3d half = (lights.sun_direction + view).normalized();
      const double n_dot_h = std::max(0.0, n.dot(half));
      specular = lights.sun_irradiance * sample.specular * std::pow(n_dot_h, sample.shininess);
    }
  }
  return irradiance * sample.albedo + Eigen::Vector3d::Constant(specular);
}

std::uint8_t LinearToSrgb8(double linear) {
  if (!(linear > 0.0)) return 0;  // also NaN
  const auto& thresholds = CodeThresholds();
  return static_cast<std::uint8_t>(std::upper_bound(thresholds.begin(), thresholds.end(), linear) -
                                   thresholds.begin());
}

double Srgb8ToLinear(std::uint8_t code) {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int k = 0; k < 256; ++k) t[k] = SrgbDecode(k / 255.0);
    return t;
  }();
  return table[code];
}

}  // namespace ncslam::sim
