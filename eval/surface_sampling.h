// Area-uniform point sampling of a mesh surface, for the chamfer distance (paper eq. 20).
// N = ceil(area / spacing^2) samples, capped at max_samples. Triangles get samples by systematic
// sampling along their cumulative area (each triangle receives floor or ceil of its share
// N * A_i / A), and each sample is uniform inside its triangle. Deterministic for a seed.
#pragma once

#include <cstdint>

#include "ncslam/io/mesh.h"

namespace ncslam::eval {

struct SurfaceSamplingOptions {
  double spacing = 0.005;              // metres per sample side: one sample per spacing^2
  std::int64_t max_samples = 3000000;  // cap per mesh; above it the spacing grows
  std::uint64_t seed = 0;
  bool normals = false;  // also give each sample its triangle's unit normal (SurfaceSamples)
};

struct SurfaceSamples {
  io::PointMatrix points;
  // With SurfaceSamplingOptions::normals, one row per sample: the unit normal of the triangle it
  // lies on (its winding's side); 0 rows otherwise, and for a point cloud.
  io::PointMatrix normals;
  std::int64_t num_samples = 0;    // rows of points (kept when the points are dropped)
  bool from_point_cloud = false;   // the input had no triangles: its vertices, as they are
  bool capped = false;             // max_samples was reached
  double area = 0.0;               // surface area sampled (0 for a point cloud)
  double effective_spacing = 0.0;  // sqrt(area / N): the spacing actually used (0 for a cloud)
};

// Throws std::invalid_argument for a non-positive spacing or cap, or a mesh whose triangles
// have zero total area.
SurfaceSamples SampleSurface(const io::Mesh& mesh, const SurfaceSamplingOptions& options);

}  // namespace ncslam::eval
