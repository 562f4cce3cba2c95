#include "ncslam/io/mesh.h"

#include <stdexcept>

namespace ncslam::io {

void ValidateMesh(const Mesh& mesh, const std::string& what) {
  if (!mesh.vertices.allFinite()) {
    throw std::invalid_argument(what + ": a vertex has a non-finite (NaN or inf) coordinate");
  }
  if (mesh.normals.rows() != 0 && mesh.normals.rows() != mesh.vertices.rows()) {
    throw std::invalid_argument(what + ": " + std::to_string(mesh.normals.rows()) +
                                " normals for " + std::to_string(mesh.NumVertices()) + " vertices");
  }
  if (!mesh.normals.allFinite()) {
    throw std::invalid_argument(what + ": a normal has a non-finite (NaN or inf) component");
  }
  if (mesh.triangles.rows() > 0) {
    const int min_index = mesh.triangles.minCoeff();
    const int max_index = mesh.triangles.maxCoeff();
    if (min_index < 0 || max_index >= mesh.NumVertices()) {
      throw std::invalid_argument(what + ": triangle vertex index out of range (indices " +
                                  std::to_string(min_index) + ".." + std::to_string(max_index) +
                                  ", " + std::to_string(mesh.NumVertices()) + " vertices)");
    }
  }
  if (mesh.colors.rows() != 0 && mesh.colors.rows() != mesh.vertices.rows()) {
    throw std::invalid_argument(what + ": " + std::to_string(mesh.colors.rows()) + " colours for " +
                                std::to_string(mesh.NumVertices()) + " vertices");
  }
}

Mesh TransformMesh(const SE3& T_b_a, const Mesh& mesh_a) {
  Mesh mesh_b = mesh_a;
  const Eigen::Matrix3d R_b_a = T_b_a.RotationMatrix();
  // Row-vector form: p_b^T = p_a^T R^T + t^T.
  mesh_b.vertices =
      (mesh_a.vertices * R_b_a.transpose()).rowwise() + T_b_a.translation().transpose();
  if (mesh_a.HasNormals()) mesh_b.normals = mesh_a.normals * R_b_a.transpose();
  return mesh_b;
}

double BoundingBoxDiagonal(const Mesh& mesh) {
  if (mesh.vertices.rows() < 2) return 0.0;
  return (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
}

double SurfaceArea(const Mesh& mesh) {
  double area = 0.0;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(i, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

Eigen::Vector3d SurfaceCentroid(const Mesh& mesh) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (int t = 0; t < mesh.NumTriangles(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(t, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(t, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    weighted += A * (a + b + c) / 3.0;
    area += A;
  }
  return area > 0.0 ? Eigen::Vector3d(weighted / area) : Eigen::Vector3d::Zero();
}

}  // namespace ncslam::io
