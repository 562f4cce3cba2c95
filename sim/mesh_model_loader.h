// A renderable model from a mesh file (any format io::ReadMesh reads: OBJ, PLY, STL, glTF/GLB,
// 3DS, FBX, ...). The file's axes are kept (they are not the TRF convention in general), the
// vertices are multiplied by `scale` (for files in other units) and the origin is moved to the
// surface centroid. Colours: each triangle gets the mean of its vertex colours (or of the
// material diffuse colours, as ReadMesh provides them), quantised to 1/16 steps so that equal
// colours share one material; files without colours are light grey. Textures are not used.
// Symmetries: identity only (unknown for an arbitrary file).
#pragma once

#include <filesystem>

#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

// Throws std::runtime_error naming the file when it cannot be read or has no triangles, and
// std::invalid_argument for a non-positive scale.
SpacecraftModel LoadMeshModel(const std::filesystem::path& path, double scale);

// Moves the mesh origin to the area-weighted centroid of its triangles (the TRF origin).
void RecentreOnSurfaceCentroid(io::Mesh& mesh);

}  // namespace ncslam::sim
