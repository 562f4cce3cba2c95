// OpenVDB is included here only: it is slow to compile (about half a minute per file).
#include "ncslam/recon/field_mesher.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

namespace ncslam::recon {
namespace {

openvdb::FloatGrid::Ptr ToLevelSet(const VoxelField& field, double min_weight) {
  static std::once_flag initialised;
  std::call_once(initialised, [] { openvdb::initialize(); });
  const float background = static_cast<float>(field.truncation());
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  // Index (i, j, k) at h * (i, j, k): the field's vertex positions (factors/field_cell.h).
  grid->setTransform(openvdb::math::Transform::createLinearTransform(field.voxel_size()));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto accessor = grid->getAccessor();
  for (const FieldVertex& v : field.vertices()) {
    if (v.weight < min_weight) continue;
    const float s = static_cast<float>(
        std::clamp(static_cast<double>(v.sdf), -field.truncation(), field.truncation()));
    accessor.setValue(openvdb::Coord(v.index.x(), v.index.y(), v.index.z()), s);
  }
  // Without it, the inactive voxels inside keep the positive background and volumeToMesh
  // finds a second, inner surface.
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

bool FaceObserved(const VoxelField& field, const Eigen::Vector3d& centroid, double min_weight) {
  const Eigen::Vector3i base = factors::CellOf(centroid, field.voxel_size());
  for (int c = 0; c < factors::kCellCorners; ++c) {
    const int p = field.Find(base + factors::CellCornerOffset(c));
    if (p < 0 || field.vertex(p).weight < min_weight) return false;
  }
  return true;
}

std::uint8_t ToByte(double x) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(x, 0.0, 1.0)));
}

}  // namespace

io::Mesh ExtractMesh(const VoxelField& field, const MeshOptions& options) {
  io::Mesh mesh;
  if (field.empty()) return mesh;
  const openvdb::FloatGrid::Ptr grid = ToLevelSet(field, options.min_weight);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, /*isovalue=*/0.0,
                               /*adaptivity=*/0.0);

  std::vector<Eigen::Vector3i> faces;
  faces.reserve(triangles.size() + 2 * quads.size());
  auto vertex = [&](unsigned i) {
    return Eigen::Vector3d(points[i].x(), points[i].y(), points[i].z());
  };
  auto add = [&](unsigned a, unsigned b, unsigned c) {
    // OpenVDB winds level-set faces clockwise seen from outside; io::Mesh wants
    // counter-clockwise (tests/recon: outward normals on a sphere).
    const Eigen::Vector3d centroid = (vertex(a) + vertex(b) + vertex(c)) / 3.0;
    if (FaceObserved(field, centroid, options.min_weight)) {
      faces.emplace_back(static_cast<int>(a), static_cast<int>(c), static_cast<int>(b));
    }
  };
  for (const auto& t : triangles) add(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    add(q[0], q[1], q[2]);
    add(q[0], q[2], q[3]);
  }

  // Keep only the vertices the kept faces use.
  std::vector<int> remap(points.size(), -1);
  int used = 0;
  for (const auto& f : faces) {
    for (int k = 0; k < 3; ++k) {
      if (remap[f[k]] < 0) remap[f[k]] = used++;
    }
  }
  mesh.vertices.resize(used, 3);
  mesh.colors.resize(used, 3);
  for (size_t i = 0; i < points.size(); ++i) {
    if (remap[i] < 0) continue;
    const Eigen::Vector3d x = vertex(static_cast<unsigned>(i));
    mesh.vertices.row(remap[i]) = x.transpose();
    const auto appearance = field.AppearanceAt(x);
    const Eigen::Vector3d rgb =
        appearance ? Eigen::Vector3d(appearance->head<3>()) : Eigen::Vector3d(0.5, 0.5, 0.5);
    for (int k = 0; k < 3; ++k) mesh.colors(remap[i], k) = ToByte(rgb[k]);
  }
  mesh.triangles.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) mesh.triangles(static_cast<int>(f), k) = remap[faces[f][k]];
  }
  return mesh;
}

}  // namespace ncslam::recon
