#include "ncslam/eval/primitive_meshes.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ncslam::eval {

io::Mesh MakeBox(const Eigen::Vector3d& size) {
  if (!(size.minCoeff() > 0.0) || !size.allFinite()) {
    throw std::invalid_argument("MakeBox: edge lengths must be positive and finite");
  }
  const Eigen::Vector3d h = 0.5 * size;
  io::Mesh box;
  box.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) {  // bit 0: x, bit 1: y, bit 2: z (set = positive side)
    box.vertices.row(i) << ((i & 1) ? h.x() : -h.x()), ((i & 2) ? h.y() : -h.y()),
        ((i & 4) ? h.z() : -h.z());
  }
  box.triangles.resize(12, 3);
  box.triangles << 0, 2, 3, 0, 3, 1,  // z = -h
      4, 5, 7, 4, 7, 6,               // z = +h
      0, 1, 5, 0, 5, 4,               // y = -h
      2, 6, 7, 2, 7, 3,               // y = +h
      0, 4, 6, 0, 6, 2,               // x = -h
      1, 3, 7, 1, 7, 5;               // x = +h
  return box;
}

io::Mesh MakeIcosphere(double radius, int subdivisions) {
  if (!(radius > 0.0) || !std::isfinite(radius) || subdivisions < 0 || subdivisions > 8) {
    throw std::invalid_argument("MakeIcosphere: radius must be positive, subdivisions in [0, 8]");
  }
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> vertices = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                                           {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                                           {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  std::vector<Eigen::Vector3i> triangles = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : vertices) v.normalize();

  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> edge(std::min(a, b), std::max(a, b));
      auto it = midpoints.find(edge);
      if (it != midpoints.end()) return it->second;
      vertices.push_back((vertices[a] + vertices[b]).normalized());
      const int index = static_cast<int>(vertices.size()) - 1;
      midpoints.emplace(edge, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(4 * triangles.size());
    for (const auto& t : triangles) {
      const int ab = midpoint(t[0], t[1]);
      const int bc = midpoint(t[1], t[2]);
      const int ca = midpoint(t[2], t[0]);
      finer.emplace_back(t[0], ab, ca);
      finer.emplace_back(t[1], bc, ab);
      finer.emplace_back(t[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    triangles = std::move(finer);
  }

  io::Mesh sphere;
  sphere.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) sphere.vertices.row(i) = radius * vertices[i];
  sphere.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) sphere.triangles.row(i) = triangles[i];
  return sphere;
}

}  // namespace ncslam::eval
