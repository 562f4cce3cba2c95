#include "ncslam/sim/trfe_augment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "ncslam/sim/mesh_builder.h"

namespace ncslam::sim {
namespace {

SE3 At(const Eigen::Vector3d& t) { return SE3(Eigen::Quaterniond::Identity(), t); }

TrfeShape ShapeOf(const std::vector<std::pair<SE3, Eigen::Vector3d>>& boxes) {
  MeshBuilder b;
  const int white = b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint));
  for (const auto& [T_obj_box, size] : boxes) b.AddBox(T_obj_box, size, white);
  return MakeTrfeShape(b.Build("boxes", {SE3()}), ShapeCategory::kNoSymmetry, {});
}

std::vector<int> AllIndices(const TrfeShape& shape) {
  std::vector<int> all(shape.samples.size());
  for (int i = 0; i < shape.samples.size(); ++i) all[i] = i;
  return all;
}

TEST(TrfeRandom, DrawsAreInRangeAndRotationsUniform) {
  std::mt19937_64 rng(3);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  double gaussian_sum = 0.0, gaussian_squares = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d R = TrfeUniformRotation(rng);
    ASSERT_TRUE((R.transpose() * R).isIdentity(1e-12));
    ASSERT_NEAR(R.determinant(), 1.0, 1e-12);
    sum += R;
    const int i = TrfeUniformInt(rng, -2, 3);
    ASSERT_TRUE(i >= -2 && i <= 3);
    const double g = TrfeGaussian(rng);
    gaussian_sum += g;
    gaussian_squares += g * g;
    ASSERT_NEAR(TrfeUnitVector(rng).norm(), 1.0, 1e-12);
  }
  EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 0.05);  // E[R] = 0 for the Haar measure
  EXPECT_NEAR(gaussian_sum / n, 0.0, 0.05);
  EXPECT_NEAR(gaussian_squares / n, 1.0, 0.06);
}

TEST(TrfeVisibility, ViewpointsLieInTheConeAtTheDistance) {
  TrfeVisibilityOptions options;
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Eigen::Vector3d> views = DrawViewpoints(options, 2.0, rng);
    ASSERT_TRUE(views.size() >= 2u && views.size() <= 6u);
    for (const Eigen::Vector3d& a : views) {
      ASSERT_TRUE(a.norm() >= 5.0 - 1e-9 && a.norm() <= 8.0 + 1e-9);
      for (const Eigen::Vector3d& b : views) {
        ASSERT_LE(std::acos(std::min(1.0, a.normalized().dot(b.normalized()))),
                  M_PI * 100 / 180 + 1e-9);
      }
    }
  }
}

// One viewpoint on the body's +X axis sees the front and nothing facing away; a good part of the
// back half is missing.
TEST(TrfeVisibility, ASingleViewpointRemovesTheFarSide) {
  const TrfeShape shape = MakeTrfeShape(MakeGaofenLike(), ShapeCategory::kNoSymmetry, {});
  const std::vector<Eigen::Vector3d> views{Eigen::Vector3d(3.0 * shape.radius, 0, 0)};
  std::mt19937_64 rng(1);
  const std::vector<int> kept = SelectSamples(shape, views, {}, {}, shape.samples.size(), rng);
  ASSERT_FALSE(kept.empty());
  for (int i : kept) {
    const Eigen::Vector3d p = shape.samples.points.row(i), n = shape.samples.normals.row(i);
    ASSERT_GT(n.dot(views[0] - p), 0.0) << "sample " << i;
  }
  int back = 0, back_kept = 0;
  for (int i = 0; i < shape.samples.size(); ++i) back += shape.samples.points(i, 0) < 0.0;
  for (int i : kept) back_kept += shape.samples.points(i, 0) < 0.0;
  EXPECT_LT(back_kept, 0.5 * back);
  EXPECT_LT(kept.size(), 0.6 * shape.samples.size());
}

// A box behind a large plate, seen through the plate: its front face faces the viewpoint but is
// occluded.
TEST(TrfeVisibility, OccludedSamplesAreRemoved) {
  const TrfeShape shape = ShapeOf({{SE3(), Eigen::Vector3d(1, 1, 1)},
                                   {At(Eigen::Vector3d(1.5, 0, 0)), Eigen::Vector3d(0.1, 3, 3)}});
  const std::vector<Eigen::Vector3d> views{Eigen::Vector3d(3.0 * shape.radius, 0, 0)};
  int front = 0;
  for (int i = 0; i < shape.samples.size(); ++i) {
    if (shape.samples.normals(i, 0) < 0.99 || shape.samples.points(i, 0) > 0.0) continue;
    ++front;  // the small box's +X face (the plate is at x > 0 after recentring)
    EXPECT_FALSE(VisibleFromAny(shape, i, views, {})) << "sample " << i;
  }
  EXPECT_GT(front, 50);
  std::mt19937_64 rng(2);
  for (int i : SelectSamples(shape, views, {}, {}, shape.samples.size(), rng)) {
    EXPECT_GT(shape.samples.points(i, 0), 0.0);  // only the plate's +X face is left
  }
}

TEST(TrfeCrop, SamplesInsideTheCropsAreRemoved) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 3, {});
  TrfeCropOptions options;
  options.min_crops = options.max_crops = 2;
  options.min_size = 0.2;
  options.max_size = 0.3;
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<TrfeCrop> crops = DrawCrops(shape, options, rng);
    ASSERT_EQ(crops.size(), 2u);
    int inside = 0;
    for (int i = 0; i < shape.samples.size(); ++i) {
      const Eigen::Vector3d p = shape.samples.points.row(i);
      inside += crops[0].Contains(p) || crops[1].Contains(p);
    }
    EXPECT_GT(inside, 0);
    const std::vector<int> kept = SelectSamples(shape, {}, {}, crops, shape.samples.size(), rng);
    EXPECT_EQ(static_cast<int>(kept.size()), shape.samples.size() - inside);
    for (int i : kept) {
      const Eigen::Vector3d p = shape.samples.points.row(i);
      ASSERT_FALSE(crops[0].Contains(p) || crops[1].Contains(p));
    }
  }
  TrfeCrop box;
  box.ball = false;
  box.half_size = Eigen::Vector3d(1, 2, 3);
  EXPECT_TRUE(box.Contains(Eigen::Vector3d(0.9, -1.9, 2.9)));
  EXPECT_FALSE(box.Contains(Eigen::Vector3d(1.1, 0, 0)));
}

// side_share 1: every draw adds one crop that removes one side beyond a plane across body Y,
// min_side..max_side radii out, on either side; side_share 0 draws as before.
TEST(TrfeCrop, ASideOutOfViewRemovesEverythingBeyondAPlaneAcrossY) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kNoSymmetry, 3, {});
  TrfeCropOptions options;
  options.min_crops = options.max_crops = 0;
  options.side_share = 1.0;
  std::mt19937_64 rng(5);
  int sides[2] = {0, 0};
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<TrfeCrop> crops = DrawCrops(shape, options, rng);
    ASSERT_EQ(crops.size(), 1u);
    const double side = crops[0].centre.y() > 0 ? 1.0 : -1.0;
    ++sides[side > 0];
    const double at = side * crops[0].centre.y() - crops[0].half_size.y();
    EXPECT_GE(at, options.min_side * shape.radius - 1e-9);
    EXPECT_LE(at, options.max_side * shape.radius + 1e-9);
    const std::vector<int> kept = SelectSamples(shape, {}, {}, crops, shape.samples.size(), rng);
    ASSERT_FALSE(kept.empty());
    int beyond = 0;
    for (int i = 0; i < shape.samples.size(); ++i) beyond += side * shape.samples.points(i, 1) > at;
    EXPECT_GT(beyond, 0);
    EXPECT_EQ(static_cast<int>(kept.size()), shape.samples.size() - beyond);
    for (int i : kept) ASSERT_LE(side * shape.samples.points(i, 1), at);
  }
  EXPECT_GT(sides[0], 3);
  EXPECT_GT(sides[1], 3);
  // Symmetric shapes keep both wings (one lost would make them look `nosym`).
  const TrfeShape twofold = MakeTrfeShape(ShapeCategory::kTwoFold, 3, {});
  EXPECT_TRUE(DrawCrops(twofold, options, rng).empty());
  // The default draws no side crop, and the regular crops' draws are unchanged by the option.
  TrfeCropOptions plain;
  std::mt19937_64 a(9), b(9);
  const std::vector<TrfeCrop> before = DrawCrops(shape, plain, a);
  plain.side_share = 1.0;
  const std::vector<TrfeCrop> after = DrawCrops(shape, plain, b);
  ASSERT_EQ(after.size(), before.size() + 1);
  for (size_t k = 0; k < before.size(); ++k) EXPECT_EQ(after[k].centre, before[k].centre);
}

TEST(TrfeSelect, DistinctUniformAndDeterministic) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kTwoFold, 9, {});
  std::mt19937_64 a(7), b(7);
  const std::vector<int> first = SelectSamples(shape, {}, {}, {}, 1000, a);
  EXPECT_EQ(first, SelectSamples(shape, {}, {}, {}, 1000, b));
  ASSERT_EQ(first.size(), 1000u);
  std::vector<int> sorted = first;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  // Not the leading samples: the picks spread over the whole index range.
  EXPECT_GT(sorted.back(), 0.9 * shape.samples.size());
}

TEST(TrfeArticulation, OnlyPanelSamplesMoveRigidlyAboutTheirWingAxis) {
  const TrfeShape shape = MakeTrfeShape(MakeHubbleLike(), ShapeCategory::kNoSymmetry, {});
  TrfeSamples moved = shape.samples.Rows(AllIndices(shape));
  const Eigen::Vector2d angles(0.6, -0.3);
  ArticulatePanels(shape.panel_centroids, angles, &moved);
  int panel = 0;
  for (int i = 0; i < moved.size(); ++i) {
    const Eigen::Vector3d p = shape.samples.points.row(i), q = moved.points.row(i);
    const Eigen::Vector3d n = shape.samples.normals.row(i), m = moved.normals.row(i);
    if (moved.wing[i] == 0) {
      ASSERT_EQ(p, q);
      ASSERT_EQ(n, m);
      continue;
    }
    ++panel;
    const int w = moved.wing[i] > 0 ? 0 : 1;
    const Eigen::Vector3d c = shape.panel_centroids[w];
    ASSERT_NEAR(q.y(), p.y(), 1e-9);  // along the axis, at the same distance from it
    ASSERT_NEAR(Eigen::Vector2d(q.x() - c.x(), q.z() - c.z()).norm(),
                Eigen::Vector2d(p.x() - c.x(), p.z() - c.z()).norm(), 1e-9);
    ASSERT_NEAR((q - c).dot(m), (p - c).dot(n), 1e-9);  // the tangent plane moves with it
    ASSERT_NEAR(m.norm(), 1.0, 1e-12);
    // A panel face (normal +-Z) turns by the wing's angle.
    if (std::abs(n.z()) > 0.99) {
      ASSERT_NEAR(std::acos(std::min(1.0, n.dot(m))), std::abs(angles[w]), 1e-6);
    }
  }
  EXPECT_GT(panel, 1000);
}

TEST(TrfeArticulation, AnglesAreTiedByTheSymmetries) {
  TrfeArticulationOptions options;
  std::mt19937_64 rng(8);
  options.same_angle_share = 0.0;
  const Eigen::Vector2d free = DrawPanelAngles({SE3()}, options, rng);
  EXPECT_NE(free[0], free[1]);
  EXPECT_LE(free.cwiseAbs().maxCoeff(), M_PI / 4);
  options.same_angle_share = 1.0;
  const Eigen::Vector2d same = DrawPanelAngles({SE3()}, options, rng);
  EXPECT_NE(same[0], 0.0);
  EXPECT_EQ(same[1], same[0]);
  // The default: about half of the free pairs equal (the sun-tracking drive), the others not.
  options = TrfeArticulationOptions();
  int equal = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d a = DrawPanelAngles({SE3()}, options, rng);
    equal += a[0] == a[1];
  }
  EXPECT_NEAR(equal / 2000.0, options.same_angle_share, 0.05);
  const Eigen::Vector2d two_fold = DrawPanelAngles(TwoFoldSymmetries(), options, rng);
  EXPECT_NE(two_fold[0], 0.0);
  EXPECT_EQ(two_fold[1], -two_fold[0]);
  EXPECT_TRUE(DrawPanelAngles(AxialSymmetries(360), options, rng).isZero());
}

// Scaling a tilted box along the body axes: the faces stay planar and each scaled normal stays
// orthogonal to its scaled face (n . p constant on a face), which scaling the normals like the
// points would not give.
TEST(TrfeScaling, NormalsStayOrthogonalToTheScaledFaces) {
  const SE3 tilt(SO3Exp(Eigen::Vector3d(0.3, -0.5, 0.6)), Eigen::Vector3d::Zero());
  const TrfeShape shape = ShapeOf({{tilt, Eigen::Vector3d(1.0, 1.5, 2.0)}});
  TrfeSamples scaled = shape.samples.Rows(AllIndices(shape));
  const Eigen::Vector3d factors(1.25, 0.8, 1.1);
  ScaleAnisotropic(factors, &scaled);
  std::map<std::array<long long, 3>, std::vector<int>> faces;  // by the original normal
  for (int i = 0; i < shape.samples.size(); ++i) {
    const Eigen::Vector3d n = 1e6 * shape.samples.normals.row(i);
    faces[{std::llround(n.x()), std::llround(n.y()), std::llround(n.z())}].push_back(i);
  }
  ASSERT_EQ(faces.size(), 6u);
  double naive_spread = 0.0;
  for (const auto& [key, rows] : faces) {
    const Eigen::Vector3d n0 = scaled.normals.row(rows[0]);
    const Eigen::Vector3d naive =
        factors.cwiseProduct(shape.samples.normals.row(rows[0]).transpose()).normalized();
    const double offset = n0.dot(scaled.points.row(rows[0]).transpose());
    for (int i : rows) {
      const Eigen::Vector3d p = scaled.points.row(i), n = scaled.normals.row(i);
      ASSERT_NEAR(n.norm(), 1.0, 1e-12);
      ASSERT_NEAR((n - n0).norm(), 0.0, 1e-12);
      ASSERT_NEAR(n.dot(p), offset, 1e-9);
      naive_spread = std::max(
          naive_spread, std::abs(naive.dot(p) - naive.dot(scaled.points.row(rows[0]).transpose())));
    }
  }
  EXPECT_GT(naive_spread, 0.05);
  for (int i = 0; i < scaled.size(); ++i) {
    ASSERT_TRUE(scaled.points.row(i).isApprox(
        shape.samples.points.row(i).cwiseProduct(factors.transpose()), 1e-12));
  }
}

TEST(TrfeScaling, FactorsAreInRangeAndTiedByTheSymmetries) {
  TrfeScalingOptions options;
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d free = DrawScaleFactors({SE3()}, options, rng);
    ASSERT_TRUE((free.array() >= 0.8).all() && (free.array() <= 1.25).all());
    ASSERT_NE(free.y(), free.z());
    const Eigen::Vector3d two_fold = DrawScaleFactors(TwoFoldSymmetries(), options, rng);
    ASSERT_NE(two_fold.y(), two_fold.z());
    const Eigen::Vector3d axial = DrawScaleFactors(AxialSymmetries(360), options, rng);
    ASSERT_EQ(axial.y(), axial.z());
    ASSERT_NE(axial.x(), axial.y());
    const Eigen::Vector3d cube = DrawScaleFactors(CubeSymmetries(), options, rng);
    ASSERT_TRUE(cube.x() == cube.y() && cube.y() == cube.z());
  }
}

TEST(TrfeJitter, NoiseHasTheRequestedSizeAndIsClipped) {
  const TrfeShape shape = MakeTrfeShape(ShapeCategory::kAxial, 2, {});
  TrfeSamples noisy = shape.samples.Rows(AllIndices(shape));
  TrfeJitterOptions options;
  options.sigma = 0.01;
  options.clip = 2.0;
  options.normal_sigma_deg = 5.0;
  std::mt19937_64 rng(9);
  Jitter(options, 2.0, rng, &noisy);
  const io::PointMatrix d = noisy.points - shape.samples.points;
  const double rms = std::sqrt(d.squaredNorm() / (3.0 * d.rows()));
  EXPECT_NEAR(rms, 0.02 * 0.959, 0.001);  // a Gaussian clamped at 2 sigma keeps 95.9 % of its rms
  EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.04 + 1e-12);
  double angles = 0.0;
  for (int i = 0; i < noisy.size(); ++i) {
    const Eigen::Vector3d n = shape.samples.normals.row(i), m = noisy.normals.row(i);
    ASSERT_NEAR(m.norm(), 1.0, 1e-12);
    angles += std::acos(std::min(1.0, n.dot(m)));
  }
  // The tangential noise is 2-D: the mean angle is sigma * sqrt(pi / 2).
  EXPECT_NEAR(angles / noisy.size(), 5.0 * M_PI / 180 * std::sqrt(M_PI / 2), 0.005);
}

}  // namespace
}  // namespace ncslam::sim
