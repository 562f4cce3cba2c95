#include "ncslam/sim/procedural_spacecraft.h"

#include <gtest/gtest.h>

#include "ncslam/eval/symmetry_defect.h"
#include "ncslam/sim/mesh_builder.h"

namespace ncslam::sim {
namespace {

double SymmetryDefect(const SpacecraftModel& model, const SE3& S, double spacing) {
  return eval::SymmetryDefect(model.mesh, S, spacing);
}

double Spacing(const SpacecraftModel& model) { return eval::DefaultDefectSpacing(model.mesh); }

class ProceduralModelTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ProceduralModelTest, ValidCentredAndItsSymmetriesHold) {
  const SpacecraftModel model = MakeProceduralModel(GetParam());
  EXPECT_NO_THROW(model.Validate());
  EXPECT_EQ(model.name, GetParam());
  EXPECT_GE(model.mesh.NumTriangles(), 12);  // a bare box bus has 12
  // TRF origin: the surface centroid.
  EXPECT_LT(io::SurfaceCentroid(model.mesh).norm(), 1e-9 * io::BoundingBoxDiagonal(model.mesh));
  ASSERT_FALSE(model.symmetries.empty());
  EXPECT_TRUE(model.symmetries.front().Matrix().isIdentity(1e-12));
  const double spacing = Spacing(model);
  // Every listed symmetry maps the surface onto itself (axial ones checked every 45 degrees).
  const size_t step = model.symmetries.size() > 24 ? model.symmetries.size() / 8 : 1;
  for (size_t k = 1; k < model.symmetries.size(); k += step) {
    EXPECT_LT(SymmetryDefect(model, model.symmetries[k], spacing), 0.7) << "symmetry " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Library, ProceduralModelTest,
                         ::testing::Values("cubesat_1u", "cubesat_3u", "cubesat_6u",
                                           "cubesat_3u_panels", "hubble", "gaofen",
                                           "random_nosym_3", "random_twofold_4", "random_axial_5",
                                           "random_nosym_6", "random_nosym_9", "random_square_3",
                                           "random_square_8"));

// Every third nosym seed is a telescope whose aperture door (hinged at the +Z rim) breaks the
// half turn about X that its tube and equal wings would have: a small part of the surface, so the
// defect is above a symmetry's (< 0.7, above) by less than a large part's (down to about 1 where
// an aft docking fixture adds surface that the half turn keeps); square prisms are not cubes.
TEST(ProceduralSpacecraft, TelescopesAndSquarePrismsHaveNoExtraSymmetry) {
  for (unsigned seed : {3u, 6u, 9u, 12u}) {
    const SpacecraftModel telescope = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, seed);
    EXPECT_GT(SymmetryDefect(telescope, RotationAbout(Eigen::Vector3d::UnitX(), M_PI),
                             Spacing(telescope)),
              0.9)
        << seed;
  }
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const SpacecraftModel prism = MakeRandomSpacecraft(ShapeCategory::kSquare, seed);
    EXPECT_GT(
        SymmetryDefect(prism, RotationAbout(Eigen::Vector3d::UnitY(), M_PI / 2), Spacing(prism)),
        2.0)
        << seed;
  }
}

// A rotation that is not a symmetry must show: the half turn about X for the one-wing Gaofen and
// the door-open Hubble, a quarter turn about Y for the long CubeSat.
TEST(ProceduralSpacecraft, NonSymmetriesAreDetected) {
  const SE3 half_x = RotationAbout(Eigen::Vector3d::UnitX(), M_PI);
  const SpacecraftModel gaofen = MakeGaofenLike();
  EXPECT_GT(SymmetryDefect(gaofen, half_x, Spacing(gaofen)), 5.0);
  const SpacecraftModel hubble = MakeHubbleLike();
  EXPECT_GT(SymmetryDefect(hubble, RotationAbout(Eigen::Vector3d::UnitZ(), M_PI), Spacing(hubble)),
            5.0);
  const SpacecraftModel cubesat = MakeCubeSat({3, false});
  EXPECT_GT(
      SymmetryDefect(cubesat, RotationAbout(Eigen::Vector3d::UnitY(), M_PI / 2), Spacing(cubesat)),
      5.0);
}

// A bare box (two-fold, no wings) has nothing but its edge lengths to set its frame: Y along
// the longest edge, X the second, each at least 1.25 times the next so that the frame can be
// told from the shape (a near-cubic box would have more than two-fold symmetry).
TEST(ProceduralSpacecraft, ABareTwoFoldBoxHasYAlongItsLongestEdgeAndXAlongTheSecond) {
  int bare_boxes = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const SpacecraftModel model = MakeRandomSpacecraft(ShapeCategory::kTwoFold, seed);
    if (model.mesh.NumTriangles() != 12) continue;  // wings or a hexagonal prism
    ++bare_boxes;
    const Eigen::Vector3d extent =
        model.mesh.vertices.colwise().maxCoeff() - model.mesh.vertices.colwise().minCoeff();
    EXPECT_GE(extent.y(), 1.25 * extent.x() - 1e-9) << seed;
    EXPECT_GE(extent.x(), 1.25 * extent.z() - 1e-9) << seed;
  }
  EXPECT_GE(bare_boxes, 3);  // about one shape in seven
}

// No two-fold shape has more symmetry than its four accepted answers: a turn of 60 degrees about
// X (a bare hexagonal prism's symmetry) or of 90 degrees about any axis moves it visibly.
TEST(ProceduralSpacecraft, TwoFoldShapesHaveNoExtraSymmetry) {
  for (unsigned seed = 1; seed <= 24; ++seed) {
    const SpacecraftModel model = MakeRandomSpacecraft(ShapeCategory::kTwoFold, seed);
    const double spacing = Spacing(model);
    EXPECT_GT(SymmetryDefect(model, RotationAbout(Eigen::Vector3d::UnitX(), M_PI / 3), spacing),
              2.0)
        << seed;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_GT(
          SymmetryDefect(model, RotationAbout(Eigen::Vector3d::Unit(axis), M_PI / 2), spacing), 2.0)
          << seed << " axis " << axis;
    }
  }
}

TEST(ProceduralSpacecraft, TrfAxesFollowTheConvention) {
  // Gaofen: the wing extends along +Y, the camera looks along +X.
  const SpacecraftModel gaofen = MakeGaofenLike();
  EXPECT_GT(gaofen.mesh.vertices.col(1).maxCoeff(), 2.0 * -gaofen.mesh.vertices.col(1).minCoeff());
  EXPECT_GT(gaofen.mesh.vertices.col(0).maxCoeff(), -gaofen.mesh.vertices.col(0).minCoeff());
  // Hubble: wings along +-Y are the longest extent.
  const SpacecraftModel hubble = MakeHubbleLike();
  const Eigen::Vector3d extent =
      hubble.mesh.vertices.colwise().maxCoeff() - hubble.mesh.vertices.colwise().minCoeff();
  EXPECT_GT(extent.y(), extent.x());
  EXPECT_GT(extent.y(), extent.z());
  // CubeSats: the 3U body is 34 cm along X.
  const SpacecraftModel cubesat = MakeCubeSat({3, false});
  EXPECT_NEAR(cubesat.mesh.vertices.col(0).maxCoeff() - cubesat.mesh.vertices.col(0).minCoeff(),
              0.3405 + 0.013, 1e-3);
}

TEST(ProceduralSpacecraft, RandomModelsAreDeterministicAndVaried) {
  const SpacecraftModel a = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, 11);
  const SpacecraftModel b = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, 11);
  const SpacecraftModel c = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, 12);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_FALSE(a.mesh.vertices.rows() == c.mesh.vertices.rows() &&
               a.mesh.vertices == c.mesh.vertices);
  EXPECT_EQ(MakeRandomSpacecraft(ShapeCategory::kTwoFold, 1).symmetries.size(), 4u);
  EXPECT_EQ(MakeRandomSpacecraft(ShapeCategory::kAxial, 1).symmetries.size(), 360u);
}

TEST(ProceduralSpacecraft, UnknownNamesAreClearErrors) {
  try {
    MakeProceduralModel("voyager");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voyager"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cubesat_3u"), std::string::npos);
  }
  EXPECT_THROW(MakeProceduralModel("random_axial_x1"), std::invalid_argument);
  EXPECT_THROW(MakeCubeSat({2, false}), std::invalid_argument);
}

// The area-weighted centroid of the triangles of `part`, and their share of the surface.
std::pair<Eigen::Vector3d, double> PartCentroid(const SpacecraftModel& model, SpacecraftPart part) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0, total = 0.0;
  for (int t = 0; t < model.mesh.NumTriangles(); ++t) {
    const Eigen::Vector3d a = model.mesh.vertices.row(model.mesh.triangles(t, 0)).transpose();
    const Eigen::Vector3d b = model.mesh.vertices.row(model.mesh.triangles(t, 1)).transpose();
    const Eigen::Vector3d c = model.mesh.vertices.row(model.mesh.triangles(t, 2)).transpose();
    const double da = 0.5 * (b - a).cross(c - a).norm();
    total += da;
    if (model.triangle_part[t] != static_cast<std::int8_t>(part)) continue;
    area += da;
    sum += da * (a + b + c) / 3.0;
  }
  return {area > 0.0 ? Eigen::Vector3d(sum / area) : Eigen::Vector3d::Zero(), area / total};
}

TEST(ProceduralSpacecraft, PartsAreNamedWhereTheConventionPutsThem) {
  using P = SpacecraftPart;
  // Telescopes: the door forward (+X) and on the +Z side, the aperture inside the tube, the aft
  // shroud behind; every solar cell is on a deployed panel.
  int telescopes = 0;
  for (unsigned seed = 3; seed <= 60; seed += 3) {
    ASSERT_TRUE(IsRandomTelescope(ShapeCategory::kNoSymmetry, seed));
    const SpacecraftModel model = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, seed);
    ASSERT_EQ(static_cast<int>(model.triangle_part.size()), model.mesh.NumTriangles());
    const auto [door, door_share] = PartCentroid(model, P::kApertureDoor);
    const auto [aft, aft_share] = PartCentroid(model, P::kAftEnd);
    const auto [aperture, aperture_share] = PartCentroid(model, P::kAperture);
    const auto [panels, panel_share] = PartCentroid(model, P::kSolarPanel);
    const double x_max = model.mesh.vertices.col(0).maxCoeff();
    EXPECT_GT(door_share, 0.0) << model.name;
    EXPECT_GT(door.x(), 0.5 * x_max) << model.name;
    EXPECT_GT(door.z(), 0.0) << model.name;
    EXPECT_LT(aft.x(), 0.0) << model.name;
    EXPECT_GT(aperture_share, 0.0) << model.name;
    EXPECT_GT(panel_share, 0.05) << model.name;
    for (int t = 0; t < model.mesh.NumTriangles(); ++t) {
      const bool cells =
          model.materials[model.triangle_material[t]].kind == SurfaceKind::kSolarCell;
      ASSERT_EQ(cells, model.triangle_part[t] == static_cast<std::int8_t>(P::kSolarPanel))
          << model.name << " triangle " << t;
    }
    ++telescopes;
  }
  EXPECT_EQ(telescopes, 20);
  // Box buses: the payload on +X, the dish below (-Z).
  for (unsigned seed : {1u, 2u, 4u, 5u}) {
    const SpacecraftModel model = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, seed);
    EXPECT_GT(PartCentroid(model, P::kPayload).first.x(), 0.0) << model.name;
    EXPECT_LT(PartCentroid(model, P::kAntenna).first.z(), 0.0) << model.name;
    EXPECT_EQ(PartCentroid(model, P::kApertureDoor).second, 0.0) << model.name;
  }
  // The cylinder's docking ring at +X, and the Hubble-like preset's door at +X and +Z.
  const SpacecraftModel cylinder = MakeRandomSpacecraft(ShapeCategory::kAxial, 5);
  EXPECT_GT(PartCentroid(cylinder, P::kPayload).first.x(), 0.0);
  const SpacecraftModel hubble = MakeHubbleLike();
  EXPECT_GT(PartCentroid(hubble, P::kApertureDoor).first.x(), 4.0);
  EXPECT_GT(PartCentroid(hubble, P::kApertureDoor).first.z(), 1.0);
  EXPECT_LT(PartCentroid(hubble, P::kAftEnd).first.x(), -4.0);
  // A square prism is all body.
  const SpacecraftModel square = MakeRandomSpacecraft(ShapeCategory::kSquare, 3);
  EXPECT_DOUBLE_EQ(PartCentroid(square, P::kBody).second, 1.0);
  EXPECT_EQ(SpacecraftPartName(P::kApertureDoor), "aperture_door");
}

TEST(SpacecraftModel, ValidateRejectsPartsOfTheWrongCountOrRange) {
  SpacecraftModel model = MakeRandomSpacecraft(ShapeCategory::kNoSymmetry, 3);
  model.triangle_part.pop_back();
  EXPECT_THROW(model.Validate(), std::invalid_argument);
  model.triangle_part.clear();  // no parts (a mesh file's model): valid
  EXPECT_NO_THROW(model.Validate());
  model.triangle_part.assign(model.mesh.NumTriangles(), 0);
  model.triangle_part[4] = kNumSpacecraftParts;
  EXPECT_THROW(model.Validate(), std::invalid_argument);
}

TEST(MeshBuilder, SymmetrySetsAreGroupsOfRotations) {
  for (const auto& set : {TwoFoldSymmetries(), SquarePrismSymmetries(), CubeSymmetries()}) {
    for (const SE3& a : set) {
      EXPECT_NEAR(a.RotationMatrix().determinant(), 1.0, 1e-12);
      for (const SE3& b : set) {
        // Closed under composition.
        bool found = false;
        for (const SE3& c : set) found |= (a * b).Matrix().isApprox(c.Matrix(), 1e-9);
        EXPECT_TRUE(found);
      }
    }
  }
  EXPECT_EQ(CubeSymmetries().size(), 24u);
  EXPECT_EQ(SquarePrismSymmetries().size(), 8u);
}

}  // namespace
}  // namespace ncslam::sim
