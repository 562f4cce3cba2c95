// The Embree BVH of one triangle mesh, built once, and the two ray queries the renderer needs:
// the nearest hit and "is anything in the way" (shadow rays). Rays and the mesh share one frame.
//
// Embree intersects in single precision; the distance of a hit along the ray is recomputed in
// double from the hit triangle's plane, so depth is exact to double precision.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/io/mesh.h"

namespace ncslam::sim {

struct RayHit {
  int triangle = -1;
  double t = 0.0;  // ray parameter: point = origin + t * direction (direction need not be unit)
  double barycentric_u = 0.0;  // point = (1 - u - v) p0 + u p1 + v p2
  double barycentric_v = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, counter-clockwise (not flipped)
};

class EmbreeScene {
 public:
  // Throws std::runtime_error if Embree fails. A mesh without triangles gives an empty scene.
  explicit EmbreeScene(const io::Mesh& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The nearest hit with t > 0, if any. Thread-safe.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 RayHit* hit) const;
  // Whether the ray from origin (t > 0, unbounded) hits anything. Thread-safe.
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ncslam::sim
