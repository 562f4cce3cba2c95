// Training and test clouds for TRFE-Net (docs/ARCHITECTURE.md 1.3): the network sees the merged
// keyframe cloud, 2048 points with normals, in an arbitrary frame, and predicts the body frame's X
// and Y axes in it. A cloud is made from a precomputed TrfeShape (trfe_shape.h) in these steps, all
// in the body frame (TRF) until step 5:
//
//   1. visibility: 2..6 viewpoints in a cone around a random main direction, a few model radii
//      away; a sample is kept when one of them sees it (facing it, segment unoccluded);
//   2. block cropping: the samples inside 0..2 random balls / boxes are removed;
//   3. dropout: only (1 - f) * num_points distinct samples are taken, f uniform in [0, max];
//   4. the kept samples are subsampled uniformly to that count, or resampled with repetition
//      when fewer, up to exactly num_points rows (in random order);
//   5. deformations of the chosen rows: solar-panel articulation, anisotropic scaling along the
//      body axes, the tracker's view of them (pixel density, lidar rows, range and normal noise,
//      outliers: trfe_sensor.h; a share of the clouds), jitter of points and normals,
//      translation (visibility and crops were decided on the rigid model, before them);
//   6. a uniform random rotation R_cloud_trf, then normalisation: the cloud's centroid moved to
//      the origin and its largest radius scaled to 1:
//        p_cloud = (R_cloud_trf * p_trf - centroid) / scale.
//
// With `augment` off, steps 2, 3 and 5 are skipped (test clouds): every point is then a surface
// sample, p_trf = R_cloud_trf^T * (scale * p_cloud + centroid). Steps are drawn from one
// std::mt19937_64 seeded with the cloud's seed: the same shape, options and seed give the same
// cloud. MakeTrfeCloud only reads the shape, so threads may share one.
//
// Data splits go by shape instance, never by rotation: TrfeSplitSeeds gives the shape seeds of
// each split, and every cloud of a shape belongs to the shape's split.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/sim/trfe_augment.h"
#include "ncslam/sim/trfe_sensor.h"
#include "ncslam/sim/trfe_shape.h"

namespace ncslam::sim {

// Shape seeds (MakeTrfeShape(category, seed, ...)) of disjoint ranges, whatever the category:
// kTrain 1 .. 499999, kValidation 500000 .. 899999, kTest 900000 .. 999999; the first `count`
// of the split's range. Throws std::invalid_argument when count is negative or exceeds the range.
enum class TrfeSplit { kTrain, kValidation, kTest };
std::vector<unsigned> TrfeSplitSeeds(TrfeSplit split, int count);
// Which shapes of a split a data set takes (the first of the split's range that pass):
struct TrfeShapeSelection {
  // The share of the `nosym` shapes that are telescopes (IsRandomTelescope), rounded to whole
  // shapes; negative: the generator's own mix (one in three). Why: the telescope's X direction
  // (aperture or aft end) is the decision the network gets wrong most.
  double telescope_share = -1.0;
  // Families (RandomSpacecraftFamilies()) left out, e.g. of the training and validation data...
  std::vector<std::string> excluded_families;
  // ... or the only ones taken (a held-out family's test set); a category with none of them
  // gets no shapes. Empty: every family.
  std::vector<std::string> only_families;

  bool Default() const {
    return telescope_share < 0.0 && excluded_families.empty() && only_families.empty();
  }
  // Throws std::invalid_argument for a share above 1, an unknown family, or both lists set.
  void Validate() const;
};

// The seeds of `category` that `selection` takes from a split, in increasing order: those of
// TrfeSplitSeeds(split, count) for the default selection. Families are read from the models
// (MakeRandomSpacecraft, a few ms each). Throws std::invalid_argument for a bad selection, a
// category whose families are all excluded, or a range with too few shapes that pass.
std::vector<unsigned> TrfeSplitSeeds(TrfeSplit split, int count, ShapeCategory category,
                                     const TrfeShapeSelection& selection);
std::string TrfeSplitName(TrfeSplit split);  // "train", "validation", "test"

struct TrfeDropoutOptions {
  bool enabled = true;
  double max_fraction = 0.3;  // share of the rows that repeat others, uniform in [0, max]
};

struct TrfeTranslationOptions {
  // Off by default: the centring of step 6 removes a translation from the points, so it only
  // shows in TrfeCloud::centroid.
  bool enabled = false;
  double max_offset = 0.1;  // per body axis, uniform in [-max, max] model radii
};

struct TrfeCloudOptions {
  int num_points = 2048;
  TrfeVisibilityOptions visibility;  // not an augmentation: also used when `augment` is off
  bool augment = true;               // master switch of everything below
  TrfeCropOptions crop;
  TrfeDropoutOptions dropout;
  TrfeArticulationOptions articulation;
  TrfeScalingOptions scaling;
  TrfeSensorOptions sensor;  // the tracker's view (trfe_sensor.h), after the deformations
  TrfeJitterOptions jitter;
  TrfeTranslationOptions translation;

  // Throws std::invalid_argument naming the first bad value.
  void Validate() const;
};

using TrfePointsNormals = Eigen::Matrix<float, Eigen::Dynamic, 6, Eigen::RowMajor>;

struct TrfeCloud {
  TrfePointsNormals points_normals;  // num_points rows: x y z nx ny nz, normalised cloud frame
  ShapeCategory category = ShapeCategory::kNoSymmetry;
  // The label: the body axes in the cloud frame, column 0 = X, column 1 = Y (column 2 = Z).
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();
  std::vector<SE3>
      symmetries;  // T_trf_trfsym of the shape: every R_cloud_trf * S is a right answer
  std::string shape_name;
  double scale = 1.0;                                  // metres per normalised unit
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // subtracted, rotated frame, metres
  double shape_radius = 0.0;  // TrfeShape::radius (before any scaling augmentation), metres
  // The SpacecraftPart of each row (TrfeSamples::part; -1 unknown), or empty (clouds that do
  // not come from surface samples, e.g. rendered ones).
  std::vector<std::int8_t> part;
};

// Throws std::invalid_argument for bad options (see Validate) or a shape without samples.
TrfeCloud MakeTrfeCloud(const TrfeShape& shape, const TrfeCloudOptions& options,
                        std::uint64_t seed);

// Writes the cloud as a PLY point cloud for a person to look at (MeshLab, CloudCompare): its
// num_points rows first, in the cloud frame, with their normals (nx ny nz) and a uniform light
// grey (kTrfeCloudPlyGrey; the viewer shades them by their normals), then the body axes drawn
// from the TRF origin as rows of kTrfeCloudPlyAxisPoints points each, X red, Y green, Z blue,
// 1.2 units long, whose normal is their axis direction (a column of R_cloud_trf). Throws
// std::runtime_error naming the file when it cannot be written.
constexpr int kTrfeCloudPlyAxisPoints = 40;
constexpr std::uint8_t kTrfeCloudPlyGrey = 190;
void WriteTrfeCloudPly(const std::filesystem::path& path, const TrfeCloud& cloud);

}  // namespace ncslam::sim
