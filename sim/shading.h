// Linear-space Blinn-Phong shading of one surface point, and the 8-bit sRGB encoding of the
// result. Lights are directional: the sun (with a visibility flag from the shadow ray), a dim
// Earth-shine fill without shadows, and a constant ambient term.
//
//   L = albedo * (ambient + E_earth max(0, n.l_earth) + V E_sun max(0, n.l_sun))
//       + V E_sun specular max(0, n.h)^shininess,   h = (l_sun + view) / |l_sun + view|
//
// n is the (possibly perturbed) material normal; a light only counts when it is on the visible
// side of the geometric normal, so perturbed normals do not let light through a face.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "ncslam/sim/material.h"

namespace ncslam::sim {

// All directions unit and in the frame of the normals, pointing away from the surface.
struct LightRig {
  Eigen::Vector3d sun_direction = Eigen::Vector3d::UnitZ();
  double sun_irradiance = 1.0;
  Eigen::Vector3d earth_direction = Eigen::Vector3d::UnitY();
  double earthshine = 0.0;
  double ambient = 0.0;
};

// Linear RGB radiance (unbounded: highlights may exceed 1). `n_geom` is the geometric normal
// turned towards the viewer, `view` the unit direction from the point to the camera.
Eigen::Vector3d ShadeBlinnPhong(const SurfaceSample& sample, const Eigen::Vector3d& n_geom,
                                const Eigen::Vector3d& view, const LightRig& lights,
                                bool sun_visible);

// Clips to [0, 1] and encodes with the sRGB transfer curve, rounded to the nearest 8-bit code.
std::uint8_t LinearToSrgb8(double linear);

// The linear value of an 8-bit sRGB code.
double Srgb8ToLinear(std::uint8_t code);

}  // namespace ncslam::sim
