#include "ncslam/eval/symmetry_defect.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "ncslam/eval/primitive_meshes.h"

namespace ncslam::eval {
namespace {

SE3 Turn(int axis, double angle) {
  return SE3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis))),
             Eigen::Vector3d::Zero());
}

// Two meshes as one (the second's vertex indices shifted).
io::Mesh Joined(const io::Mesh& a, const io::Mesh& b) {
  io::Mesh out;
  out.vertices.resize(a.NumVertices() + b.NumVertices(), 3);
  out.vertices << a.vertices, b.vertices;
  out.triangles.resize(a.NumTriangles() + b.NumTriangles(), 3);
  out.triangles << a.triangles, (b.triangles.array() + a.NumVertices()).matrix();
  return out;
}

// A box's half turns are symmetries, a quarter turn that swaps two unequal edges is not, and a
// small plate on one side (a door) makes the half turns that move it visible but far less so
// than a change of the whole outline.
TEST(SymmetryDefect, SmallForSymmetriesLargerAsMoreOfTheSurfaceMoves) {
  const io::Mesh box = MakeBox(Eigen::Vector3d(2.0, 1.0, 0.5));
  const double spacing = DefaultDefectSpacing(box);
  EXPECT_NEAR(spacing, std::sqrt(4.0 + 1.0 + 0.25) / 150.0, 1e-12);
  EXPECT_LT(SymmetryDefect(box, SE3(), spacing), 0.7);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(SymmetryDefect(box, Turn(axis, M_PI), spacing), 0.7) << axis;
  }
  const double quarter = SymmetryDefect(box, Turn(0, M_PI / 2), spacing);
  EXPECT_GT(quarter, 5.0);

  // A 0.3 x 0.3 plate standing 0.2 above the top face's +X end: the half turns about X and Y
  // take it below the box; the half turn about Z keeps it on top, at the -X end.
  io::Mesh plate = MakeBox(Eigen::Vector3d(0.3, 0.3, 0.02));
  plate.vertices.rowwise() += Eigen::RowVector3d(0.8, 0.0, 0.45);
  const io::Mesh door = Joined(box, plate);
  const double s = DefaultDefectSpacing(door);
  const double about_x = SymmetryDefect(door, Turn(0, M_PI), s);
  EXPECT_GT(about_x, 0.7);
  EXPECT_LT(about_x, quarter);
  EXPECT_GT(SymmetryDefect(door, Turn(1, M_PI), s), 0.7);
  EXPECT_GT(SymmetryDefect(door, Turn(2, M_PI), s), 0.7);
  EXPECT_LT(SymmetryDefect(door, SE3(), s), 0.7);
  // The three half turns at the default spacing, in the order X, Y, Z.
  const std::array<double, 3> half_turns = HalfTurnDefects(door);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(half_turns[axis], SymmetryDefect(door, Turn(axis, M_PI), s), 1e-9) << axis;
  }
  for (double d : HalfTurnDefects(box)) EXPECT_LT(d, 0.7);
}

TEST(SymmetryDefect, RejectsAMeshWithoutTrianglesAndABadSpacing) {
  io::Mesh cloud;
  cloud.vertices = Eigen::MatrixXd::Random(10, 3);
  EXPECT_THROW(SymmetryDefect(cloud, SE3(), 0.01), std::invalid_argument);
  const io::Mesh box = MakeBox(Eigen::Vector3d::Ones());
  EXPECT_THROW(SymmetryDefect(box, SE3(), 0.0), std::invalid_argument);
  EXPECT_THROW(SymmetryDefect(box, SE3(), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
