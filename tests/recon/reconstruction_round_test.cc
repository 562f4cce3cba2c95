#include "ncslam/recon/reconstruction_round.h"

#include <gtest/gtest.h>

#include <random>

#include "ncslam/recon/field_mesher.h"
#include "tests/recon/analytic_views.h"

namespace ncslam::recon {
namespace {

struct Views {
  std::vector<SE3> truth;
  std::vector<std::shared_ptr<const SparseKeyframeImage>> images;
};

// Eight oblique views of the box from 3 m (each sees three faces: all six degrees of freedom
// are observable from the geometry).
Views BoxViews(const test::Box& box) {
  Views views;
  int frame = 0;
  for (double sx : {1.0, -1.0}) {
    for (double sy : {1.0, -1.0}) {
      for (double sz : {0.6, -0.6}) {
        const SE3 T_cam_obj = test::LookAtOrigin(Eigen::Vector3d(sx, 0.8 * sy, sz), 3.0);
        views.truth.push_back(T_cam_obj);
        views.images.push_back(std::make_shared<SparseKeyframeImage>(
            test::RenderBox(box, T_cam_obj, frame++, 320, 240, 300.0)));
      }
    }
  }
  return views;
}

ReconConfig TestConfig() {
  ReconConfig config;
  config.samples_per_keyframe = 1500;
  config.iterations = 10;
  return config;
}

// The views as keyframes, the first two constant at the truth and the others free, moved by
// `translation` metres in a random direction and rotated by a random vector of `rotation_sigma`
// rad per axis. `error` gets the sum of the free ones' BoxPoseError.
std::vector<RoundKeyframe> PerturbedKeyframes(const Views& views, double translation,
                                              double rotation_sigma, unsigned seed, double* error) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<RoundKeyframe> keyframes;
  *error = 0.0;
  for (size_t i = 0; i < views.images.size(); ++i) {
    SE3 T = views.truth[i];
    const bool free = i >= 2;
    if (free) {
      Eigen::Matrix<double, 6, 1> d;
      for (int k = 0; k < 3; ++k) d[k] = n(rng);
      d.head<3>() *= translation / d.head<3>().norm();
      for (int k = 3; k < 6; ++k) d[k] = rotation_sigma * n(rng);
      T = T.Plus(d);
      *error += test::BoxPoseError(T, views.truth[i]);
    }
    keyframes.push_back({views.images[i], T, free});
  }
  return keyframes;
}

double MeshRms(const io::Mesh& mesh, const test::Box& box) {
  double sum = 0.0;
  for (int i = 0; i < mesh.NumVertices(); ++i) {
    const double e = box.Distance(mesh.vertices.row(i).transpose());
    sum += e * e;
  }
  return std::sqrt(sum / std::max(1, mesh.NumVertices()));
}

// Started at the truth, the joint refinement keeps the poses there (no drift) and the surface
// on the box.
TEST(ReconstructionRound, StaysAtTheTruthAndKeepsTheSurface) {
  const test::Box box;
  const Views views = BoxViews(box);
  std::vector<RoundKeyframe> keyframes;
  for (size_t i = 0; i < views.images.size(); ++i) {
    keyframes.push_back({views.images[i], views.truth[i], /*free=*/i >= 2});
  }
  const RoundResult result = RunReconstructionRound(keyframes, 0.02, TestConfig(), 1);
  EXPECT_EQ(result.stats.free_keyframes, 6);
  EXPECT_GT(result.stats.residuals, 10000u);
  EXPECT_EQ(result.refined.size(), 6u);
  for (const auto& [frame, T] : result.refined) {
    // A tenth of a voxel or so: the fused field's error at the box's edges (measured 2.7 mm).
    EXPECT_LT(test::BoxPoseError(T, views.truth[frame]), 0.004) << "keyframe " << frame;
  }
  const io::Mesh mesh = ExtractMesh(*result.field);
  ASSERT_GT(mesh.NumTriangles(), 1000);
  EXPECT_LT(MeshRms(mesh, box), 0.004);
}

// Free keyframes started 1.5 cm and ~0.35 degrees off come back towards the truth (measured:
// mean corner displacement 19.8 mm -> 8.1 mm), with the
// field fused from the wrong poses refined with them; with no free keyframe nothing moves.
TEST(ReconstructionRound, RefinesPerturbedKeyframePoses) {
  const test::Box box;
  const Views views = BoxViews(box);
  double before = 0.0;
  std::vector<RoundKeyframe> keyframes = PerturbedKeyframes(views, 0.015, 0.006, 7, &before);
  const RoundResult result = RunReconstructionRound(keyframes, 0.02, TestConfig(), 1);
  ASSERT_EQ(result.refined.size(), 6u);
  double after = 0.0;
  for (const auto& [frame, T] : result.refined) after += test::BoxPoseError(T, views.truth[frame]);
  std::printf(
      "mean keyframe error %.2f mm -> %.2f mm (round %.2f s: fusion %.2f, build %.2f, "
      "solve %.2f; %zu residuals)\n",
      1e3 * before / 6, 1e3 * after / 6, result.stats.total_s, result.stats.fusion_s,
      result.stats.build_s, result.stats.solve_s, result.stats.residuals);
  EXPECT_LT(after, 0.5 * before);

  for (RoundKeyframe& k : keyframes) k.free = false;
  const RoundResult fixed = RunReconstructionRound(keyframes, 0.02, TestConfig(), 2);
  EXPECT_TRUE(fixed.refined.empty());
  EXPECT_EQ(fixed.stats.free_keyframes, 0);
}

// Coarse to fine: free keyframes 4 cm off (two voxels of 2 cm, near the edge of the 5 cm band)
// are refined first on a field of 4 cm voxels (a 10 cm band), then at 2 cm.
TEST(ReconstructionRound, CoarsePassesRefineLargerPoseErrorsFirst) {
  const test::Box box;
  const Views views = BoxViews(box);
  double before = 0.0;
  const std::vector<RoundKeyframe> keyframes = PerturbedKeyframes(views, 0.04, 0.01, 11, &before);
  ReconConfig config = TestConfig();
  config.max_pose_update_voxels = 100.0;
  const auto mean_error = [&](const RoundResult& result) {
    double sum = 0.0;
    for (const auto& [frame, T] : result.refined) sum += test::BoxPoseError(T, views.truth[frame]);
    return sum / std::max<size_t>(1, result.refined.size());
  };
  const RoundResult fine = RunReconstructionRound(keyframes, 0.02, config, 1);
  config.coarse_passes = 1;
  const RoundResult coarse = RunReconstructionRound(keyframes, 0.02, config, 1);
  std::printf(
      "mean keyframe error %.2f mm -> %.2f mm fine only, %.2f mm coarse to fine "
      "(coarse %.2f s of %.2f s)\n",
      1e3 * before / 6, 1e3 * mean_error(fine), 1e3 * mean_error(coarse), coarse.stats.coarse_s,
      coarse.stats.total_s);
  EXPECT_EQ(fine.stats.coarse_s, 0.0);
  EXPECT_GT(coarse.stats.coarse_s, 0.0);
  ASSERT_EQ(coarse.refined.size(), 6u);
  EXPECT_LT(mean_error(coarse), 0.5 * before / 6);
  EXPECT_LT(mean_error(coarse), mean_error(fine));  // measured 13.4 mm against 26.6 mm
  EXPECT_EQ(coarse.field->voxel_size(), 0.02);      // the model is at the fine size
}

// A camera 40 m away turned about the target moves its centre by the lever arm but the target's
// surface only by angle x radius; a translation moves both the same.
TEST(ReconstructionRound, SurfaceDisplacementDoesNotGrowWithRange) {
  const SE3 far = test::LookAtOrigin(Eigen::Vector3d(0.3, -1.0, 0.2), 40.0);
  const double angle = 0.005;  // rad
  // Turned about the target's origin: the camera swings round it by 40 m x angle.
  const SE3 turned = far * SE3(SO3Exp(Eigen::Vector3d(0.0, 0.0, angle)), Eigen::Vector3d::Zero());
  EXPECT_GT((turned.Inverse().translation() - far.Inverse().translation()).norm(), 0.15);
  EXPECT_NEAR(SurfaceDisplacement(far, turned, 1.5), angle * 1.5, 0.2 * angle * 1.5 + 1e-3);
  const SE3 shifted = far * SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.01, 0, 0));
  EXPECT_NEAR(SurfaceDisplacement(far, shifted, 1.5), 0.01, 1e-9);
  EXPECT_NEAR(SurfaceDisplacement(far, far, 1.5), 0.0, 1e-12);
}

TEST(ReconstructionRound, VoxelSizeRule) {
  ReconConfig config;
  EXPECT_DOUBLE_EQ(ChooseVoxelSize(3.2, config), 0.02);    // 3.2 m / 160
  EXPECT_DOUBLE_EQ(ChooseVoxelSize(0.1, config), 0.005);   // clamped below
  EXPECT_DOUBLE_EQ(ChooseVoxelSize(100.0, config), 0.05);  // and above
  EXPECT_DOUBLE_EQ(ChooseVoxelSize(0.0, config), 0.05);    // unknown size: the coarsest
  const test::Box box;
  const Views views = BoxViews(box);
  std::vector<RoundKeyframe> keyframes;
  for (size_t i = 0; i < views.images.size(); ++i)
    keyframes.push_back({views.images[i], views.truth[i]});
  // The box's diagonal is 2 |half| = 1.23 m; seen from all sides the extent is that.
  EXPECT_NEAR(KeyframeExtent(keyframes), 2.0 * box.half.norm(), 0.03);
}

}  // namespace
}  // namespace ncslam::recon
