#include "apps/trfe_table.h"

#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "ncslam/eval/symmetry_defect.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/io/atomic_file.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/trfe_shape.h"

namespace ncslam::apps {

void PrintTrfeTable(std::ostream& out, const std::vector<TrfeTableRow>& rows) {
  out << "\nRotation error E_R in degrees, minimised over the accepted answers of the true "
         "category (mean / median)\n";
  out << fmt::format("{:<28} {:>15} {:>15} {:>15} {:>15} {:>15} {:>9} {:>9} {:>7} {:>8} {:>9}\n",
                     "method", "nosym", "twofold", "axial", "square", "all", "<10 deg", ">90 deg",
                     "lines", "class", "ms/cloud");
  auto cell = [](const trfe::TrfeScore& s) {
    if (s.count == 0) return std::string("-");  // no test cloud of the category (eval --family)
    return fmt::format("{:.2f} / {:.2f}", s.mean_error_deg, s.median_error_deg);
  };
  for (const TrfeTableRow& row : rows) {
    const trfe::TrfeScores& s = row.scores;
    std::string method =
        row.method.size() > 28 ? "..." + row.method.substr(row.method.size() - 25) : row.method;
    out << fmt::format(
        "{:<28} {:>15} {:>15} {:>15} {:>15} {:>15} {:>8.1f}% {:>8.1f}% {:>7.2f} {:>7.1f}% "
        "{:>9.2f}\n",
        method, cell(s.per_category[0]), cell(s.per_category[1]), cell(s.per_category[2]),
        cell(s.per_category[3]), cell(s.all), 100 * s.all.within_10deg, 100 * s.all.beyond_90deg,
        s.all.mean_line_error_deg, 100 * s.all.accuracy, s.milliseconds_per_cloud);
  }
  out << "\n";
  for (const TrfeTableRow& row : rows) out << "  " << row.method << ": " << row.description << "\n";
  out << "  (" << rows.front().scores.all.count
      << " test clouds; >90 deg = an axis reversed or swapped; lines = mean E_R up to the "
         "directions of X and Y, as if every direction were right; class = classifier "
         "accuracy)\n";
}

HalfTurnDefects MeasureHalfTurnDefects(const std::vector<TrfeTableRow>& rows) {
  HalfTurnDefects defects;
  for (const TrfeTableRow& row : rows) {
    for (const trfe::TrfeCloudScore& c : row.scores.per_cloud) {
      if (defects.count(c.shape)) continue;
      defects[c.shape] = eval::HalfTurnDefects(sim::MakeProceduralModel(c.shape).mesh);
    }
  }
  return defects;
}

void WriteTrfeCloudCsv(const std::filesystem::path& path, const std::vector<TrfeTableRow>& rows,
                       const HalfTurnDefects& defects) {
  std::ostringstream out;
  out << "method,shape,category,correct_category,error_deg,line_error_deg,confidence,"
         "direction_confidence,x_reversed,y_reversed,z_reversed,half_turn_defect_x,"
         "half_turn_defect_y,half_turn_defect_z\n";
  for (const TrfeTableRow& row : rows) {
    for (const trfe::TrfeCloudScore& c : row.scores.per_cloud) {
      // Quoted: a method may be several files joined by " + ".
      // The reversed axes: 1 or 0, empty where the true category leaves the direction open.
      const auto way = [](int r) { return r < 0 ? std::string() : std::to_string(r); };
      const std::array<double, 3>& d = defects.at(c.shape);
      out << fmt::format(
          "\"{}\",{},{},{},{:.3f},{:.3f},{:.4f},{:.4f},{},{},{},{:.2f},{:.2f},{:.2f}\n", row.method,
          c.shape, trfe::CategoryName(c.category), c.correct ? 1 : 0, c.error_deg, c.line_error_deg,
          c.confidence, c.direction_confidence, way(c.reversed[0]), way(c.reversed[1]),
          way(c.reversed[2]), d[0], d[1], d[2]);
    }
  }
  try {
    io::WriteFileAtomically(path, out.str());
  } catch (const std::runtime_error&) {
    throw std::runtime_error("cannot write per-cloud results to " + path.string());
  }
}

void PrintTrfePrediction(std::ostream& out, const std::string& source,
                         const trfe::TrfePrediction& p) {
  const Eigen::Matrix3d& R = p.R_cloud_trf;
  out << fmt::format("cloud       {}\n", source);
  out << fmt::format("category    {} (confidence {:.3f}; ", p.category_name, p.confidence);
  for (size_t c = 0; c < p.probabilities.size(); ++c) {
    out << fmt::format("{}{} {:.3f}", c ? ", " : "", trfe::CategoryName(int(c)),
                       p.probabilities[c]);
  }
  out << ")\n";
  out << fmt::format("X (payload) {: .5f} {: .5f} {: .5f}\n", R(0, 0), R(1, 0), R(2, 0));
  out << fmt::format("Y (wings)   {: .5f} {: .5f} {: .5f}\n", R(0, 1), R(1, 1), R(2, 1));
  out << "R_cloud_trf (columns X, Y, Z = X x Y, in the cloud's frame)\n";
  for (int i = 0; i < 3; ++i) {
    out << fmt::format("  {: .6f} {: .6f} {: .6f}\n", R(i, 0), R(i, 1), R(i, 2));
  }
  out << fmt::format(
      "directions  confidence {:.3f} (that X and Y point the right way; 1 where the category or "
      "the network leaves it open)\n",
      p.direction_confidence);
  if (trfe::IsAxial(p.category)) out << "(axial: any rotation about X is equally valid)\n";
  if (p.category == trfe::kTwoFold) out << "(two-fold: X or -X, Y or -Y are equally valid)\n";
  if (p.category == trfe::kSquare) {
    out << "(square prism: X or -X, and Y any of +-Y, +-Z, are equally valid)\n";
  }
  out << fmt::format("centroid    {: .5f} {: .5f} {: .5f} (of the cloud as given)\n",
                     p.centroid.x(), p.centroid.y(), p.centroid.z());
  if (p.has_origin) {
    out << fmt::format(
        "origin      {: .5f} {: .5f} {: .5f} (learned: the whole target's surface centroid)\n",
        p.origin.x(), p.origin.y(), p.origin.z());
  }
  if (!p.centres.empty()) PrintPredictedParts(out, p);
  out << fmt::format("inference   {:.1f} ms\n", p.milliseconds);
}

void PrintPredictedParts(std::ostream& out, const trfe::TrfePrediction& p) {
  const int n = static_cast<int>(p.centres.size());
  out << fmt::format(
      "parts       what the part head names the network's {} centres, and where each part's "
      "centres lie on the predicted X, Y, Z (their mean from the centroid, in radii of the "
      "cloud):\n",
      n);
  for (int part = 0; part < sim::kNumSpacecraftParts; ++part) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (p.centre_part[i] == part) sum += p.centres[i], ++count;
    }
    if (count == 0) continue;
    const Eigen::Vector3d at =
        p.R_cloud_trf.transpose() * (sum / count - p.centroid) / std::max(p.scale, 1e-12);
    out << fmt::format("  {:<14} {:4d} centres ({:5.1f}%)  X {:+.2f}  Y {:+.2f}  Z {:+.2f}\n",
                       sim::SpacecraftPartName(static_cast<sim::SpacecraftPart>(part)), count,
                       100.0 * count / n, at.x(), at.y(), at.z());
  }
}

io::Mesh CentresByPart(const trfe::TrfePrediction& p) {
  // One colour per sim::SpacecraftPart: body, solar_panel, aperture_door, aperture, aft_end,
  // payload, antenna.
  static const int kColours[sim::kNumSpacecraftParts][3] = {
      {170, 170, 170}, {40, 80, 220},  {230, 30, 30}, {250, 160, 20},
      {40, 170, 60},   {200, 50, 200}, {30, 200, 220}};
  io::Mesh mesh;
  const int n = static_cast<int>(p.centres.size());
  mesh.vertices.resize(n, 3);
  mesh.colors.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    mesh.vertices.row(i) = p.centres[i].transpose();
    const int part = std::clamp(p.centre_part[i], 0, sim::kNumSpacecraftParts - 1);
    for (int c = 0; c < 3; ++c) mesh.colors(i, c) = static_cast<std::uint8_t>(kColours[part][c]);
  }
  return mesh;
}

trfe::CloudMatrix6f ReadCloudWithNormals(const std::filesystem::path& path) {
  const io::Mesh mesh = io::ReadMesh(path);
  if (!mesh.IsPointCloud()) {
    // A mesh: sample its outward, visible surface as the training clouds are sampled.
    sim::SpacecraftModel model;
    model.name = path.filename().string();
    model.mesh = mesh;
    model.mesh.colors.resize(0, 3);
    model.materials = {sim::Material::Of(sim::SurfaceKind::kPlain)};
    model.triangle_material.assign(mesh.NumTriangles(), 0);
    model.symmetries = {SE3()};
    const sim::TrfeShape shape =
        sim::MakeTrfeShape(model, sim::ShapeCategory::kNoSymmetry, sim::TrfeShapeOptions{});
    trfe::CloudMatrix6f cloud(shape.samples.size(), 6);
    cloud.leftCols<3>() = shape.samples.points.cast<float>();
    cloud.rightCols<3>() = shape.samples.normals.cast<float>();
    return cloud;
  }
  if (!mesh.HasNormals()) {
    throw std::runtime_error(path.string() +
                             ": a point cloud without normals; TRFE-Net needs vertex properties "
                             "nx ny nz (or give a mesh with faces)");
  }
  trfe::CloudMatrix6f cloud(mesh.NumVertices(), 6);
  cloud.leftCols<3>() = mesh.vertices.cast<float>();
  cloud.rightCols<3>() = mesh.normals.cast<float>();
  return cloud;
}

}  // namespace ncslam::apps
