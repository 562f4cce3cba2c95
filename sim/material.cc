#include "ncslam/sim/material.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace ncslam::sim {
namespace {

// Hash-based value noise (hand-written: a few lines, deterministic across platforms, which a
// library noise generator would not guarantee).
double Hash(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}

double Smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// Trilinear value noise in [0, 1) with smoothstep interpolation.
double ValueNoise(const Eigen::Vector3d& p) {
  const Eigen::Vector3d f = p.array().floor();
  const std::int64_t x = static_cast<std::int64_t>(f.x()), y = static_cast<std::int64_t>(f.y()),
                     z = static_cast<std::int64_t>(f.z());
  const double tx = Smooth(p.x() - f.x()), ty = Smooth(p.y() - f.y()), tz = Smooth(p.z() - f.z());
  double c[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) c[i][j][k] = Hash(x + i, y + j, z + k);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double c00 = lerp(c[0][0][0], c[1][0][0], tx), c10 = lerp(c[0][1][0], c[1][1][0], tx);
  const double c01 = lerp(c[0][0][1], c[1][0][1], tx), c11 = lerp(c[0][1][1], c[1][1][1], tx);
  return lerp(lerp(c00, c10, ty), lerp(c01, c11, ty), tz);
}

// Two octaves of noise, centred on 0, in about [-0.75, 0.75].
double Fbm(const Eigen::Vector3d& p) {
  return (ValueNoise(p) - 0.5) + 0.5 * (ValueNoise(2.03 * p + Eigen::Vector3d(17, 5, 11)) - 0.5);
}

// Crinkled foil: the normal tilted by the gradient of a noise field (finite differences).
Eigen::Vector3d Wrinkle(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double scale,
                        double strength) {
  const Eigen::Vector3d q = p / scale;
  const double h = 0.05;
  const Eigen::Vector3d grad(
      (Fbm(q + Eigen::Vector3d(h, 0, 0)) - Fbm(q - Eigen::Vector3d(h, 0, 0))),
      (Fbm(q + Eigen::Vector3d(0, h, 0)) - Fbm(q - Eigen::Vector3d(0, h, 0))),
      (Fbm(q + Eigen::Vector3d(0, 0, h)) - Fbm(q - Eigen::Vector3d(0, 0, h))));
  const Eigen::Vector3d tangential = (grad - grad.dot(n) * n) / (2.0 * h);
  return (n - strength * tangential).normalized();
}

// Two in-plane coordinates of p on a surface with normal n (for grid patterns).
Eigen::Vector2d PlaneCoordinates(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(a).normalized();
  const Eigen::Vector3d v = n.cross(u);
  return {p.dot(u), p.dot(v)};
}

}  // namespace

Material Material::Plain(const std::string& name, const Eigen::Vector3d& albedo, double specular,
                         double shininess) {
  Material m;
  m.name = name;
  m.kind = SurfaceKind::kPlain;
  m.albedo = albedo;
  m.specular = specular;
  m.shininess = shininess;
  return m;
}

Material Material::Of(SurfaceKind kind) {
  Material m;
  m.kind = kind;
  switch (kind) {
    case SurfaceKind::kPlain:
      m.name = "plain";
      break;
    case SurfaceKind::kGoldMli:
      m.name = "gold_mli";
      m.albedo = {0.55, 0.38, 0.12};
      m.specular = 0.9;
      m.shininess = 60.0;
      m.detail_scale = 0.08;
      break;
    case SurfaceKind::kSilverMli:
      m.name = "silver_mli";
      m.albedo = {0.55, 0.56, 0.58};
      m.specular = 0.8;
      m.shininess = 50.0;
      m.detail_scale = 0.08;
      break;
    case SurfaceKind::kSolarCell:
      m.name = "solar_cell";
      m.albedo = {0.05, 0.07, 0.20};
      m.specular = 0.35;
      m.shininess = 120.0;
      m.detail_scale = 0.1;  // cell pitch
      break;
    case SurfaceKind::kWhitePaint:
      m.name = "white_paint";
      m.albedo = {0.80, 0.80, 0.78};
      m.specular = 0.05;
      m.shininess = 8.0;
      break;
    case SurfaceKind::kBareMetal:
      m.name = "bare_metal";
      m.albedo = {0.45, 0.45, 0.47};
      m.specular = 0.6;
      m.shininess = 30.0;
      m.detail_scale = 0.02;
      break;
    case SurfaceKind::kBlack:
      m.name = "black";
      m.albedo = {0.03, 0.03, 0.03};
      m.specular = 0.1;
      m.shininess = 20.0;
      break;
  }
  return m;
}

SurfaceSample SampleMaterial(const Material& material, const Eigen::Vector3d& p_obj,
                             const Eigen::Vector3d& n_obj) {
  SurfaceSample s{material.albedo, n_obj, material.specular, material.shininess};
  switch (material.kind) {
    case SurfaceKind::kGoldMli:
    case SurfaceKind::kSilverMli: {
      s.normal = Wrinkle(p_obj, n_obj, material.detail_scale, 0.35);
      const double shade = 1.0 + 0.25 * Fbm(p_obj / (0.5 * material.detail_scale));
      s.albedo = material.albedo * shade;
      break;
    }
    case SurfaceKind::kSolarCell: {
      // Square cells of side detail_scale separated by thin silver interconnects (5% of pitch),
      // with faint per-cell tone variation.
      const Eigen::Vector2d uv = PlaneCoordinates(p_obj, n_obj) / material.detail_scale;
      const Eigen::Vector2d f = uv.array() - uv.array().floor();
      const bool line = f.x() < 0.05 || f.y() < 0.05;
      if (line) {
        s.albedo = {0.6, 0.6, 0.62};
        s.specular = 0.6;
      } else {
        const double tone = 0.85 + 0.3 * Hash(static_cast<std::int64_t>(std::floor(uv.x())),
                                              static_cast<std::int64_t>(std::floor(uv.y())), 7);
        s.albedo = material.albedo * tone;
      }
      break;
    }
    case SurfaceKind::kBareMetal: {
      const double streak = 1.0 + 0.15 * Fbm(Eigen::Vector3d(p_obj.x() / material.detail_scale,
                                                             p_obj.y() * 20.0, p_obj.z() * 20.0));
      s.albedo = material.albedo * streak;
      break;
    }
    case SurfaceKind::kWhitePaint: {
      s.albedo = material.albedo * (1.0 + 0.03 * Fbm(p_obj / 0.3));
      break;
    }
    case SurfaceKind::kPlain:
    case SurfaceKind::kBlack:
      break;
  }
  s.albedo = s.albedo.cwiseMax(0.0).cwiseMin(1.0);
  return s;
}

}  // namespace ncslam::sim
