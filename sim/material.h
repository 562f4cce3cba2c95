// Surface materials of rendered spacecraft, with procedural detail so that rendered images look
// like real hardware: crinkled gold/silver multilayer insulation (MLI), solar-cell grids, white
// paint, bare metal. A material is evaluated at a surface point into the quantities the shader
// needs (SurfaceSample); colours are linear RGB in [0, 1].
#pragma once

#include <Eigen/Core>
#include <string>

namespace ncslam::sim {

enum class SurfaceKind {
  kPlain,       // uniform colour (mesh files, vertex colours)
  kGoldMli,     // gold multilayer insulation: specular, crinkled (normal perturbation)
  kSilverMli,   // silver MLI
  kSolarCell,   // dark blue cells in a silver grid: repetitive texture
  kWhitePaint,  // diffuse, nearly textureless
  kBareMetal,   // brushed aluminium: specular, faint streaks
  kBlack,       // black paint / apertures
};

struct Material {
  std::string name;
  SurfaceKind kind = SurfaceKind::kPlain;
  Eigen::Vector3d albedo{0.7, 0.7, 0.7};  // diffuse reflectance
  double specular = 0.0;                  // specular reflectance (Blinn-Phong weight)
  double shininess = 20.0;                // Blinn-Phong exponent
  double detail_scale = 0.05;             // metres: size of wrinkles / one solar cell

  static Material Plain(const std::string& name, const Eigen::Vector3d& albedo,
                        double specular = 0.05, double shininess = 20.0);
  static Material Of(SurfaceKind kind);  // the default look of each kind
};

struct SurfaceSample {
  Eigen::Vector3d albedo;
  Eigen::Vector3d normal;  // unit, possibly perturbed (wrinkles)
  double specular;
  double shininess;
};

// The material at object-frame point p with unit geometric normal n. Deterministic.
SurfaceSample SampleMaterial(const Material& material, const Eigen::Vector3d& p_obj,
                             const Eigen::Vector3d& n_obj);

}  // namespace ncslam::sim
