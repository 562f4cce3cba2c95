// Loading meshes of any common format into a Mesh, and writing them (PLY). OBJ, STL, glTF/GLB,
// FBX, DAE, 3DS, OFF, ... go through Assimp with node transforms applied (so the vertices are in
// the file's model frame) and polygons triangulated; PLY goes through ReadPly (ply_reader.h).
// Units are the file's; nothing is rescaled.
#pragma once

#include <filesystem>

#include "ncslam/io/mesh.h"
#include "ncslam/io/ply_reader.h"
#include "ncslam/io/ply_writer.h"

namespace ncslam::io {

// All sub-meshes merged into one. Per-vertex colours are kept when the file has them (sub-meshes
// without vertex colours then take their material's diffuse colour). Per-vertex normals are
// read from PLY files only (nx ny nz, see ply_reader.h); meshes read through Assimp have none.
// Throws std::runtime_error naming the file when it is missing, cannot be parsed, or holds no
// vertices.
Mesh ReadMesh(const std::filesystem::path& path);

}  // namespace ncslam::io
