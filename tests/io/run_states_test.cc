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

// Found by fuzzing (tests/fuzz/run_states_fuzzer.cc): std::stoi threw std::out_of_range.
TEST(RunStates, AFrameNumberBeyondIntIsAnErrorNamingTheFileAndLine) {
  test::TempDir dir;
  test::WriteFile(dir / "run.yaml",
                  "per_frame:\n  - {frame: 0, state: lost}\n"
                  "  - {frame: 09999999999999999999, state: lost}\n");
  EXPECT_THROW(ReadRunFrameStates(dir / "run.yaml"), std::runtime_error);
  const std::string error = test::ErrorOf([&] { ReadRunFrameStates(dir / "run.yaml"); });
  EXPECT_TRUE(test::Contains(error, (dir / "run.yaml").string() + ": line 3"));
  EXPECT_TRUE(test::Contains(error, "09999999999999999999 is not a frame index"));
}

// Found with the fuzz target on a hand-made input (longer than the fuzzer's inputs): std::regex
// recursed once per character and overflowed the stack on a line of 200 kB.
TEST(RunStates, ReadsLinesOfAnyLength) {
  test::TempDir dir;
  const std::string long_note(200000, 'x');
  test::WriteFile(dir / "run.yaml", "per_frame:\n  - {frame: 3, state: lost, note: \"" + long_note +
                                        "\"}\n" + std::string(200000, ' ') +
                                        "- {frame: 4, state: " + std::string(200000, 'a') +
                                        "}\n  - {frame: " + std::string(200000, '7') + "\n");
  const std::map<int, std::string> states = ReadRunFrameStates(dir / "run.yaml");
  EXPECT_EQ(states, (std::map<int, std::string>{{3, "lost"}, {4, std::string(200000, 'a')}}));
}

}  // namespace
}  // namespace ncslam::io
