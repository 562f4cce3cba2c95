#include "ncslam/sim/mesh_model_loader.h"

#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>

#include "ncslam/io/mesh_io.h"

namespace ncslam::sim {

void RecentreOnSurfaceCentroid(io::Mesh& mesh) {
  mesh.vertices.rowwise() -= io::SurfaceCentroid(mesh).transpose();
}

Eigen::Matrix3d ParseMeshAxes(const std::string& label) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("--mesh-axes '" + label + "': " + why +
                                 " (expected the signed file axes of body X and Y, e.g. +z,-x)");
  };
  const size_t comma = label.find(',');
  if (comma == std::string::npos) throw bad("no comma");
  auto axis = [&](std::string text) -> Eigen::Vector3d {
    if (text.size() != 2 || (text[0] != '+' && text[0] != '-')) throw bad("'" + text + "'");
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[1])));
    if (c < 'x' || c > 'z') throw bad("'" + text + "' is not x, y or z");
    return (text[0] == '-' ? -1.0 : 1.0) * Eigen::Vector3d::Unit(c - 'x');
  };
  const Eigen::Vector3d x = axis(label.substr(0, comma)), y = axis(label.substr(comma + 1));
  if (std::abs(x.dot(y)) > 0.5) throw bad("X and Y must be different axes");
  Eigen::Matrix3d R;  // rows: the body axes in file coordinates
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = x.cross(y).transpose();
  return R;
}

SpacecraftModel LoadMeshModel(const std::filesystem::path& path, double scale,
                              const Eigen::Matrix3d& R_trf_file) {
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
  model.mesh.vertices = (scale * model.mesh.vertices) * R_trf_file.transpose();
  if (model.mesh.normals.rows() == model.mesh.vertices.rows()) {
    model.mesh.normals = model.mesh.normals * R_trf_file.transpose();
  }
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
