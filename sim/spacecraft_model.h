// A renderable spacecraft: a triangle mesh in its body frame (the TRF convention: +X payload /
// boresight, +Y solar-wing axis, origin at the surface centroid; metres), one material per
// triangle, and the symmetry candidates of the shape (rotations T_obj_objsym under which it
// looks the same; identity first).
#pragma once

#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/mesh.h"
#include "ncslam/sim/material.h"

namespace ncslam::sim {

struct SpacecraftModel {
  std::string name;
  io::Mesh mesh;                       // body frame, metres; per-vertex colours optional
  std::vector<int> triangle_material;  // one index into `materials` per triangle
  std::vector<Material> materials;
  std::vector<SE3> symmetries;  // T_obj_objsym, identity first
  // The shape family of a random procedural spacecraft (RandomSpacecraftFamilies()), empty for
  // every other model.
  std::string family;

  // Throws std::invalid_argument when sizes disagree or an index is out of range.
  void Validate() const;
};

}  // namespace ncslam::sim
