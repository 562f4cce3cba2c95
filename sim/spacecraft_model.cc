#include "ncslam/sim/spacecraft_model.h"

#include <stdexcept>

namespace ncslam::sim {

std::string SpacecraftPartName(SpacecraftPart part) {
  switch (part) {
    case SpacecraftPart::kBody:
      return "body";
    case SpacecraftPart::kSolarPanel:
      return "solar_panel";
    case SpacecraftPart::kApertureDoor:
      return "aperture_door";
    case SpacecraftPart::kAperture:
      return "aperture";
    case SpacecraftPart::kAftEnd:
      return "aft_end";
    case SpacecraftPart::kPayload:
      return "payload";
    case SpacecraftPart::kAntenna:
      return "antenna";
  }
  return "unknown";
}

void SpacecraftModel::Validate() const {
  io::ValidateMesh(mesh, "model '" + name + "'");
  if (static_cast<int>(triangle_material.size()) != mesh.NumTriangles()) {
    throw std::invalid_argument(
        "model '" + name + "': " + std::to_string(triangle_material.size()) +
        " triangle materials for " + std::to_string(mesh.NumTriangles()) + " triangles");
  }
  for (int m : triangle_material) {
    if (m < 0 || m >= static_cast<int>(materials.size())) {
      throw std::invalid_argument("model '" + name + "': material index " + std::to_string(m) +
                                  " out of range");
    }
  }
  if (!triangle_part.empty() && static_cast<int>(triangle_part.size()) != mesh.NumTriangles()) {
    throw std::invalid_argument("model '" + name + "': " + std::to_string(triangle_part.size()) +
                                " triangle parts for " + std::to_string(mesh.NumTriangles()) +
                                " triangles");
  }
  for (std::int8_t p : triangle_part) {
    if (p < 0 || p >= kNumSpacecraftParts) {
      throw std::invalid_argument("model '" + name + "': part " + std::to_string(p) +
                                  " out of range");
    }
  }
  if (symmetries.empty()) {
    throw std::invalid_argument("model '" + name + "': the symmetry list must hold the identity");
  }
}

}  // namespace ncslam::sim
