// `ncslam generate` end to end: a small `demo` sequence written by the binary, the listing of
// presets, and the errors a user can cause.
#include <gtest/gtest.h>

#include <filesystem>

#include "ncslam/io/pose_io.h"
#include "ncslam/io/sequence_meta.h"
#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

using test::Contains;
using test::TempDir;

TEST(GenerateCommandTest, WritesASmallDemoSequence) {
  TempDir dir;
  const CommandResult r = RunNcslam(
      "generate --preset demo --frames 3 --width 160 --height 120 "
      "--seed 4 --out " +
      (dir / "seq").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Wrote 3 frames")) << r.stdout_only;
  for (const char* f :
       {"rgb/000002.png", "depth/000002.png", "masks/000002.png", "cam_K.txt",
        "ob_in_cam/000002.txt", "meta.yaml", "model/mesh.ply", "model/symmetries.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "seq" / f)) << f;
  }
  EXPECT_EQ(io::ReadSequenceMeta(dir / "seq" / "meta.yaml").seed.value_or(0), 4u);
  EXPECT_EQ(io::ReadPoseDirectory(dir / "seq" / "ob_in_cam").size(), 3u);
}

TEST(GenerateCommandTest, ListsEveryPreset) {
  const CommandResult r = RunNcslam("generate --list-presets");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* p : {"demo", "hubble_large_motion", "gaofen_specular", "cubesat_symmetric",
                        "gaofen_partial", "gaofen_approach"}) {
    EXPECT_TRUE(Contains(r.stdout_only, p)) << p;
  }
}

TEST(GenerateCommandTest, BadInputsAreClearErrors) {
  TempDir dir;
  CommandResult r = RunNcslam("generate --preset voyager --out " + dir.path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "unknown preset 'voyager'")) << r.output;
  r = RunNcslam("generate --preset demo --mesh /nonexistent/hubble.glb --out " +
                dir.path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "/nonexistent/hubble.glb")) << r.output;
  r = RunNcslam("generate --preset demo");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--out")) << r.output;
  r = RunNcslam("generate --preset demo --sensor sonar --out " + dir.path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "sonar")) << r.output;
}

}  // namespace
}  // namespace ncslam
