#include "ncslam/sim/trfe_dataset.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "ncslam/io/ply_writer.h"
#include "ncslam/sim/procedural_spacecraft.h"

namespace ncslam::sim {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("TrfeCloudOptions: " + what);
}

bool InRange(double value, double lo, double hi) { return value >= lo && value <= hi; }

// The augmentations of step 5 (see the header), in the body frame.
void Deform(const TrfeShape& shape, const TrfeCloudOptions& options,
            const std::vector<Eigen::Vector3d>& viewpoints, std::mt19937_64& rng,
            TrfeSamples* samples) {
  if (options.articulation.enabled) {
    const Eigen::Vector2d angles = DrawPanelAngles(shape.symmetries, options.articulation, rng);
    ArticulatePanels(shape.panel_centroids, angles, samples);
  }
  if (options.scaling.enabled) {
    ScaleAnisotropic(DrawScaleFactors(shape.symmetries, options.scaling, rng), samples);
  }
  if (options.sensor.enabled && TrfeUniform(rng) < options.sensor.probability) {
    SenseSamples(viewpoints, options.sensor, shape.radius, rng, samples);
  }
  if (options.jitter.enabled) Jitter(options.jitter, shape.radius, rng, samples);
  if (options.translation.enabled) {
    const double max = options.translation.max_offset * shape.radius;
    const Eigen::Vector3d t(TrfeUniform(rng, -max, max), TrfeUniform(rng, -max, max),
                            TrfeUniform(rng, -max, max));
    samples->points.rowwise() += t.transpose();
  }
}

// [first, end) of a split's shape seeds.
std::pair<unsigned, unsigned> SplitRange(TrfeSplit split) {
  if (split == TrfeSplit::kValidation) return {500000, 900000};
  if (split == TrfeSplit::kTest) return {900000, 1000000};
  return {1, 500000};
}

}  // namespace

std::vector<unsigned> TrfeSplitSeeds(TrfeSplit split, int count) {
  const auto [first, end] = SplitRange(split);
  if (count < 0 || static_cast<unsigned>(count) > end - first) {
    throw std::invalid_argument("TrfeSplitSeeds: the " + TrfeSplitName(split) +
                                " split holds 0 .. " + std::to_string(end - first) +
                                " shapes, not " + std::to_string(count));
  }
  std::vector<unsigned> seeds(count);
  for (int k = 0; k < count; ++k) seeds[k] = first + static_cast<unsigned>(k);
  return seeds;
}

void TrfeShapeSelection::Validate() const {
  if (!(telescope_share <= 1.0)) {
    throw std::invalid_argument("the telescope share must be at most 1, not " +
                                std::to_string(telescope_share));
  }
  if (!excluded_families.empty() && !only_families.empty()) {
    throw std::invalid_argument("families can be excluded or selected, not both");
  }
  const std::vector<std::string> known = RandomSpacecraftFamilies();
  for (const auto* list : {&excluded_families, &only_families}) {
    for (const std::string& family : *list) {
      if (std::find(known.begin(), known.end(), family) == known.end()) {
        std::string names;
        for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
        throw std::invalid_argument("unknown shape family '" + family +
                                    "' (the families: " + names + ")");
      }
    }
  }
}

std::vector<unsigned> TrfeSplitSeeds(TrfeSplit split, int count, ShapeCategory category,
                                     const TrfeShapeSelection& selection) {
  selection.Validate();
  std::vector<unsigned> seeds = TrfeSplitSeeds(split, count);
  if (selection.Default()) return seeds;
  const auto listed = [](const std::vector<std::string>& list, const std::string& family) {
    return std::find(list.begin(), list.end(), family) != list.end();
  };
  std::vector<std::string> families;  // those of the category that may be taken
  for (const std::string& family : RandomSpacecraftFamilies(category)) {
    const bool excluded =
        listed(selection.excluded_families, family) ||
        (!selection.only_families.empty() && !listed(selection.only_families, family));
    if (!excluded) families.push_back(family);
  }
  if (families.empty()) {
    if (!selection.only_families.empty()) return {};
    throw std::invalid_argument("every shape family of " + ShapeCategoryName(category) +
                                " is excluded");
  }
  const bool filter = families.size() < RandomSpacecraftFamilies(category).size();
  const bool share = category == ShapeCategory::kNoSymmetry && selection.telescope_share >= 0.0;
  const int telescopes =
      share ? static_cast<int>(std::lround(selection.telescope_share * count)) : 0;
  const bool telescopes_allowed = listed(families, "telescope");
  const bool others_allowed = families.size() > (telescopes_allowed ? 1u : 0u);
  if (share &&
      ((telescopes > 0 && !telescopes_allowed) || (telescopes < count && !others_allowed))) {
    throw std::invalid_argument(
        "a telescope share of " + std::to_string(selection.telescope_share) +
        " needs telescopes and other nosym shapes that the families leave in");
  }
  const auto [first, end] = SplitRange(split);
  seeds.clear();
  int picked_telescopes = 0, picked_others = 0;
  for (unsigned seed = first; seed < end && picked_telescopes + picked_others < count; ++seed) {
    const bool telescope = IsRandomTelescope(category, seed);
    // The quota first, then the family: a telescope's is known from its seed, another's needs
    // its model.
    if (share &&
        (telescope ? picked_telescopes >= telescopes : picked_others >= count - telescopes)) {
      continue;
    }
    if (filter &&
        !(telescope
              ? telescopes_allowed
              : others_allowed && listed(families, MakeRandomSpacecraft(category, seed).family))) {
      continue;
    }
    ++(share && telescope ? picked_telescopes : picked_others);
    seeds.push_back(seed);
  }
  if (static_cast<int>(seeds.size()) < count) {
    throw std::invalid_argument("TrfeSplitSeeds: the " + TrfeSplitName(split) + " split has " +
                                std::to_string(seeds.size()) + " " + ShapeCategoryName(category) +
                                " shapes of the selection, not " + std::to_string(count));
  }
  return seeds;
}

std::string TrfeSplitName(TrfeSplit split) {
  switch (split) {
    case TrfeSplit::kTrain:
      return "train";
    case TrfeSplit::kValidation:
      return "validation";
    case TrfeSplit::kTest:
      return "test";
  }
  return "unknown";
}

void TrfeCloudOptions::Validate() const {
  Require(num_points >= 1, "num_points must be positive");
  const TrfeVisibilityOptions& v = visibility;
  Require(v.min_views >= 1 && v.max_views >= v.min_views,
          "visibility needs 1 <= min_views <= max_views");
  Require(InRange(v.cone_half_angle_deg, 0.0, 180.0), "cone_half_angle_deg must be in [0, 180]");
  Require(v.min_distance > 1.0 && v.max_distance >= v.min_distance && std::isfinite(v.max_distance),
          "visibility needs 1 < min_distance <= max_distance (model radii)");
  Require(InRange(v.min_facing_cosine, -1.0, 0.999), "min_facing_cosine must be in [-1, 0.999]");
  Require(InRange(v.ray_offset, 0.0, 0.1), "visibility ray_offset must be in [0, 0.1]");
  Require(crop.min_crops >= 0 && crop.max_crops >= crop.min_crops,
          "crop needs 0 <= min_crops <= max_crops");
  Require(crop.min_size >= 0.0 && crop.max_size >= crop.min_size && std::isfinite(crop.max_size),
          "crop needs 0 <= min_size <= max_size");
  Require(InRange(crop.ball_probability, 0.0, 1.0), "crop ball_probability must be in [0, 1]");
  Require(InRange(crop.side_share, 0.0, 1.0), "crop side_share must be in [0, 1]");
  Require(crop.min_side >= 0.0 && crop.max_side >= crop.min_side && crop.max_side <= 1.0,
          "crop needs 0 <= min_side <= max_side <= 1");
  Require(InRange(dropout.max_fraction, 0.0, 0.99), "dropout max_fraction must be in [0, 0.99]");
  Require(InRange(articulation.max_angle_deg, 0.0, 180.0),
          "articulation max_angle_deg must be in [0, 180]");
  Require(InRange(articulation.same_angle_share, 0.0, 1.0),
          "articulation same_angle_share must be in [0, 1]");
  Require(scaling.min_factor > 0.0 && scaling.max_factor >= scaling.min_factor &&
              std::isfinite(scaling.max_factor),
          "scaling needs 0 < min_factor <= max_factor");
  Require(jitter.sigma >= 0.0 && std::isfinite(jitter.sigma) && jitter.clip > 0.0 &&
              InRange(jitter.normal_sigma_deg, 0.0, 90.0),
          "jitter needs sigma >= 0, clip > 0 and normal_sigma_deg in [0, 90]");
  sensor.Validate();
  Require(translation.max_offset >= 0.0 && std::isfinite(translation.max_offset),
          "translation max_offset must be >= 0");
}

TrfeCloud MakeTrfeCloud(const TrfeShape& shape, const TrfeCloudOptions& options,
                        std::uint64_t seed) {
  options.Validate();
  if (shape.samples.size() == 0 || !shape.scene) {
    throw std::invalid_argument("MakeTrfeCloud: shape '" + shape.name + "' has no samples");
  }
  std::mt19937_64 rng(seed);
  const bool augment = options.augment;
  // Steps 1-3: viewpoints, crops, the number of distinct samples.
  std::vector<Eigen::Vector3d> viewpoints;
  if (options.visibility.enabled)
    viewpoints = DrawViewpoints(options.visibility, shape.radius, rng);
  std::vector<TrfeCrop> crops;
  if (augment && options.crop.enabled) crops = DrawCrops(shape, options.crop, rng);
  int distinct = options.num_points;
  if (augment && options.dropout.enabled) {
    const double fraction = TrfeUniform(rng, 0.0, options.dropout.max_fraction);
    distinct = std::max(1, static_cast<int>(std::lround((1.0 - fraction) * distinct)));
  }
  // Step 4. Should the crops (then the viewpoints) leave nothing, they are given up.
  std::vector<int> rows =
      SelectSamples(shape, viewpoints, options.visibility, crops, distinct, rng);
  if (rows.empty()) rows = SelectSamples(shape, viewpoints, options.visibility, {}, distinct, rng);
  if (rows.empty()) rows = SelectSamples(shape, {}, options.visibility, {}, distinct, rng);
  const int num_kept = static_cast<int>(rows.size());
  while (static_cast<int>(rows.size()) < options.num_points) {
    rows.push_back(rows[TrfeUniformInt(rng, 0, num_kept - 1)]);
  }
  for (int k = options.num_points - 1; k > 0; --k) {
    std::swap(rows[k], rows[TrfeUniformInt(rng, 0, k)]);
  }
  TrfeSamples samples = shape.samples.Rows(rows);
  // Steps 5-6.
  if (augment) Deform(shape, options, viewpoints, rng, &samples);
  TrfeCloud cloud;
  cloud.category = shape.category;
  cloud.symmetries = shape.symmetries;
  cloud.shape_name = shape.name;
  cloud.shape_radius = shape.radius;
  cloud.part = samples.part;
  cloud.R_cloud_trf = TrfeUniformRotation(rng);
  const io::PointMatrix rotated = samples.points * cloud.R_cloud_trf.transpose();
  cloud.centroid = rotated.colwise().mean().transpose();
  const io::PointMatrix centred = rotated.rowwise() - cloud.centroid.transpose();
  const double max_radius = centred.rowwise().norm().maxCoeff();
  cloud.scale = max_radius > 0.0 ? max_radius : 1.0;
  cloud.points_normals.resize(options.num_points, 6);
  cloud.points_normals.leftCols<3>() = (centred / cloud.scale).cast<float>();
  cloud.points_normals.rightCols<3>() =
      (samples.normals * cloud.R_cloud_trf.transpose()).cast<float>();
  return cloud;
}

void WriteTrfeCloudPly(const std::filesystem::path& path, const TrfeCloud& cloud) {
  const int n = static_cast<int>(cloud.points_normals.rows()), per_axis = kTrfeCloudPlyAxisPoints;
  io::Mesh mesh;
  mesh.vertices.resize(n + 3 * per_axis, 3);
  mesh.normals.resize(n + 3 * per_axis, 3);
  mesh.colors.resize(n + 3 * per_axis, 3);
  mesh.vertices.topRows(n) = cloud.points_normals.leftCols<3>().cast<double>();
  mesh.normals.topRows(n) = cloud.points_normals.rightCols<3>().cast<double>();
  mesh.colors.topRows(n).setConstant(kTrfeCloudPlyGrey);
  const Eigen::Vector3d origin = -cloud.centroid / cloud.scale;  // the TRF origin
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d direction = cloud.R_cloud_trf.col(axis);
    for (int k = 0; k < per_axis; ++k) {
      const int row = n + axis * per_axis + k;
      mesh.vertices.row(row) = origin + 1.2 * (k + 1.0) / per_axis * direction;
      mesh.normals.row(row) = direction;
      mesh.colors.row(row).setZero();
      mesh.colors(row, axis) = 255;
    }
  }
  io::WritePly(path, mesh);
}

}  // namespace ncslam::sim
