// Writes meshes and point clouds as PLY: float x, y, z, float nx, ny, nz when the mesh has
// normals, uchar red, green, blue when it has colours, and a face element (uchar count, int
// indices) unless it is a point cloud. Readable by MeshLab, Open3D, CloudCompare, Blender and
// ReadMesh().
#pragma once

#include <filesystem>

#include "ncslam/io/mesh.h"

namespace ncslam::io {

enum class PlyEncoding { kBinary, kAscii };  // binary is little-endian

// Throws std::runtime_error naming the file when the mesh is invalid (see ValidateMesh) or the
// file cannot be written.
void WritePly(const std::filesystem::path& path, const Mesh& mesh,
              PlyEncoding encoding = PlyEncoding::kBinary);

}  // namespace ncslam::io
