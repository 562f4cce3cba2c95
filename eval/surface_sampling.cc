#include "ncslam/eval/surface_sampling.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace ncslam::eval {
namespace {

// A double uniform in [0, 1) from the top 53 bits: the same on every platform (unlike
// std::uniform_real_distribution, whose algorithm is implementation-defined).
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

SurfaceSamples SampleSurface(const io::Mesh& mesh, const SurfaceSamplingOptions& options) {
  if (!(options.spacing > 0.0) || !std::isfinite(options.spacing) || options.max_samples < 1) {
    throw std::invalid_argument("SampleSurface: spacing and max_samples must be positive");
  }
  SurfaceSamples samples;
  if (mesh.IsPointCloud()) {
    samples.points = mesh.vertices;
    samples.from_point_cloud = true;
    samples.num_samples = samples.points.rows();
    return samples;
  }

  const int num_triangles = mesh.NumTriangles();
  std::vector<double> cumulative_area(static_cast<size_t>(num_triangles));
  double area = 0.0;
  for (int i = 0; i < num_triangles; ++i) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(i, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
    cumulative_area[static_cast<size_t>(i)] = area;
  }
  if (!(area > 0.0) || !std::isfinite(area)) {
    throw std::invalid_argument("SampleSurface: the mesh has zero surface area");
  }

  const double wanted = std::ceil(area / (options.spacing * options.spacing));
  std::int64_t n = options.max_samples;
  if (wanted <= static_cast<double>(options.max_samples)) {
    n = std::max<std::int64_t>(1, static_cast<std::int64_t>(wanted));
  } else {
    samples.capped = true;
  }
  samples.area = area;
  samples.effective_spacing = std::sqrt(area / static_cast<double>(n));
  samples.points.resize(n, 3);
  if (options.normals) samples.normals.resize(n, 3);
  samples.num_samples = n;

  std::mt19937_64 rng(options.seed);
  const double step = area / static_cast<double>(n);
  const double offset = Uniform(rng);
  int triangle = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    const double position = (static_cast<double>(k) + offset) * step;
    while (triangle + 1 < num_triangles &&
           cumulative_area[static_cast<size_t>(triangle)] <= position) {
      ++triangle;
    }
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(triangle, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(triangle, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(triangle, 2));
    // Uniform in the triangle: sqrt(r1) spreads the samples evenly away from vertex a.
    const double s = std::sqrt(Uniform(rng));
    const double r = Uniform(rng);
    samples.points.row(k) = ((1.0 - s) * a + s * (1.0 - r) * b + s * r * c).transpose();
    if (options.normals) samples.normals.row(k) = (b - a).cross(c - a).normalized().transpose();
  }
  return samples;
}

}  // namespace ncslam::eval
