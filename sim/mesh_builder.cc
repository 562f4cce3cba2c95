#include "ncslam/sim/mesh_builder.h"

#include "ncslam/sim/mesh_model_loader.h"

#include <cmath>
#include <stdexcept>

namespace ncslam::sim {

int MeshBuilder::AddMaterial(const Material& material) {
  for (size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == material.name) return static_cast<int>(i);
  }
  materials_.push_back(material);
  return static_cast<int>(materials_.size()) - 1;
}

int MeshBuilder::AddVertex(const Eigen::Vector3d& p) {
  vertices_.push_back(p);
  return static_cast<int>(vertices_.size()) - 1;
}

void MeshBuilder::AddTriangle(int a, int b, int c, int material) {
  triangles_.emplace_back(a, b, c);
  triangle_material_.push_back(material);
  triangle_part_.push_back(static_cast<std::int8_t>(part_));
}

void MeshBuilder::AddQuad(int a, int b, int c, int d, int material) {
  AddTriangle(a, b, c, material);
  AddTriangle(a, c, d, material);
}

void MeshBuilder::AddBox(const SE3& T_obj_part, const Eigen::Vector3d& size, int material) {
  const Eigen::Vector3d h = 0.5 * size;
  // Each face gets its own 4 vertices so normals stay sharp.
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(),
                      v = Eigen::Vector3d::Zero();
      n[axis] = sign * h[axis];
      u[u_axis] = h[u_axis];
      v[v_axis] = sign * h[v_axis];  // flip v on the negative face to keep the winding outward
      const int a = AddVertex(T_obj_part * (n - u - v));
      const int b = AddVertex(T_obj_part * (n + u - v));
      const int c = AddVertex(T_obj_part * (n + u + v));
      const int d = AddVertex(T_obj_part * (n - u + v));
      AddQuad(a, b, c, d, material);
    }
  }
}

void MeshBuilder::AddCylinder(const SE3& T_obj_part, double radius, double length, int segments,
                              int material, bool cap_start, bool cap_end) {
  if (segments < 3) throw std::invalid_argument("AddCylinder: at least 3 segments");
  std::vector<int> ring0, ring1;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * M_PI * k / segments;
    const Eigen::Vector3d r(0.0, radius * std::cos(a), radius * std::sin(a));
    ring0.push_back(AddVertex(T_obj_part * r));
    ring1.push_back(AddVertex(T_obj_part * (r + Eigen::Vector3d(length, 0, 0))));
  }
  for (int k = 0; k < segments; ++k) {
    const int n = (k + 1) % segments;
    AddQuad(ring0[k], ring0[n], ring1[n], ring1[k], material);
  }
  if (cap_start) {
    const int c = AddVertex(T_obj_part * Eigen::Vector3d::Zero());
    for (int k = 0; k < segments; ++k)
      AddTriangle(c, ring0[(k + 1) % segments], ring0[k], material);
  }
  if (cap_end) {
    const int c = AddVertex(T_obj_part * Eigen::Vector3d(length, 0, 0));
    for (int k = 0; k < segments; ++k)
      AddTriangle(c, ring1[k], ring1[(k + 1) % segments], material);
  }
}

void MeshBuilder::AddDish(const SE3& T_obj_part, double radius, double depth, int segments,
                          int rings, int material) {
  // x = depth * (rho / radius)^2: the vertex at the origin, the rim at x = depth.
  const int centre = AddVertex(T_obj_part * Eigen::Vector3d::Zero());
  std::vector<std::vector<int>> ring_ids;
  for (int r = 1; r <= rings; ++r) {
    const double rho = radius * r / rings;
    std::vector<int> ids;
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      const double x = depth * (rho / radius) * (rho / radius);
      ids.push_back(
          AddVertex(T_obj_part * Eigen::Vector3d(x, rho * std::cos(a), rho * std::sin(a))));
    }
    ring_ids.push_back(ids);
  }
  for (int k = 0; k < segments; ++k) {
    const int n = (k + 1) % segments;
    AddTriangle(centre, ring_ids[0][k], ring_ids[0][n], material);  // inner face
    AddTriangle(centre, ring_ids[0][n], ring_ids[0][k], material);  // outer face
    for (int r = 0; r + 1 < rings; ++r) {
      AddQuad(ring_ids[r][k], ring_ids[r + 1][k], ring_ids[r + 1][n], ring_ids[r][n], material);
      AddQuad(ring_ids[r][k], ring_ids[r][n], ring_ids[r + 1][n], ring_ids[r + 1][k], material);
    }
  }
}

SpacecraftModel MeshBuilder::Build(const std::string& name,
                                   const std::vector<SE3>& symmetries) const {
  SpacecraftModel model;
  model.name = name;
  model.materials = materials_;
  model.triangle_material = triangle_material_;
  model.triangle_part = triangle_part_;
  model.symmetries = symmetries;
  model.mesh.vertices.resize(static_cast<int>(vertices_.size()), 3);
  for (size_t i = 0; i < vertices_.size(); ++i) model.mesh.vertices.row(i) = vertices_[i];
  model.mesh.triangles.resize(static_cast<int>(triangles_.size()), 3);
  for (size_t i = 0; i < triangles_.size(); ++i) model.mesh.triangles.row(i) = triangles_[i];
  RecentreOnSurfaceCentroid(model.mesh);
  model.Validate();
  return model;
}

SE3 RotationAbout(const Eigen::Vector3d& axis, double angle) {
  return SE3(SO3Exp(angle * axis.normalized()), Eigen::Vector3d::Zero());
}

std::vector<SE3> TwoFoldSymmetries() {
  return {SE3(), RotationAbout(Eigen::Vector3d::UnitX(), M_PI),
          RotationAbout(Eigen::Vector3d::UnitY(), M_PI),
          RotationAbout(Eigen::Vector3d::UnitZ(), M_PI)};
}

std::vector<SE3> AxialSymmetries(int steps) {
  std::vector<SE3> out;
  for (int k = 0; k < steps; ++k)
    out.push_back(RotationAbout(Eigen::Vector3d::UnitX(), 2 * M_PI * k / steps));
  return out;
}

std::vector<SE3> SquarePrismSymmetries() {
  std::vector<SE3> out;
  for (int flip = 0; flip < 2; ++flip) {
    for (int k = 0; k < 4; ++k) {
      const SE3 spin = RotationAbout(Eigen::Vector3d::UnitX(), M_PI / 2 * k);
      out.push_back(flip ? RotationAbout(Eigen::Vector3d::UnitZ(), M_PI) * spin : spin);
    }
  }
  return out;
}

std::vector<SE3> CubeSymmetries() {
  // All signed permutation matrices with determinant +1.
  std::vector<SE3> out{SE3()};
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) R(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (R.determinant() < 0 || R.isIdentity()) continue;
      out.emplace_back(R, Eigen::Vector3d::Zero());
    }
  }
  return out;
}

}  // namespace ncslam::sim
