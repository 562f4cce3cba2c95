#include "ncslam/sim/mesh_model_loader.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "ncslam/io/mesh_io.h"

namespace ncslam::sim {

void RecentreOnSurfaceCentroid(io::Mesh& mesh) {
  mesh.vertices.rowwise() -= io::SurfaceCentroid(mesh).transpose();
}

SpacecraftModel LoadMeshModel(const std::filesystem::path& path, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("--mesh-scale must be a positive number");
  }
  SpacecraftModel model;
  model.name = path.stem().string();
  model.mesh = io::ReadMesh(path);
  if (model.mesh.NumTriangles() == 0) {
    throw std::runtime_error(path.string() +
                             ": has no triangles (a point cloud cannot be rendered)");
  }
  model.mesh.vertices *= scale;
  RecentreOnSurfaceCentroid(model.mesh);

  std::map<int, int> material_of_colour;  // quantised RGB -> material index
  for (int t = 0; t < model.mesh.NumTriangles(); ++t) {
    Eigen::Vector3d rgb(0.7, 0.7, 0.7);
    if (model.mesh.HasColors()) {
      rgb.setZero();
      for (int k = 0; k < 3; ++k) {
        rgb += model.mesh.colors.row(model.mesh.triangles(t, k)).cast<double>().transpose() / 765.0;
      }
    }
    const Eigen::Vector3i q = (rgb * 15.0).array().round().cast<int>();
    const int code = q.x() * 256 + q.y() * 16 + q.z();
    auto it = material_of_colour.find(code);
    if (it == material_of_colour.end()) {
      const Eigen::Vector3d albedo = q.cast<double>() / 15.0;
      model.materials.push_back(
          Material::Plain("colour_" + std::to_string(code), albedo, 0.3, 30.0));
      it = material_of_colour.emplace(code, static_cast<int>(model.materials.size()) - 1).first;
    }
    model.triangle_material.push_back(it->second);
  }
  model.symmetries = {SE3()};
  model.Validate();
  return model;
}

}  // namespace ncslam::sim
