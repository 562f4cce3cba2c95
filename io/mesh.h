// A triangle mesh or point cloud in one frame, as plain matrices (one row per vertex/triangle),
// and the few operations the metrics need on it. A mesh with no triangles is a point cloud.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "ncslam/core/se3.h"

namespace ncslam::io {

using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using TriangleMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using ColorMatrix = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Mesh {
  PointMatrix vertices;      // N x 3, metres (or the file's units)
  TriangleMatrix triangles;  // M x 3 vertex indices, counter-clockwise seen from outside; may be 0
  ColorMatrix colors;        // N x 3 RGB per vertex, or 0 rows when the mesh has no colours
  // N x 3 unit per-vertex normals, or 0 rows when the mesh has none. Kept as given (a file's
  // normals are not renormalised, so they may be of any length, zero included).
  PointMatrix normals;

  int NumVertices() const { return static_cast<int>(vertices.rows()); }
  int NumTriangles() const { return static_cast<int>(triangles.rows()); }
  bool IsPointCloud() const { return triangles.rows() == 0; }
  bool HasColors() const { return colors.rows() > 0; }
  bool HasNormals() const { return normals.rows() > 0; }
};

// Throws std::invalid_argument when the mesh is inconsistent: non-finite vertices or normals,
// triangle indices out of range, or a colour or normal count that is neither 0 nor the vertex
// count. The length of the normals is not checked. `what` names the mesh (e.g. its file) in the
// message.
void ValidateMesh(const Mesh& mesh, const std::string& what);

// The same mesh with every vertex mapped by T_b_a (the mesh is given in frame a), and every
// normal rotated by its rotation: n_b = R_b_a * n_a.
Mesh TransformMesh(const SE3& T_b_a, const Mesh& mesh_a);

// Length of the diagonal of the axis-aligned bounding box of the vertices (0 for < 2 vertices).
double BoundingBoxDiagonal(const Mesh& mesh);

// Total area of the triangles, in squared units of the vertices.
double SurfaceArea(const Mesh& mesh);

// Area-weighted mean of the triangle centroids (the TRF origin of a model); zero for a mesh
// without area.
Eigen::Vector3d SurfaceCentroid(const Mesh& mesh);

}  // namespace ncslam::io
