#include "ncslam/sim/spacecraft_model.h"

#include <stdexcept>

namespace ncslam::sim {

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
  if (symmetries.empty()) {
    throw std::invalid_argument("model '" + name + "': the symmetry list must hold the identity");
  }
}

}  // namespace ncslam::sim
