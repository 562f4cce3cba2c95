// Assembles a SpacecraftModel from primitives (boxes, cylinders, thin panels, dishes), each
// placed by a transform T_obj_part and given a material. Triangles are counter-clockwise seen
// from outside.
#pragma once

#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

class MeshBuilder {
 public:
  // Returns the material's index (materials with the same name are shared).
  int AddMaterial(const Material& material);

  // The part (SpacecraftModel::triangle_part) of the triangles added from now on; kBody at first.
  void SetPart(SpacecraftPart part) { part_ = part; }
  SpacecraftPart part() const { return part_; }

  // A box of edge lengths `size` centred at the part origin.
  void AddBox(const SE3& T_obj_part, const Eigen::Vector3d& size, int material);
  // A cylinder along the part's +X axis from x = 0 to x = length, closed by flat caps
  // (`cap_start`, `cap_end`); `segments` around.
  void AddCylinder(const SE3& T_obj_part, double radius, double length, int segments, int material,
                   bool cap_start = true, bool cap_end = true);
  // A shallow parabolic dish opening towards the part's +X axis: rim radius, depth, `segments`
  // around and `rings` radially; both faces (it is thin).
  void AddDish(const SE3& T_obj_part, double radius, double depth, int segments, int rings,
               int material);

  // The model with its origin moved to the area-weighted centroid of the surface (the TRF
  // origin); `symmetries` must start with the identity.
  SpacecraftModel Build(const std::string& name, const std::vector<SE3>& symmetries) const;

 private:
  int AddVertex(const Eigen::Vector3d& p);
  void AddTriangle(int a, int b, int c, int material);
  void AddQuad(int a, int b, int c, int d, int material);  // a b c d counter-clockwise

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<int> triangle_material_;
  std::vector<std::int8_t> triangle_part_;
  SpacecraftPart part_ = SpacecraftPart::kBody;
  std::vector<Material> materials_;
};

// The rotations about the body axes by multiples of 90 / 180 degrees used as symmetry sets.
SE3 RotationAbout(const Eigen::Vector3d& axis, double angle);
// {I, Rx(180), Ry(180), Rz(180)}: X or -X, Y or -Y (two-fold, the "X or -X" of
// docs/ARCHITECTURE.md 1.3).
std::vector<SE3> TwoFoldSymmetries();
// Rotations about +X by k * 360 / steps degrees, k = 0 .. steps-1 (axial symmetry, sampled).
std::vector<SE3> AxialSymmetries(int steps);
// The 24 rotations of a cube (octahedral group), identity first.
std::vector<SE3> CubeSymmetries();
// The 8 rotations of a square prism along X: 4 about X, times flipping X.
std::vector<SE3> SquarePrismSymmetries();

}  // namespace ncslam::sim
