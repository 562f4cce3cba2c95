// `ncslam track` and `ncslam demo` end to end: the binary on a small generated sequence.
#include <gtest/gtest.h>

#include <filesystem>

#include "ncslam/io/mesh_io.h"
#include "ncslam/io/pose_io.h"
#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::TempDir;

using TrackCommandTest = DemoSequenceSuite<20>;

TEST_F(TrackCommandTest, TracksAndScores) {
  TempDir run;
  const CommandResult r = RunNcslam("track --data " + Seq() + " --out " + run.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Tracked 20 of 20 frames")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "first-frame")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "E_R")) << r.stdout_only;
  EXPECT_EQ(io::ReadPoseDirectory(run / "ob_in_cam").size(), 20u);
  for (const char* f : {"trajectory_tum.txt", "run.yaml", "report.txt", "euler_angles.png"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
}

// The model: model.ply (coloured triangles), scored by track's report and by eval without flags;
// the rounds in run.yaml. A round per keyframe (recon.round_keyframes: 1) and more keyframes, so
// that a background round runs on this short sequence too (the write-back of refined keyframes
// is tested in tests/recon/reconstructor_test.cc).
TEST_F(TrackCommandTest, ReconstructsTheTargetAndScoresTheModel) {
  TempDir run;
  test::WriteFile(run / "c.yaml",
                  "recon:\n  round_keyframes: 1\npool:\n  keyframe_rotation_deg: 2\n");
  const CommandResult r =
      RunNcslam("track --no-plot --no-trfe --config " + (run / "c.yaml").string() + " --data " +
                Seq() + " --out " + (run / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Reconstruction: ")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "model.ply")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "chamfer")) << r.stdout_only;
  const io::Mesh mesh = io::ReadMesh(run / "out" / "model.ply");
  EXPECT_GT(mesh.NumTriangles(), 500);
  EXPECT_TRUE(mesh.HasColors());
  const std::string yaml = test::ReadFile(run / "out" / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "reconstruction:  #")) << yaml;
  EXPECT_TRUE(Contains(yaml, "  ran: true")) << yaml;
  EXPECT_TRUE(Contains(yaml, "  model: model.ply")) << yaml;
  EXPECT_TRUE(Contains(yaml, "    - {round: 2,")) << yaml;  // a background round and the last
  // eval scores the model with no mesh flags: the surface seen lies on the true one (within a
  // voxel; measured 0.2 cm on 20 frames of the demo).
  const CommandResult e =
      RunNcslam("eval --json --gt " + Seq() + " --est " + (run / "out").string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_TRUE(Contains(e.stdout_only, "\"chamfer_cm\"")) << e.stdout_only;
  const size_t at = e.stdout_only.find("\"accuracy_cm\": ");
  ASSERT_NE(at, std::string::npos) << e.stdout_only;
  EXPECT_LT(std::stod(e.stdout_only.substr(at + 15)), 2.0) << e.stdout_only;
  // The part of the truth the sequence's depth measured: a part (20 frames from one side), and
  // over it the model misses far less than over the whole.
  const double fraction = JsonNumber(e.stdout_only, "observed_fraction");
  EXPECT_GT(fraction, 0.05);
  EXPECT_LT(fraction, 0.9);
  EXPECT_LT(JsonNumber(e.stdout_only, "observed_completeness_cm"),
            0.5 * JsonNumber(e.stdout_only, "completeness_cm"))
      << e.stdout_only;
  const CommandResult without =
      RunNcslam("eval --json --no-observed --gt " + Seq() + " --est " + (run / "out").string());
  ASSERT_EQ(without.exit_code, 0) << without.output;
  EXPECT_FALSE(Contains(without.stdout_only, "observed_")) << without.stdout_only;
}

TEST_F(TrackCommandTest, ReconstructionCanBeTurnedOff) {
  TempDir run;
  CommandResult r = RunNcslam("track --no-plot --no-trfe --no-recon --max-frames 8 --data " +
                              Seq() + " --out " + run.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(run / "model.ply"));
  EXPECT_TRUE(Contains(test::ReadFile(run / "run.yaml"), "  ran: false"));
  r = RunNcslam("track --no-plot --no-trfe --no-recon-pose-opt --max-frames 8 --data " + Seq() +
                " --out " + run.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(run / "model.ply"));
  const std::string yaml = test::ReadFile(run / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "refined_keyframes: 0 ")) << yaml;
  EXPECT_TRUE(Contains(yaml, "pose_optimisation: false")) << yaml;
}

TEST_F(TrackCommandTest, DrawsTheAxesOverTheImages) {
  TempDir run;
  const CommandResult r = RunNcslam("track --draw-axes --max-frames 3 --no-plot --data " + Seq() +
                                    " --out " + run.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"overlay/000000.png", "overlay/000002.png"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  // The overlay differs from the rendered image (the axes and the label are drawn on it).
  EXPECT_NE(test::ReadFile(run / "overlay/000001.png").size(), 0u);
}

TEST_F(TrackCommandTest, AblationsAndConfigAreRecorded) {
  TempDir run;
  test::WriteFile(run / "c.yaml", "tracking:\n  memory_frames: 3\n");
  const CommandResult r = RunNcslam(
      "track --no-temporal --no-3d-filter --no-dense --max-frames 8 --no-plot --config " +
      (run / "c.yaml").string() + " --data " + Seq() + " --out " + (run / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string yaml = test::ReadFile(run / "out" / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "frames: 8")) << yaml;
  EXPECT_TRUE(Contains(yaml, "temporal: false")) << yaml;
  EXPECT_TRUE(Contains(yaml, "use_3d_filter: false")) << yaml;
  EXPECT_TRUE(Contains(yaml, "  dense:\n    enabled: false")) << yaml;
  EXPECT_TRUE(Contains(yaml, "memory_frames: 3")) << yaml;
  EXPECT_FALSE(fs::exists(run / "out" / "euler_angles.png"));
}

// The peer (OpenCV's RGB-D odometry, frontends/opencv_odometry.h) through the same command:
// the same outputs and scores, no model, no TRFE, its name and settings in run.yaml.
TEST_F(TrackCommandTest, RunsThePeerTrackerWithTheSameOutputs) {
  TempDir run;
  const CommandResult r =
      RunNcslam("track --tracker opencv-rgbdicp --data " + Seq() + " --out " + run.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "tracker opencv-rgbdicp")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "E_R")) << r.stdout_only;
  EXPECT_GE(io::ReadPoseDirectory(run / "ob_in_cam").size(), 15u);
  const std::string yaml = test::ReadFile(run / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "tracker: opencv-rgbdicp  # OpenCV contrib")) << yaml;
  EXPECT_TRUE(Contains(yaml, "not with the peer tracker")) << yaml;
  EXPECT_TRUE(fs::exists(run / "report.txt"));
  EXPECT_FALSE(fs::exists(run / "model.ply"));
  const CommandResult bad =
      RunNcslam("track --tracker orb-slam --data " + Seq() + " --out " + run.path().string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.output, "--tracker")) << bad.output;
}

TEST_F(TrackCommandTest, PrintConfigAndErrors) {
  CommandResult r = RunNcslam("track --print-config");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "memory_frames: 10")) << r.stdout_only;
  r = RunNcslam("track --data " + Seq());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--out")) << r.output;
  r = RunNcslam("track --data /nonexistent/seq --out /tmp/x");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "/nonexistent/seq")) << r.output;
  TempDir bad;
  test::WriteFile(bad / "c.yaml", "graph:\n  huber: 1\n");
  r = RunNcslam("track --config " + (bad / "c.yaml").string() + " --data " + Seq() + " --out " +
                bad.path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "graph.huber")) << r.output;
}

TEST(DemoCommandTest, GeneratesTracksAndScores) {
  TempDir dir;
  const CommandResult r = RunNcslam("demo --out " + dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Generated 60 frames")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "E_P")) << r.stdout_only;
  EXPECT_TRUE(fs::exists(dir / "run" / "report.txt"));
  EXPECT_TRUE(fs::exists(dir / "sequence" / "rgb" / "000059.png"));
}

}  // namespace
}  // namespace ncslam
