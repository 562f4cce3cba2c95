// Reads PLY meshes and point clouds (ascii, binary little- and big-endian): vertex x, y, z
// (any numeric type), optional normals nx, ny, nz (any numeric type; all three or none, stored
// as read: not renormalised, so zero-length normals are kept), optional red, green, blue (uchar,
// or float in [0, 1]), and an optional face element whose vertex_indices lists are
// fan-triangulated. Other elements and properties are skipped. A PLY without faces is a point
// cloud.
//
// Written here instead of going through Assimp because Assimp 5.2's PLY importer hangs on a
// truncated header and silently accepts truncated or out-of-range data.
#pragma once

#include <filesystem>

#include "ncslam/io/mesh.h"

namespace ncslam::io {

// Throws std::runtime_error naming the file and what was wrong (missing file, bad header,
// unsupported type, truncated data, non-finite coordinates or normals, only some of nx, ny, nz,
// a coordinate, normal or colour given as a list, a list length or vertex index that is not a
// whole number, index out of range, ...).
Mesh ReadPly(const std::filesystem::path& path);

}  // namespace ncslam::io
