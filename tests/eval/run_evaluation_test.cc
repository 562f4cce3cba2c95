#include "ncslam/eval/run_evaluation.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ncslam/eval/primitive_meshes.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/symmetry_io.h"
#include "tests/file_test_util.h"
#include "tests/test_util.h"

namespace ncslam::eval {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

// A sequence directory with ground truth for frames 0..n-1, the target ~6 m away.
io::PoseMap WriteGroundTruth(const TempDir& dir, int n) {
  std::mt19937 rng(11);
  io::PoseMap T_cam_obj;
  for (int k = 0; k < n; ++k) {
    const SE3 T = test::RandomPose(rng, 3.0, 0.5);
    T_cam_obj[k] = SE3(T.rotation(), T.translation() + Eigen::Vector3d(0, 0, 6));
  }
  io::WritePoseDirectory(dir / "seq" / "ob_in_cam", T_cam_obj);
  return T_cam_obj;
}

RunEvaluationOptions Options(const TempDir& dir, Alignment alignment) {
  RunEvaluationOptions options;
  options.sequence_dir = dir / "seq";
  options.run_dir = dir / "run";
  options.alignment = alignment;
  return options;
}

TEST(RunEvaluationTest, FirstFrameScoresPosesAndAlignsTheMesh) {
  TempDir dir;
  const io::PoseMap gt = WriteGroundTruth(dir, 12);
  std::mt19937 rng(12);
  const SE3 T_obj_srf = test::RandomPose(rng, 2.0, 0.3);
  io::PoseMap est;
  for (const auto& [k, T_cam_obj] : gt) {
    if (k != 5) est[k] = T_cam_obj * T_obj_srf;
  }
  io::WritePoseDirectory(dir / "run" / "ob_in_cam", est);
  const io::Mesh model_obj = MakeBox(Eigen::Vector3d(0.4, 0.3, 0.2));
  std::filesystem::create_directories(dir / "seq" / "model");
  io::WritePly(dir / "seq" / "model" / "model.ply", model_obj);
  io::WritePly(dir / "run" / "model.ply", io::TransformMesh(T_obj_srf.Inverse(), model_obj));

  RunEvaluationOptions options = Options(dir, Alignment::kFirstFrame);
  options.gt_mesh = dir / "seq" / "model" / "model.ply";
  options.est_mesh = dir / "run" / "model.ply";
  const RunEvaluation evaluation = EvaluateRun(options);
  EXPECT_EQ(evaluation.kpec.frames.size(), 11u);
  EXPECT_EQ(evaluation.kpec.missing_frames, std::vector<int>{5});
  EXPECT_LT(evaluation.kpec.e_p, 1e-12);
  ASSERT_TRUE(evaluation.chamfer.has_value());
  EXPECT_LT(evaluation.chamfer->chamfer, 1e-6);  // same triangles; vertices stored as float
  EXPECT_GT(evaluation.chamfer->estimate_samples.num_samples, 10000);

  // Without the alignment the mesh is far off: the check above can fail.
  options.alignment = Alignment::kTrf;
  EXPECT_GT(EvaluateRun(options).chamfer->chamfer, 0.01);
}

// The observed part asks for every true frame's depth, once per run when the evaluations share
// a cache: here no pixel has a return, so nothing is observed and there is no observed part.
TEST(RunEvaluationTest, TheObservedPartReadsEveryFramesDepthOncePerCache) {
  TempDir dir;
  const io::PoseMap gt = WriteGroundTruth(dir, 6);
  io::WritePoseDirectory(dir / "run" / "ob_in_cam", gt);
  const io::Mesh model_obj = MakeBox(Eigen::Vector3d(0.4, 0.3, 0.2));
  std::filesystem::create_directories(dir / "seq" / "model");
  io::WritePly(dir / "seq" / "model" / "model.ply", model_obj);
  io::WritePly(dir / "run" / "model.ply", model_obj);
  RunEvaluationOptions options = Options(dir, Alignment::kFirstFrame);
  options.gt_mesh = dir / "seq" / "model" / "model.ply";
  options.est_mesh = dir / "run" / "model.ply";
  std::vector<int> asked;
  options.read_depth = [&](int frame, DepthView& view) {
    asked.push_back(frame);
    view.width = 8;
    view.height = 6;
    view.depth.assign(48, 0.0f);
    return true;
  };
  options.observed_cache = std::make_shared<std::vector<std::uint8_t>>();
  EXPECT_FALSE(EvaluateRun(options).chamfer->observed.has_value());
  EXPECT_EQ(asked, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(options.observed_cache->size(),
            static_cast<size_t>(EvaluateRun(options).chamfer->reference_samples.num_samples));
  EXPECT_EQ(asked.size(), 6u);  // the second evaluation used the cache
}

TEST(RunEvaluationTest, TrfReadsTheModelSymmetries) {
  TempDir dir;
  const io::PoseMap gt = WriteGroundTruth(dir, 6);
  const SE3 S(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
              Eigen::Vector3d::Zero());
  io::PoseMap est;
  for (const auto& [k, T] : gt) est[k] = T * S;
  io::WritePoseDirectory(dir / "run" / "ob_in_cam", est);
  EXPECT_NEAR(EvaluateRun(Options(dir, Alignment::kTrf)).kpec.e_r, M_PI, 1e-9);
  std::filesystem::create_directories(dir / "seq" / "model");
  io::WriteSymmetries(dir / "seq" / "model" / "symmetries.txt", {S});
  EXPECT_LT(EvaluateRun(Options(dir, Alignment::kTrf)).kpec.e_r, 1e-12);
}

// With the run's TRFE history (run.yaml), every prediction is scored as if the poses were in
// its frame: the one the fused frame took scores as the run, a reversed one 180 degrees.
TEST(RunEvaluationTest, TrfScoresEveryPredictionOfTheRun) {
  TempDir dir;
  const io::PoseMap gt = WriteGroundTruth(dir, 6);
  std::mt19937 rng(13);
  // The run's SRF and its fused frame (2 degrees off the truth): T_cam_trf = T_cam_srf * T_srf_trf.
  const SE3 T_obj_srf = test::RandomPose(rng, 2.0, 0.3);
  const Eigen::Quaterniond off(Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d::UnitX()));
  const SE3 T_srf_trf = T_obj_srf.Inverse() * SE3(off, Eigen::Vector3d::Zero());
  io::PoseMap est;
  for (const auto& [k, T_cam_obj] : gt) est[k] = T_cam_obj * T_obj_srf * T_srf_trf;
  io::WritePoseDirectory(dir / "run" / "ob_in_cam", est);
  const auto quaternion = [](const Eigen::Quaterniond& q) {
    return fmt::format("[{}, {}, {}, {}]", q.x(), q.y(), q.z(), q.w());  // x y z w
  };
  const Eigen::Quaterniond right = T_obj_srf.Inverse().rotation();  // R_srf_obj: 0 degrees
  const Eigen::Quaterniond reversed =
      right * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d R = T_srf_trf.rotation().toRotationMatrix();
  const Eigen::Vector3d t = T_srf_trf.translation();
  std::string yaml = "state: complete\npose_frame: trf\ntrfe:\n  state: done\n  T_srf_trf:\n";
  for (int i = 0; i < 3; ++i) {
    yaml += fmt::format("    - [{:.17g}, {:.17g}, {:.17g}, {:.17g}]\n", R(i, 0), R(i, 1), R(i, 2),
                        t(i));
  }
  yaml += "    - [0, 0, 0, 1]\n  history:\n" +
          fmt::format(
              "    - {{after_frame: 3, trigger: \"coverage\", category: nosym, weight: 0.5, "
              "supports: false, q_srf_trf: {}}}\n",
              quaternion(reversed)) +
          fmt::format(
              "    - {{after_frame: 5, trigger: \"model mesh\", category: nosym, weight: 4, "
              "supports: true, q_srf_trf: {}}}\n",
              quaternion(right));
  WriteFile(dir / "run" / "run.yaml", yaml);

  const RunEvaluation evaluation = EvaluateRun(Options(dir, Alignment::kTrf));
  EXPECT_NEAR(evaluation.kpec.e_r, 2.0 * M_PI / 180, 1e-6);
  ASSERT_EQ(evaluation.trf_predictions.size(), 2u);
  EXPECT_EQ(evaluation.trf_predictions[0].after_frame, 3);
  EXPECT_EQ(evaluation.trf_predictions[0].trigger, "coverage");
  EXPECT_FALSE(evaluation.trf_predictions[0].supports);
  EXPECT_NEAR(evaluation.trf_predictions[0].e_r, M_PI, 1e-4);  // quaternions written to 6 digits
  EXPECT_EQ(evaluation.trf_predictions[1].trigger, "model mesh");
  EXPECT_NEAR(evaluation.trf_predictions[1].e_r, 0.0, 1e-4);
  // A half turn about Z listed as a symmetry makes the reversed prediction right too.
  std::filesystem::create_directories(dir / "seq" / "model");
  io::WriteSymmetries(dir / "seq" / "model" / "symmetries.txt",
                      {SE3(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())),
                           Eigen::Vector3d::Zero())});
  EXPECT_NEAR(EvaluateRun(Options(dir, Alignment::kTrf)).trf_predictions[0].e_r, 0.0, 1e-4);
  // First-frame alignment scores the run's own frame only.
  EXPECT_TRUE(EvaluateRun(Options(dir, Alignment::kFirstFrame)).trf_predictions.empty());
}

TEST(RunEvaluationTest, MissingOrMalformedInputsAreNamed) {
  TempDir dir;
  std::string error = ErrorOf([&] { EvaluateRun(Options(dir, Alignment::kTrf)); });
  EXPECT_TRUE(Contains(error, (dir / "seq").string() + ": sequence (ground truth) directory"));

  std::filesystem::create_directories(dir / "seq");
  error = ErrorOf([&] { EvaluateRun(Options(dir, Alignment::kTrf)); });
  EXPECT_TRUE(Contains(error, (dir / "seq" / "ob_in_cam").string() + ": no ob_in_cam/"));

  const io::PoseMap gt = WriteGroundTruth(dir, 3);
  std::filesystem::create_directories(dir / "run" / "ob_in_cam");
  error = ErrorOf([&] { EvaluateRun(Options(dir, Alignment::kTrf)); });
  EXPECT_TRUE(Contains(error, "no pose files"));

  io::WritePoseDirectory(dir / "run" / "ob_in_cam", gt);
  WriteFile(dir / "run" / "ob_in_cam" / "000001.txt", "1 0 0 0\n0 1 0 0\n0 0 1 oops\n0 0 0 1\n");
  error = ErrorOf([&] { EvaluateRun(Options(dir, Alignment::kTrf)); });
  EXPECT_TRUE(Contains(error, (dir / "run" / "ob_in_cam" / "000001.txt").string()));
  EXPECT_TRUE(Contains(error, "'oops' is not a number"));

  io::WritePoseDirectory(dir / "run" / "ob_in_cam", gt);
  RunEvaluationOptions options = Options(dir, Alignment::kTrf);
  options.gt_mesh = dir / "model.ply";
  EXPECT_TRUE(Contains(ErrorOf([&] { EvaluateRun(options); }), "needs both meshes"));
  options.est_mesh = dir / "est.ply";
  EXPECT_TRUE(Contains(ErrorOf([&] { EvaluateRun(options); }), "model.ply: mesh file not found"));

  // A mesh with coordinates of 1e20 (used to hang the chamfer for minutes): named at once.
  io::Mesh huge = MakeBox(Eigen::Vector3d(1.0, 1.0, 1.0));
  huge.vertices *= 1e20;
  io::WritePly(dir / "model.ply", huge);
  io::WritePly(dir / "est.ply", MakeBox(Eigen::Vector3d(1.0, 1.0, 1.0)));
  error = ErrorOf([&] { EvaluateRun(options); });
  EXPECT_TRUE(Contains(error, (dir / "model.ply").string() + ": the mesh's bounding box is"))
      << error;
  EXPECT_TRUE(Contains(error, "(meshes are in metres)")) << error;
}

}  // namespace
}  // namespace ncslam::eval
