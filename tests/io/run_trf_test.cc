#include "ncslam/io/run_trf.h"

#include <gtest/gtest.h>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;

// The trfe section as `ncslam track` writes it (pipeline/track_sequence.cc), shortened.
std::string RunYaml(const std::string& history) {
  return "# ncslam track: the run's settings, timings and per-frame states\nstate: complete\n"
         "pose_frame: trf  # poses are T_cam_trf = T_cam_srf * T_srf_trf\n"
         "trfe:\n  state: done\n  network: \"x\"\n  T_srf_trf:  # rows of the 4x4 transform\n"
         "    - [0, -1, 0, 0.5]\n    - [1, 0, 0, -0.25]\n    - [0, 0, 1, 2]\n    - [0, 0, 0, 1]\n"
         "  origin: \"area-uniform centroid\"\n  history:\n" +
         history + "per_frame:\n  - {frame: 0, state: initialised}\n";
}

TEST(RunTrf, ReadsTheFusedFrameAndEveryPredictionsRotation) {
  test::TempDir dir;
  test::WriteFile(dir / "run.yaml",
                  RunYaml("    - {after_frame: 40, trigger: \"coverage\", coverage: 0.15, "
                          "keyframes: 6, category: nosym, confidence: 0.9, direction_confidence: "
                          "0.8, weight: 0.72, angle_to_fused_deg: 179.5, supports: false, "
                          "q_srf_trf: [0, 0, 1, 0]}\n"
                          "    - {after_frame: 299, trigger: \"model mesh\", coverage: 0.6, "
                          "keyframes: 30, category: twofold, confidence: 1, direction_confidence: "
                          "1, weight: 4, angle_to_fused_deg: 0.5, supports: true, "
                          "q_srf_trf: [0, 0, 0.707107, 0.707107]}\n"));
  const std::optional<RunTrf> trf = ReadRunTrf(dir / "run.yaml");
  ASSERT_TRUE(trf.has_value());
  EXPECT_TRUE(trf->T_srf_trf.translation().isApprox(Eigen::Vector3d(0.5, -0.25, 2)));
  EXPECT_NEAR(trf->T_srf_trf.rotation().angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);
  ASSERT_EQ(trf->predictions.size(), 2u);
  const RunTrfPrediction& first = trf->predictions[0];
  EXPECT_EQ(first.after_frame, 40);
  EXPECT_EQ(first.trigger, "coverage");
  EXPECT_EQ(first.category, "nosym");
  EXPECT_DOUBLE_EQ(first.weight, 0.72);
  EXPECT_FALSE(first.supports);
  EXPECT_NEAR(first.q_srf_trf.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);
  EXPECT_EQ(trf->predictions[1].trigger, "model mesh");
  EXPECT_TRUE(trf->predictions[1].supports);
  EXPECT_NEAR(trf->predictions[1].q_srf_trf.norm(), 1.0, 1e-12);
}

TEST(RunTrf, NothingWithoutAFileATrfeSectionOrTrfPoses) {
  test::TempDir dir;
  EXPECT_FALSE(ReadRunTrf(dir / "run.yaml").has_value());
  test::WriteFile(dir / "run.yaml", "state: complete\npose_frame: srf\n");
  EXPECT_FALSE(ReadRunTrf(dir / "run.yaml").has_value());
  test::WriteFile(dir / "run.yaml",
                  "state: complete\npose_frame: srf\ntrfe:\n  state: not run  # no weights\n");
  EXPECT_FALSE(ReadRunTrf(dir / "run.yaml").has_value());
  // Poses left in the SRF: the predictions cannot be scored against them.
  std::string text = RunYaml("");
  text.replace(text.find("pose_frame: trf"), 15, "pose_frame: srf");
  test::WriteFile(dir / "run.yaml", text);
  EXPECT_FALSE(ReadRunTrf(dir / "run.yaml").has_value());
  // A run written before the rotations were recorded: the fused frame, no predictions.
  test::WriteFile(dir / "run.yaml",
                  RunYaml("    - {after_frame: 40, trigger: \"coverage\", weight: 0.5}\n"));
  const std::optional<RunTrf> old = ReadRunTrf(dir / "run.yaml");
  ASSERT_TRUE(old.has_value());
  EXPECT_TRUE(old->predictions.empty());
}

TEST(RunTrf, MalformedValuesAreErrorsNamingTheFileAndKey) {
  test::TempDir dir;
  const auto path = dir / "run.yaml";
  const auto error_of = [&](const std::string& text) {
    test::WriteFile(path, text);
    return ErrorOf([&] { ReadRunTrf(path); });
  };
  std::string error = error_of("trfe: [unclosed\n");
  EXPECT_TRUE(Contains(error, path.string() + ": not valid YAML")) << error;
  error = error_of(RunYaml("    - {after_frame: 4, weight: 1, q_srf_trf: [1, 0, 0]}\n"));
  EXPECT_TRUE(Contains(
      error,
      path.string() + ": trfe: 'history[0].q_srf_trf' must be a list of 4 numbers (x y z w)"))
      << error;
  error = error_of(RunYaml("    - {after_frame: 4, weight: 1, q_srf_trf: [2, 0, 0, 0]}\n"));
  EXPECT_TRUE(Contains(error, "'history[0].q_srf_trf' must be a unit quaternion")) << error;
  error = error_of(RunYaml("    - {after_frame: 4, weight: .nan, q_srf_trf: [1, 0, 0, 0]}\n"));
  EXPECT_TRUE(Contains(error, "'history[0].weight' must be a finite number")) << error;
  std::string text = RunYaml("");
  text.replace(text.find("[0, -1, 0, 0.5]"), 15, "[0, -2, 0, 0.5]");
  error = error_of(text);
  EXPECT_TRUE(Contains(error, "'T_srf_trf' must be a rigid transform")) << error;
  text = RunYaml("");
  text.replace(text.find("[0, -1, 0, 0.5]"), 15, "[0, -1, 0, x]");
  EXPECT_TRUE(Contains(error_of(text), "'T_srf_trf' must be a finite number"));
  error = error_of(RunYaml("    - {after_frame: 1e300, weight: 1, q_srf_trf: [1, 0, 0, 0]}\n"));
  EXPECT_TRUE(Contains(error, "'history[0].after_frame' must be a frame index")) << error;
  // A mapping as a key: yaml-cpp's lookup throws its own conversion error, named here.
  error = error_of("trfe:\n  ? {state: done}\n  : x\n  state: done\n");
  EXPECT_TRUE(Contains(error, path.string() + ": ")) << error;
}

}  // namespace
}  // namespace ncslam::io
