#include "ncslam/sim/trfe_shape.h"

#include <gtest/gtest.h>

#include "ncslam/sim/mesh_builder.h"
#include "tests/sim/sim_test_util.h"

namespace ncslam::sim {
namespace {

// A 2 m cube with a 1 m cube sunk halfway into its top face.
SpacecraftModel CubeWithSunkenCube() {
  MeshBuilder b;
  const int white = b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint));
  b.AddBox(SE3(), Eigen::Vector3d(2, 2, 2), white);
  b.AddBox(SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1)), Eigen::Vector3d(1, 1, 1),
           white);
  return b.Build("cubes", {SE3()});
}

TEST(TrfeShape, SamplesLieOnTheSurfaceWithUnitOutwardNormals) {
  MeshBuilder b;
  b.AddBox(SE3(), Eigen::Vector3d(1.0, 2.0, 3.0), b.AddMaterial(Material::Of(SurfaceKind::kBlack)));
  const TrfeShape shape = MakeTrfeShape(b.Build("box", {SE3()}), ShapeCategory::kTwoFold, {});
  ASSERT_EQ(shape.samples.size(), 8192);  // nothing of a box is hidden
  EXPECT_EQ(shape.num_hidden, 0);
  EXPECT_EQ(shape.name, "box");
  EXPECT_EQ(shape.category, ShapeCategory::kTwoFold);
  EXPECT_NEAR(shape.radius, 0.5 * std::sqrt(14.0), 1e-12);
  const Eigen::Vector3d half(0.5, 1.0, 1.5);
  for (int i = 0; i < shape.samples.size(); ++i) {
    const Eigen::Vector3d p = shape.samples.points.row(i), n = shape.samples.normals.row(i);
    ASSERT_NEAR(n.norm(), 1.0, 1e-12);
    // On the face the normal names, inside its bounds: outward.
    int axis;
    n.cwiseAbs().maxCoeff(&axis);
    ASSERT_NEAR(p[axis], n[axis] * half[axis], 1e-9) << "sample " << i;
    ASSERT_TRUE((p.cwiseAbs().array() <= half.array() + 1e-9).all());
    ASSERT_EQ(shape.samples.wing[i], 0);
  }
  // Area-uniform: each face gets its share of the 22 m^2.
  const double x_faces = (shape.samples.normals.col(0).array().abs() > 0.5).count();
  EXPECT_NEAR(x_faces / 8192.0, 12.0 / 22.0, 2.0 / 8192.0);
}

TEST(TrfeShape, HiddenSamplesAreDropped) {
  TrfeShapeOptions keep_all;
  keep_all.remove_hidden = false;
  const TrfeShape all = MakeTrfeShape(CubeWithSunkenCube(), ShapeCategory::kNoSymmetry, keep_all);
  const TrfeShape shape = MakeTrfeShape(CubeWithSunkenCube(), ShapeCategory::kNoSymmetry, {});
  // Hidden: the small cube's lower half and the big top face under it, 4 of 30 m^2.
  auto hidden = [&](const TrfeShape& s, int i) {
    // Back to the builder's frame: the surface centroid sits above the big cube's centre.
    const Eigen::Vector3d p = s.samples.points.row(i).transpose() + Eigen::Vector3d(0, 0, 0.2);
    const bool inside_big = (p.cwiseAbs().array() < 1.0 - 1e-6).all();
    const bool under_small =
        std::abs(p.z() - 1.0) < 1e-6 && p.head<2>().cwiseAbs().maxCoeff() < 0.5;
    return inside_big || under_small;
  };
  int hidden_in_all = 0;
  for (int i = 0; i < all.samples.size(); ++i) hidden_in_all += hidden(all, i);
  EXPECT_NEAR(hidden_in_all / 8192.0, 4.0 / 30.0, 0.005);
  for (int i = 0; i < shape.samples.size(); ++i) ASSERT_FALSE(hidden(shape, i)) << "sample " << i;
  EXPECT_EQ(shape.num_hidden, hidden_in_all);
  EXPECT_EQ(shape.samples.size() + shape.num_hidden, 8192);
}

TEST(TrfeShape, BackFacesAreSampledOnlyWhereAnOpenSurfaceShowsThem) {
  TrfeShapeOptions back;
  back.back_faces = true;
  // A closed model: its back sides face its inside, nothing is added or changed.
  const TrfeShape closed = MakeTrfeShape(CubeWithSunkenCube(), ShapeCategory::kNoSymmetry, back);
  const TrfeShape closed_plain =
      MakeTrfeShape(CubeWithSunkenCube(), ShapeCategory::kNoSymmetry, {});
  EXPECT_EQ(closed.num_back_faces, 0);
  EXPECT_EQ(closed.samples.points, closed_plain.samples.points);
  EXPECT_EQ(closed.samples.normals, closed_plain.samples.normals);

  // An open tube along X (radius 1, 12 long, no caps): its inside is seen through both ends.
  MeshBuilder b;
  b.AddCylinder(SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-6, 0, 0)), 1.0, 12.0, 48,
                b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint)), false, false);
  const SpacecraftModel tube_model = b.Build("tube", {SE3()});
  const TrfeShape tube = MakeTrfeShape(tube_model, ShapeCategory::kAxial, back);
  const TrfeShape plain = MakeTrfeShape(tube_model, ShapeCategory::kAxial, {});
  ASSERT_EQ(plain.samples.size(), 8192);
  ASSERT_EQ(tube.samples.size(), 8192 + tube.num_back_faces);
  int inside_ends = 0, inside_middle = 0, ends = 0, middle = 0, outward = 0;
  for (int i = 0; i < tube.samples.size(); ++i) {
    const Eigen::Vector3d p = tube.samples.points.row(i), n = tube.samples.normals.row(i);
    const Eigen::Vector3d radial(0.0, p.y(), p.z());
    ASSERT_NEAR(radial.norm(), 1.0, 0.01) << "on the wall, row " << i;
    ASSERT_NEAR(std::abs(n.dot(radial.normalized())), 1.0, 0.01) << "radial normal, row " << i;
    const bool inside = n.dot(radial) < 0.0;
    if (!inside) {
      // The outward rows are those of the one-sided sampling, in its order.
      ASSERT_LT(outward, plain.samples.size());
      ASSERT_EQ(p.transpose(), plain.samples.points.row(outward)) << "row " << i;
      ++outward;
    }
    const bool end = std::abs(p.x()) > 5.5;
    const bool mid = std::abs(p.x()) < 1.0;
    ends += end && !inside;
    middle += mid && !inside;
    inside_ends += end && inside;
    inside_middle += mid && inside;
  }
  EXPECT_EQ(outward, 8192);
  // Near the open ends nearly every inside sample sees out; in the middle fewer do (each end
  // spans a smaller solid angle there), and some are dropped.
  EXPECT_GT(inside_ends, 0.95 * ends);
  EXPECT_LT(inside_middle, 0.95 * middle);
  EXPECT_GT(inside_middle, 0.2 * middle);

  // A two-faced sheet (a dish: each triangle has its reversed twin): its back sides are the
  // twins, already sampled as front faces, so none is added.
  MeshBuilder d;
  d.AddDish(SE3(), 1.0, 0.3, 24, 3, d.AddMaterial(Material::Of(SurfaceKind::kWhitePaint)));
  EXPECT_EQ(MakeTrfeShape(d.Build("dish", {SE3()}), ShapeCategory::kAxial, back).num_back_faces, 0);
}

TEST(TrfeShape, WingsAreTheDeployedSolarPanelsOnly) {
  // Body-mounted cells are no wing.
  const TrfeShape cubesat = MakeTrfeShape(MakeCubeSat({3, false}), ShapeCategory::kTwoFold, {});
  for (std::int8_t w : cubesat.samples.wing) ASSERT_EQ(w, 0);
  for (const std::string name : {"cubesat_3u_panels", "hubble", "random_nosym_7"}) {
    const TrfeShape shape =
        MakeTrfeShape(MakeProceduralModel(name), ShapeCategory::kNoSymmetry, {});
    int count[2] = {0, 0};
    for (int i = 0; i < shape.samples.size(); ++i) {
      const std::int8_t w = shape.samples.wing[i];
      if (w == 0) continue;
      ++count[w > 0 ? 0 : 1];
      ASSERT_GT(w * shape.samples.points(i, 1), 0.0) << name << " sample " << i;
    }
    EXPECT_GT(count[0], 100) << name;
    EXPECT_GT(shape.panel_centroids[0].y(), 0.0) << name;
    if (name != "random_nosym_7") {
      EXPECT_GT(count[1], 100) << name;
      EXPECT_LT(shape.panel_centroids[1].y(), 0.0) << name;
    }
  }
  // Gaofen has its one wing along +Y.
  const TrfeShape gaofen = MakeTrfeShape(MakeGaofenLike(), ShapeCategory::kNoSymmetry, {});
  int minus = 0, plus = 0;
  for (std::int8_t w : gaofen.samples.wing) {
    plus += w > 0;
    minus += w < 0;
  }
  EXPECT_GT(plus, 1000);
  EXPECT_EQ(minus, 0);
  EXPECT_TRUE(gaofen.panel_centroids[1].isZero());
}

TEST(TrfeShape, RandomShapesAreDeterministicAndCarryTheirSymmetries) {
  const TrfeShape a = MakeTrfeShape(ShapeCategory::kAxial, 12, {});
  const TrfeShape b = MakeTrfeShape(ShapeCategory::kAxial, 12, {});
  EXPECT_EQ(a.samples.points, b.samples.points);
  EXPECT_EQ(a.samples.normals, b.samples.normals);
  EXPECT_EQ(a.name, "random_axial_12");
  EXPECT_EQ(a.symmetries.size(), 360u);
  EXPECT_GT(a.num_hidden, 0);  // under the docking ring
  TrfeShapeOptions other;
  other.sampling_seed = 1;
  EXPECT_NE(MakeTrfeShape(ShapeCategory::kAxial, 12, other).samples.points, a.samples.points);
  EXPECT_EQ(MakeTrfeShape(ShapeCategory::kTwoFold, 12, {}).symmetries.size(), 4u);
}

TEST(TrfeShape, BadInputsAreClearErrors) {
  TrfeShapeOptions options;
  options.num_samples = 0;
  EXPECT_THROW(MakeTrfeShape(ShapeCategory::kNoSymmetry, 1, options), std::invalid_argument);
  options = {};
  options.hidden_test_rays = 0;
  EXPECT_THROW(MakeTrfeShape(ShapeCategory::kNoSymmetry, 1, options), std::invalid_argument);
  io::Mesh flat;  // one degenerate triangle: no area to sample
  flat.vertices.resize(3, 3);
  flat.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  flat.triangles.resize(1, 3);
  flat.triangles << 0, 1, 2;
  EXPECT_THROW(MakeTrfeShape(test::MakeModel(flat), ShapeCategory::kNoSymmetry, {}),
               std::invalid_argument);
}

TEST(TrfeSamples, RowsGathersWithRepetition) {
  const TrfeShape shape = MakeTrfeShape(MakeCubeSat({3, true}), ShapeCategory::kTwoFold, {});
  const TrfeSamples rows = shape.samples.Rows({5, 5, 0});
  ASSERT_EQ(rows.size(), 3);
  EXPECT_EQ(rows.points.row(0), shape.samples.points.row(5));
  EXPECT_EQ(rows.points.row(1), shape.samples.points.row(5));
  EXPECT_EQ(rows.normals.row(2), shape.samples.normals.row(0));
  EXPECT_EQ(rows.wing[2], shape.samples.wing[0]);
  EXPECT_EQ(rows.part[1], shape.samples.part[5]);
}

TEST(TrfeShape, SamplesCarryTheirTrianglesPart) {
  // The deployed panels' samples are the solar-panel part; the door's lie at the aperture end.
  const TrfeShape hubble = MakeTrfeShape(MakeHubbleLike(), ShapeCategory::kNoSymmetry, {});
  ASSERT_EQ(static_cast<int>(hubble.samples.part.size()), hubble.samples.size());
  int door = 0;
  for (int i = 0; i < hubble.samples.size(); ++i) {
    const std::int8_t part = hubble.samples.part[i];
    ASSERT_EQ(hubble.samples.wing[i] != 0,
              part == static_cast<std::int8_t>(SpacecraftPart::kSolarPanel))
        << "sample " << i;
    if (part != static_cast<std::int8_t>(SpacecraftPart::kApertureDoor)) continue;
    ++door;
    ASSERT_GT(hubble.samples.points(i, 0), 4.0) << "sample " << i;
  }
  EXPECT_GT(door, 50);
  // A model without parts (as from a mesh file): every sample's part is unknown.
  SpacecraftModel model = MakeHubbleLike();
  model.triangle_part.clear();
  const TrfeShape unknown = MakeTrfeShape(model, ShapeCategory::kNoSymmetry, {});
  for (std::int8_t part : unknown.samples.part) ASSERT_EQ(part, -1);
}

}  // namespace
}  // namespace ncslam::sim
