#include "ncslam/sim/trfe_dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "ncslam/eval/nearest_neighbour_index.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/sim/procedural_spacecraft.h"

namespace ncslam::sim {
namespace {

// The cloud's points and normals mapped back to the body frame.
void MapBack(const TrfeCloud& cloud, io::PointMatrix* points, io::PointMatrix* normals) {
  const Eigen::MatrixXd pn = cloud.points_normals.cast<double>();
  *points = ((cloud.scale * pn.leftCols(3)).rowwise() + cloud.centroid.transpose()) *
            cloud.R_cloud_trf;  // rows: p^T R = (R^T p)^T
  *normals = pn.rightCols(3) * cloud.R_cloud_trf;
}

class TrfeCloudOfShape : public ::testing::TestWithParam<std::pair<std::string, ShapeCategory>> {};

TEST_P(TrfeCloudOfShape, ExactlyNumPointsNormalisedWithUnitNormals) {
  const TrfeShape shape =
      MakeTrfeShape(MakeProceduralModel(GetParam().first), GetParam().second, {});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const TrfeCloud cloud = MakeTrfeCloud(shape, {}, seed);
    ASSERT_EQ(cloud.points_normals.rows(), 2048);
    ASSERT_TRUE(cloud.points_normals.allFinite());
    const Eigen::MatrixXd pn = cloud.points_normals.cast<double>();
    EXPECT_LT(pn.leftCols(3).colwise().mean().norm(), 1e-5);
    EXPECT_NEAR(pn.leftCols(3).rowwise().norm().maxCoeff(), 1.0, 1e-5);
    EXPECT_LT((pn.rightCols(3).rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-5);
    EXPECT_TRUE((cloud.R_cloud_trf.transpose() * cloud.R_cloud_trf).isIdentity(1e-12));
    EXPECT_NEAR(cloud.R_cloud_trf.determinant(), 1.0, 1e-12);
    EXPECT_GT(cloud.scale, 0.0);
    EXPECT_EQ(cloud.category, GetParam().second);
    EXPECT_EQ(cloud.shape_name, GetParam().first);
    EXPECT_EQ(cloud.symmetries.size(), shape.symmetries.size());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, TrfeCloudOfShape,
    ::testing::Values(std::make_pair("random_nosym_21", ShapeCategory::kNoSymmetry),
                      std::make_pair("random_twofold_22", ShapeCategory::kTwoFold),
                      std::make_pair("random_axial_23", ShapeCategory::kAxial),
                      std::make_pair("hubble", ShapeCategory::kNoSymmetry),
                      std::make_pair("cubesat_3u", ShapeCategory::kTwoFold)));

TEST(TrfeCloud, TheSameSeedGivesTheSameCloud) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 31, {});
  TrfeCloudOptions options;
  options.translation.enabled = true;
  const TrfeCloud a = MakeTrfeCloud(shape, options, 77), b = MakeTrfeCloud(shape, options, 77);
  EXPECT_EQ(a.points_normals, b.points_normals);
  EXPECT_EQ(a.R_cloud_trf, b.R_cloud_trf);
  EXPECT_EQ(a.centroid, b.centroid);
  EXPECT_EQ(a.scale, b.scale);
  const TrfeCloud c = MakeTrfeCloud(shape, options, 78);
  EXPECT_NE(a.points_normals, c.points_normals);
  EXPECT_FALSE(a.R_cloud_trf.isApprox(c.R_cloud_trf, 1e-3));
}

// Without augmentation every point is a surface sample of the shape, with its normal.
TEST(TrfeCloud, WithoutAugmentationItMapsBackOntoTheSurfaceSamples) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kTwoFold, 32, {});
  const eval::NearestNeighbourIndex index(shape.samples.points);
  TrfeCloudOptions options;
  options.augment = false;
  for (std::uint64_t seed : {5u, 6u}) {
    const TrfeCloud cloud = MakeTrfeCloud(shape, options, seed);
    io::PointMatrix points, normals;
    MapBack(cloud, &points, &normals);
    for (int r = 0; r < points.rows(); ++r) {
      double squared;
      const int i = index.Nearest(points.row(r).transpose(), &squared);
      ASSERT_LT(std::sqrt(squared), 1e-5 * shape.radius) << "row " << r;
      ASSERT_GT(normals.row(r).dot(shape.samples.normals.row(i)), 1.0 - 1e-6) << "row " << r;
    }
  }
}

// Each row carries the part of the surface sample it is (the telescope's door among them);
// with the sensor model's outliers on, rows moved off the surface have no part (-1).
TEST(TrfeCloud, EachRowCarriesThePartOfItsSample) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 9, {});  // a telescope
  ASSERT_EQ(static_cast<int>(shape.samples.part.size()), shape.samples.size());
  const eval::NearestNeighbourIndex index(shape.samples.points);
  TrfeCloudOptions options;
  options.augment = false;
  options.visibility.enabled = false;  // every side, the door included
  const TrfeCloud cloud = MakeTrfeCloud(shape, options, 5);
  ASSERT_EQ(static_cast<int>(cloud.part.size()), cloud.points_normals.rows());
  io::PointMatrix points, normals;
  MapBack(cloud, &points, &normals);
  std::set<int> parts;
  for (int r = 0; r < points.rows(); ++r) {
    double squared;
    const int i = index.Nearest(points.row(r).transpose(), &squared);
    ASSERT_EQ(cloud.part[r], shape.samples.part[i]) << "row " << r;
    parts.insert(cloud.part[r]);
  }
  EXPECT_TRUE(parts.count(static_cast<int>(SpacecraftPart::kApertureDoor)));
  EXPECT_TRUE(parts.count(static_cast<int>(SpacecraftPart::kSolarPanel)));
  EXPECT_FALSE(parts.count(-1));

  TrfeCloudOptions noisy;
  noisy.sensor.probability = 1.0;
  noisy.sensor.max_outliers = 0.5;
  int unknown = 0, clouds = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const TrfeCloud c = MakeTrfeCloud(shape, noisy, seed);
    ASSERT_EQ(static_cast<int>(c.part.size()), c.points_normals.rows());
    unknown += static_cast<int>(std::count(c.part.begin(), c.part.end(), -1));
    ++clouds;
  }
  EXPECT_GT(unknown, 0);
  EXPECT_LT(unknown, clouds * 2048 / 2);
}

// Augmented clouds are deformed, but stay close to the shape.
TEST(TrfeCloud, AugmentationDeformsModerately) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 33, {});
  const eval::NearestNeighbourIndex index(shape.samples.points);
  const TrfeCloud cloud = MakeTrfeCloud(shape, {}, 9);
  io::PointMatrix points, normals;
  MapBack(cloud, &points, &normals);
  const double mean = index.MeanDistance(points, 1) / shape.radius;
  EXPECT_GT(mean, 0.002);
  EXPECT_LT(mean, 0.1);
}

// A closed surface sampled evenly has a mean normal of about zero; the views of one approach
// see one side, so their mean normal points towards them.
TEST(TrfeCloud, VisibilityGivesPartialCoverage) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kTwoFold, 34, {});
  TrfeCloudOptions options;
  options.augment = false;
  TrfeCloudOptions everything = options;
  everything.visibility.enabled = false;
  double seen = 0.0, all = 0.0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    seen += MakeTrfeCloud(shape, options, seed)
                .points_normals.rightCols(3)
                .cast<double>()
                .colwise()
                .mean()
                .norm() /
            8;
    all += MakeTrfeCloud(shape, everything, seed)
               .points_normals.rightCols(3)
               .cast<double>()
               .colwise()
               .mean()
               .norm() /
           8;
  }
  EXPECT_GT(seen, 0.25);
  EXPECT_LT(all, 0.08);
}

TEST(TrfeCloud, TooFewSamplesAreResampledWithRepetition) {
  TrfeShapeOptions sparse;
  sparse.num_samples = 300;
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kAxial, 35, sparse);
  TrfeCloudOptions options;
  options.augment = false;
  const TrfeCloud cloud = MakeTrfeCloud(shape, options, 1);
  ASSERT_EQ(cloud.points_normals.rows(), 2048);
  std::set<std::array<float, 3>> distinct;
  for (int r = 0; r < 2048; ++r) {
    distinct.insert(
        {cloud.points_normals(r, 0), cloud.points_normals(r, 1), cloud.points_normals(r, 2)});
  }
  EXPECT_LE(distinct.size(), 300u);
  EXPECT_GT(distinct.size(), 50u);
}

TEST(TrfeCloud, DropoutRepeatsRows) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 36, {});
  TrfeCloudOptions options;
  options.visibility.enabled = false;
  options.crop.enabled = options.jitter.enabled = false;  // jitter would make repeats distinct
  options.dropout.max_fraction = 0.5;
  int repeated = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const TrfeCloud cloud = MakeTrfeCloud(shape, options, seed);
    std::set<std::array<float, 3>> distinct;
    for (int r = 0; r < 2048; ++r) {
      distinct.insert(
          {cloud.points_normals(r, 0), cloud.points_normals(r, 1), cloud.points_normals(r, 2)});
    }
    repeated += 2048 - static_cast<int>(distinct.size());
  }
  EXPECT_GT(repeated, 4 * 2048 * 0.1);  // the mean dropout is 25 %
  EXPECT_LT(repeated, 4 * 2048 * 0.5);
}

TEST(TrfeCloud, BadOptionsAreClearErrors) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 37, {});
  TrfeCloudOptions options;
  options.visibility.min_distance = 0.9;
  try {
    MakeTrfeCloud(shape, options, 0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_distance"), std::string::npos);
  }
  options = {};
  options.num_points = 0;
  EXPECT_THROW(MakeTrfeCloud(shape, options, 0), std::invalid_argument);
  options = {};
  options.scaling.min_factor = 0.0;
  EXPECT_THROW(MakeTrfeCloud(shape, options, 0), std::invalid_argument);
  options = {};
  options.articulation.same_angle_share = 1.5;
  EXPECT_THROW(MakeTrfeCloud(shape, options, 0), std::invalid_argument);
  options = {};
  options.crop.side_share = -0.1;
  EXPECT_THROW(MakeTrfeCloud(shape, options, 0), std::invalid_argument);
  options = {};
  options.crop.min_side = 0.5;  // beyond max_side
  try {
    MakeTrfeCloud(shape, options, 0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_side"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeTrfeCloud(TrfeShape(), {}, 0), std::invalid_argument);
}

TEST(TrfeSplit, SeedRangesAreDisjoint) {
  const std::vector<unsigned> train = TrfeSplitSeeds(TrfeSplit::kTrain, 499999);
  const std::vector<unsigned> validation = TrfeSplitSeeds(TrfeSplit::kValidation, 400000);
  const std::vector<unsigned> test = TrfeSplitSeeds(TrfeSplit::kTest, 100000);
  EXPECT_EQ(train.front(), 1u);
  EXPECT_EQ(validation.front(), 500000u);
  EXPECT_EQ(test.front(), 900000u);
  std::set<unsigned> all(train.begin(), train.end());
  all.insert(validation.begin(), validation.end());
  all.insert(test.begin(), test.end());
  EXPECT_EQ(all.size(), train.size() + validation.size() + test.size());
  EXPECT_EQ(TrfeSplitSeeds(TrfeSplit::kTest, 3), (std::vector<unsigned>{900000, 900001, 900002}));
  EXPECT_TRUE(TrfeSplitSeeds(TrfeSplit::kValidation, 0).empty());
  EXPECT_THROW(TrfeSplitSeeds(TrfeSplit::kTest, 100001), std::invalid_argument);
  EXPECT_THROW(TrfeSplitSeeds(TrfeSplit::kTrain, -1), std::invalid_argument);
  EXPECT_EQ(TrfeSplitName(TrfeSplit::kValidation), "validation");
}

TrfeShapeSelection TelescopeShare(double share) {
  TrfeShapeSelection selection;
  selection.telescope_share = share;
  return selection;
}

TEST(TrfeSplit, TelescopeShareSetsTheTelescopesAmongTheNoSymmetryShapes) {
  const auto telescopes = [](const std::vector<unsigned>& seeds) {
    return std::count_if(seeds.begin(), seeds.end(), [](unsigned seed) {
      return IsRandomTelescope(ShapeCategory::kNoSymmetry, seed);
    });
  };
  // The generator's own mix: one in three.
  EXPECT_EQ(telescopes(TrfeSplitSeeds(TrfeSplit::kTrain, 300)), 100);
  const std::vector<unsigned> half =
      TrfeSplitSeeds(TrfeSplit::kTrain, 300, ShapeCategory::kNoSymmetry, TelescopeShare(0.5));
  ASSERT_EQ(half.size(), 300u);
  EXPECT_EQ(telescopes(half), 150);
  EXPECT_TRUE(std::is_sorted(half.begin(), half.end()));
  EXPECT_EQ(std::set<unsigned>(half.begin(), half.end()).size(), 300u);
  for (unsigned seed : half) EXPECT_LT(seed, 500000u);  // inside the training range
  EXPECT_EQ(telescopes(TrfeSplitSeeds(TrfeSplit::kTest, 40, ShapeCategory::kNoSymmetry,
                                      TelescopeShare(1.0))),
            40);
  EXPECT_EQ(telescopes(TrfeSplitSeeds(TrfeSplit::kTest, 40, ShapeCategory::kNoSymmetry,
                                      TelescopeShare(0.0))),
            0);
  EXPECT_EQ(
      TrfeSplitSeeds(TrfeSplit::kValidation, 2, ShapeCategory::kNoSymmetry, TelescopeShare(1.0)),
      (std::vector<unsigned>{500001, 500004}));  // 500001 = 3 x 166667
  // Other categories and the default selection keep the plain seeds.
  EXPECT_EQ(TrfeSplitSeeds(TrfeSplit::kTrain, 30, ShapeCategory::kAxial, TelescopeShare(0.5)),
            TrfeSplitSeeds(TrfeSplit::kTrain, 30));
  EXPECT_EQ(TrfeSplitSeeds(TrfeSplit::kTrain, 30, ShapeCategory::kNoSymmetry, {}),
            TrfeSplitSeeds(TrfeSplit::kTrain, 30));
  EXPECT_THROW(
      TrfeSplitSeeds(TrfeSplit::kTrain, 30, ShapeCategory::kNoSymmetry, TelescopeShare(1.5)),
      std::invalid_argument);
  EXPECT_THROW(
      TrfeSplitSeeds(TrfeSplit::kTest, 50000, ShapeCategory::kNoSymmetry, TelescopeShare(1.0)),
      std::invalid_argument);  // 33334 telescopes in the test range
  EXPECT_FALSE(IsRandomTelescope(ShapeCategory::kTwoFold, 3));
}

TEST(TrfeSplit, FamiliesCanBeHeldOutAndSelected) {
  const auto families = [](ShapeCategory category, const std::vector<unsigned>& seeds) {
    std::set<std::string> found;
    for (unsigned seed : seeds) found.insert(MakeRandomSpacecraft(category, seed).family);
    return found;
  };
  // Every family of a category shows up in its first 60 test shapes, and only those.
  for (ShapeCategory category : AllShapeCategories()) {
    const std::vector<std::string> listed = RandomSpacecraftFamilies(category);
    EXPECT_EQ(families(category, TrfeSplitSeeds(TrfeSplit::kTest, 60)),
              std::set<std::string>(listed.begin(), listed.end()))
        << ShapeCategoryName(category);
  }
  TrfeShapeSelection without_hex;
  without_hex.excluded_families = {"hex_bus"};
  for (ShapeCategory category : {ShapeCategory::kNoSymmetry, ShapeCategory::kTwoFold}) {
    const std::vector<unsigned> seeds =
        TrfeSplitSeeds(TrfeSplit::kTrain, 40, category, without_hex);
    ASSERT_EQ(seeds.size(), 40u);
    EXPECT_EQ(families(category, seeds).count("hex_bus"), 0u);
  }
  // The axial shapes have no hex_bus: unchanged.
  EXPECT_EQ(TrfeSplitSeeds(TrfeSplit::kTrain, 20, ShapeCategory::kAxial, without_hex),
            TrfeSplitSeeds(TrfeSplit::kTrain, 20));
  TrfeShapeSelection only_hex;
  only_hex.only_families = {"hex_bus"};
  const std::vector<unsigned> hex =
      TrfeSplitSeeds(TrfeSplit::kTest, 10, ShapeCategory::kTwoFold, only_hex);
  ASSERT_EQ(hex.size(), 10u);
  EXPECT_EQ(families(ShapeCategory::kTwoFold, hex), std::set<std::string>{"hex_bus"});
  EXPECT_TRUE(TrfeSplitSeeds(TrfeSplit::kTest, 10, ShapeCategory::kSquare, only_hex).empty());
  // Held out and shared with the telescopes' share.
  TrfeShapeSelection mixed = without_hex;
  mixed.telescope_share = 0.5;
  const std::vector<unsigned> seeds =
      TrfeSplitSeeds(TrfeSplit::kTrain, 20, ShapeCategory::kNoSymmetry, mixed);
  EXPECT_EQ(families(ShapeCategory::kNoSymmetry, seeds),
            (std::set<std::string>{"box_bus", "telescope"}));
  // Errors.
  TrfeShapeSelection bad;
  bad.excluded_families = {"dish"};
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad.excluded_families = {"cylinder"};
  EXPECT_THROW(TrfeSplitSeeds(TrfeSplit::kTrain, 5, ShapeCategory::kAxial, bad),
               std::invalid_argument);  // the category's only family
  bad.only_families = {"hex_bus"};
  EXPECT_THROW(bad.Validate(), std::invalid_argument);  // both lists
  TrfeShapeSelection no_telescopes;
  no_telescopes.excluded_families = {"telescope"};
  no_telescopes.telescope_share = 0.5;
  EXPECT_THROW(TrfeSplitSeeds(TrfeSplit::kTrain, 5, ShapeCategory::kNoSymmetry, no_telescopes),
               std::invalid_argument);
}

TEST(TrfeCloud, WritesAPlyWithTheAxes) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 38, {});
  const TrfeCloud cloud = MakeTrfeCloud(shape, {}, 1);
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "trfe_cloud_test.ply";
  WriteTrfeCloudPly(path, cloud);
  const io::Mesh mesh = io::ReadMesh(path);
  const int per_axis = kTrfeCloudPlyAxisPoints;
  ASSERT_EQ(per_axis, 40);
  ASSERT_EQ(mesh.NumVertices(), 2048 + 3 * per_axis);
  ASSERT_TRUE(mesh.HasColors());
  ASSERT_TRUE(mesh.HasNormals());
  // The cloud's rows come first, with their own normals, all one grey.
  const Eigen::MatrixXd pn = cloud.points_normals.cast<double>();
  EXPECT_LT((mesh.vertices.topRows(2048) - pn.leftCols(3)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((mesh.normals.topRows(2048) - pn.rightCols(3)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE((mesh.colors.topRows(2048).array() == kTrfeCloudPlyGrey).all());
  // The last point of the X axis: 1.2 units from the TRF origin along column 0, pure red, with
  // the axis as its normal.
  const int x_tip = 2048 + per_axis - 1;
  const Eigen::Vector3d tip = -cloud.centroid / cloud.scale + 1.2 * cloud.R_cloud_trf.col(0);
  EXPECT_LT((mesh.vertices.row(x_tip).transpose() - tip).norm(), 1e-5);
  EXPECT_EQ(mesh.colors(x_tip, 0), 255);
  EXPECT_EQ(mesh.colors(x_tip, 1), 0);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < per_axis; ++k) {
      const int row = 2048 + axis * per_axis + k;
      EXPECT_LT((mesh.normals.row(row).transpose() - cloud.R_cloud_trf.col(axis)).norm(), 1e-6);
    }
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ncslam::sim
