#include "ncslam/sim/shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ncslam::sim {
namespace {

double SrgbEncodeReference(double x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

TEST(Shading, SrgbEncodingRoundsTheTransferCurveAndClips) {
  for (int k = 0; k <= 20000; ++k) {
    const double linear = k / 20000.0;
    const long expected = std::lround(255.0 * SrgbEncodeReference(linear));
    ASSERT_EQ(LinearToSrgb8(linear), expected) << linear;
  }
  EXPECT_EQ(LinearToSrgb8(-0.5), 0);
  EXPECT_EQ(LinearToSrgb8(3.0), 255);  // saturated highlight
  EXPECT_EQ(LinearToSrgb8(std::numeric_limits<double>::quiet_NaN()), 0);
  for (int code = 0; code < 256; ++code) {
    ASSERT_EQ(LinearToSrgb8(Srgb8ToLinear(static_cast<std::uint8_t>(code))), code);
  }
}

TEST(Shading, BlinnPhongMatchesTheClosedForm) {
  SurfaceSample sample;
  sample.albedo = {0.5, 0.25, 0.1};
  sample.normal = Eigen::Vector3d::UnitZ();
  sample.specular = 0.4;
  sample.shininess = 10.0;
  LightRig lights;
  lights.sun_direction = Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  lights.sun_irradiance = 2.0;
  lights.earth_direction = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  lights.earthshine = 0.1;
  lights.ambient = 0.05;
  const Eigen::Vector3d view = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n_geom = Eigen::Vector3d::UnitZ();
  const double irradiance = 0.05 + 0.1 * std::sqrt(0.5) + 2.0 * std::sqrt(0.5);
  const Eigen::Vector3d half = (lights.sun_direction + view).normalized();
  const double specular = 2.0 * 0.4 * std::pow(half.z(), 10.0);
  const Eigen::Vector3d lit = ShadeBlinnPhong(sample, n_geom, view, lights, true);
  EXPECT_TRUE(lit.isApprox(irradiance * sample.albedo + Eigen::Vector3d::Constant(specular)));
  // In shadow: ambient and Earth-shine only.
  const Eigen::Vector3d shadowed = ShadeBlinnPhong(sample, n_geom, view, lights, false);
  EXPECT_TRUE(shadowed.isApprox((0.05 + 0.1 * std::sqrt(0.5)) * sample.albedo));
}

TEST(Shading, LightsBehindTheGeometricFaceDoNotCount) {
  SurfaceSample sample;
  sample.albedo = {1.0, 1.0, 1.0};
  sample.normal = Eigen::Vector3d(0.6, 0.0, 0.8);  // perturbed towards the light
  sample.specular = 0.5;
  sample.shininess = 5.0;
  LightRig lights;
  lights.sun_direction = Eigen::Vector3d(1.0, 0.0, -0.05).normalized();  // just behind the face
  lights.earthshine = 0.0;
  lights.ambient = 0.01;
  const Eigen::Vector3d shaded =
      ShadeBlinnPhong(sample, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), lights, true);
  EXPECT_TRUE(shaded.isApprox(Eigen::Vector3d::Constant(0.01)));
}

}  // namespace
}  // namespace ncslam::sim
