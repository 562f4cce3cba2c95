// Helpers for the generator tests: single-material models of simple meshes, a quad, and the
// settings that make renders easy to reason about (no stars, fixed thread count).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <utility>

#include "ncslam/io/mesh.h"
#include "ncslam/sim/renderer.h"
#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::test {

inline sim::SpacecraftModel MakeModel(io::Mesh mesh,
                                      const Eigen::Vector3d& albedo = Eigen::Vector3d(0.6, 0.6,
                                                                                      0.6)) {
  sim::SpacecraftModel model;
  model.name = "test";
  model.mesh = std::move(mesh);
  model.materials.push_back(sim::Material::Plain("plain", albedo));
  model.triangle_material.assign(model.mesh.NumTriangles(), 0);
  model.symmetries.push_back(SE3::Identity());
  return model;
}

// A square of half-size h in the plane z = 0, normal +z (two triangles).
inline io::Mesh MakeQuad(double h) {
  io::Mesh quad;
  quad.vertices.resize(4, 3);
  quad.vertices << -h, -h, 0.0, h, -h, 0.0, h, h, 0.0, -h, h, 0.0;
  quad.triangles.resize(2, 3);
  quad.triangles << 0, 1, 2, 0, 2, 3;
  return quad;
}

// Appends `part` to `mesh` (vertex indices shifted; colours dropped).
inline void AppendMesh(const io::Mesh& part, io::Mesh* mesh) {
  const int nv = mesh->NumVertices(), nt = mesh->NumTriangles();
  mesh->vertices.conservativeResize(nv + part.NumVertices(), 3);
  mesh->vertices.bottomRows(part.NumVertices()) = part.vertices;
  mesh->triangles.conservativeResize(nt + part.NumTriangles(), 3);
  mesh->triangles.bottomRows(part.NumTriangles()) = part.triangles.array() + nv;
  mesh->colors.resize(0, 3);
}

inline io::Mesh Translated(io::Mesh mesh, const Eigen::Vector3d& t) {
  mesh.vertices.rowwise() += t.transpose();
  return mesh;
}

inline sim::RenderSettings QuietSettings() {
  sim::RenderSettings settings;
  settings.star_field = false;
  settings.num_threads = 2;
  return settings;
}

inline double DegToRad(double degrees) { return degrees * M_PI / 180.0; }

}  // namespace ncslam::test
