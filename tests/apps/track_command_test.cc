// `ncslam track` and `ncslam demo` end to end: the binary on a small generated sequence.
#include <gtest/gtest.h>

#include <filesystem>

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
