#include "ncslam/eval/symmetry_defect.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncslam/eval/chamfer.h"

namespace ncslam::eval {

double DefaultDefectSpacing(const io::Mesh& mesh) {
  return std::max(0.002, io::BoundingBoxDiagonal(mesh) / 150.0);
}

double SymmetryDefect(const io::Mesh& mesh, const SE3& S, double spacing) {
  if (mesh.NumTriangles() == 0) {
    throw std::invalid_argument("SymmetryDefect: the mesh has no triangles");
  }
  if (!(spacing > 0.0)) throw std::invalid_argument("SymmetryDefect: the spacing must be > 0");
  ChamferOptions options;
  options.sampling.spacing = spacing;
  options.sampling.max_samples = 200000;
  const io::Mesh moved = io::TransformMesh(S, mesh);
  return ComputeChamfer(moved, mesh, options).chamfer / spacing;
}

std::array<double, 3> HalfTurnDefects(const io::Mesh& mesh) {
  const double spacing = DefaultDefectSpacing(mesh);
  std::array<double, 3> out;
  for (int axis = 0; axis < 3; ++axis) {
    const SE3 half_turn(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(axis))),
                        Eigen::Vector3d::Zero());
    out[axis] = SymmetryDefect(mesh, half_turn, spacing);
  }
  return out;
}

}  // namespace ncslam::eval
