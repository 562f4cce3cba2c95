#include "ncslam/io/run_states.h"

#include <gtest/gtest.h>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

TEST(RunStates, ReadsThePerFrameListOfRunYaml) {
  test::TempDir dir;
  test::WriteFile(dir / "run.yaml",
                  "state: complete\nstates:\n  lost: 1\nper_frame:  # frame, state\n"
                  "  - {frame: 0, state: initialised, inliers: 0}\n"
                  "  - {frame: 1, state: lost, inliers: 3, note: \"too few inliers (3)\"}\n"
                  "  - {frame: 7, state: skipped, note: \"x/depth/000007.png: file not found\"}\n"
                  "config:\n  tracking:\n    memory_frames: 10\n");
  const std::map<int, std::string> states = ReadRunFrameStates(dir / "run.yaml");
  EXPECT_EQ(states, (std::map<int, std::string>{{0, "initialised"}, {1, "lost"}, {7, "skipped"}}));
}

TEST(RunStates, NoFileOrNoListIsEmpty) {
  test::TempDir dir;
  EXPECT_TRUE(ReadRunFrameStates(dir / "run.yaml").empty());
  test::WriteFile(dir / "run.yaml", "state: running\n");
  EXPECT_TRUE(ReadRunFrameStates(dir / "run.yaml").empty());
}

}  // namespace
}  // namespace ncslam::io
