// A renderable spacecraft: a triangle mesh in its body frame (the TRF convention: +X payload /
// boresight, +Y solar-wing axis, origin at the surface centroid; metres), one material per
// triangle, and the symmetry candidates of the shape (rotations T_obj_objsym under which it
// looks the same; identity first).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/mesh.h"
#include "ncslam/sim/material.h"

namespace ncslam::sim {

// What a triangle of a procedural spacecraft belongs to (SpacecraftModel::triangle_part): the
// parts whose place on the body tells which way its axes point (the payload at +X, a
// telescope's aperture and its door at +X, the door hinged at +Z, the aft shroud at -X), so
// that a network can be taught to find them (the TRFE part loss, docs/TRFE.md).
enum class SpacecraftPart : std::int8_t {
  kBody = 0,      // bus, tube, rails, masts and anything not named below
  kSolarPanel,    // a deployed solar-array panel
  kApertureDoor,  // a telescope's aperture door
  kAperture,      // the inside of a telescope's open end (baffle), a camera's aperture
  kAftEnd,        // a telescope's aft shroud and docking fixture, an engine bell
  kPayload,       // an instrument or docking ring on the +X face
  kAntenna,       // a dish and its boom
};
constexpr int kNumSpacecraftParts = 7;
std::string SpacecraftPartName(SpacecraftPart part);  // "body", "solar_panel", ...

struct SpacecraftModel {
  std::string name;
  io::Mesh mesh;                       // body frame, metres; per-vertex colours optional
  std::vector<int> triangle_material;  // one index into `materials` per triangle
  std::vector<Material> materials;
  // One part per triangle (SpacecraftPart values) for the procedural models, empty for models
  // from mesh files (whose parts are not known).
  std::vector<std::int8_t> triangle_part;
  std::vector<SE3> symmetries;  // T_obj_objsym, identity first
  // The shape family of a random procedural spacecraft (RandomSpacecraftFamilies()), empty for
  // every other model.
  std::string family;

  // Throws std::invalid_argument when sizes disagree or an index or part is out of range.
  void Validate() const;
};

}  // namespace ncslam::sim
