// Simple closed meshes built in code, centred at the origin, triangles counter-clockwise seen
// from outside: for tests, examples and the synthetic generator.
#pragma once

#include <Eigen/Core>

#include "ncslam/io/mesh.h"

namespace ncslam::eval {

// An axis-aligned box with edge lengths `size` (8 vertices, 12 triangles).
io::Mesh MakeBox(const Eigen::Vector3d& size);

// An icosphere: the icosahedron with each triangle split in 4 `subdivisions` times and the
// vertices pushed onto the sphere of radius `radius` (20 * 4^subdivisions triangles).
io::Mesh MakeIcosphere(double radius, int subdivisions);

}  // namespace ncslam::eval
