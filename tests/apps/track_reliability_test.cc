// `ncslam track` on damaged sequences and re-used run directories: the user's data is never lost
// (docs/RELIABILITY.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "ncslam/io/pose_io.h"
#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::TempDir;

class TrackReliabilityTest : public DemoSequenceSuite<20> {
 protected:
  // A copy of the 20-frame sequence to damage.
  static fs::path CopyOfSequence(const TempDir& where) {
    const fs::path copy = where / "seq";
    fs::copy(Seq(), copy, fs::copy_options::recursive);
    return copy;
  }
};

// A corrupt colour image in the middle, a missing depth image at the end and an extra colour
// image without depth: the three frames are skipped and named, the other 18 are tracked and
// every output is written; the exit status (2) tells a script that frames are missing.
TEST_F(TrackReliabilityTest, UnreadableFramesAreSkippedAndTheRestIsWritten) {
  TempDir dir;
  const fs::path seq = CopyOfSequence(dir);
  test::WriteFile(seq / "rgb" / "000007.png", "not a png");
  fs::remove(seq / "depth" / "000019.png");
  fs::copy_file(seq / "rgb" / "000019.png", seq / "rgb" / "000020.png");
  const fs::path run = dir / "run";
  const CommandResult r =
      RunNcslam("track --no-trfe --data " + seq.string() + " --out " + run.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "3 frame(s) could not be read")) << r.output;
  EXPECT_TRUE(Contains(r.output, "000007.png")) << r.output;
  const std::string yaml = test::ReadFile(run / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "state: complete"));
  EXPECT_TRUE(Contains(yaml, "skipped: 3"));
  EXPECT_TRUE(Contains(yaml, "depth/000019.png")) << yaml;
  const io::PoseMap poses = io::ReadPoseDirectory(run / "ob_in_cam");
  EXPECT_EQ(poses.size(), 18u);
  EXPECT_EQ(poses.count(7), 0u);
  EXPECT_EQ(poses.count(19), 0u);
  for (const char* f : {"trajectory_tum.txt", "report.txt", "euler_angles.png"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
}

// A sequence in BundleSDF's own layout (no meta.yaml, depth in millimetres) is tracked, with one
// line saying what was assumed.
TEST_F(TrackReliabilityTest, ASequenceWithoutMetaYamlIsTrackedWithTheDefaultsSaid) {
  TempDir dir;
  const fs::path seq = CopyOfSequence(dir);
  fs::remove(seq / "meta.yaml");
  const CommandResult r = RunNcslam("track --no-trfe --no-recon --max-frames 10 --data " +
                                    seq.string() + " --out " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(
      r.output, "note: " + (seq / "meta.yaml").string() + ": not found; using depth_scale 0.001"))
      << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Tracked 10 of 10 frames")) << r.stdout_only;
  EXPECT_TRUE(Contains(test::ReadFile(dir / "run" / "run.yaml"), "notes:"));
  EXPECT_EQ(io::ReadPoseDirectory(dir / "run" / "ob_in_cam").size(), 10u);
}

// Frames lost while the depth is empty get no pose file, and eval says why they are missing.
TEST_F(TrackReliabilityTest, LostFramesHaveNoPoseAndEvalSaysTheyWereLost) {
  TempDir dir;
  const fs::path seq = CopyOfSequence(dir);
  const cv::Mat depth = cv::imread((seq / "depth" / "000010.png").string(), cv::IMREAD_UNCHANGED);
  for (const char* name : {"000010.png", "000011.png"}) {
    ASSERT_TRUE(
        cv::imwrite((seq / "depth" / name).string(), cv::Mat::zeros(depth.size(), CV_16UC1)));
  }
  const fs::path run = dir / "run";
  ASSERT_EQ(
      RunNcslam("track --no-trfe --no-recon --data " + seq.string() + " --out " + run.string())
          .exit_code,
      0);
  const io::PoseMap poses = io::ReadPoseDirectory(run / "ob_in_cam");
  EXPECT_EQ(poses.size(), 18u);
  EXPECT_EQ(poses.count(10) + poses.count(11), 0u);
  const CommandResult e =
      RunNcslam("eval --gt " + seq.string() + " --est " + run.string() + " --json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_TRUE(Contains(e.stdout_only, "\"missing\": 2")) << e.stdout_only;
  EXPECT_TRUE(Contains(e.stdout_only, "\"missing_by_state\": {\"lost\": 2}")) << e.stdout_only;
  const CommandResult table = RunNcslam("eval --gt " + seq.string() + " --est " + run.string());
  EXPECT_TRUE(Contains(table.stdout_only, "2: 10, 11 (lost 2)")) << table.stdout_only;
}

// A sequence where the target is never seen (all depth empty) is not reported as tracked: the
// summary says 0 of 20, the status is 3, and run.yaml gives every frame's state.
TEST_F(TrackReliabilityTest, ARunThatTracksNothingSaysSoAndFails) {
  TempDir dir;
  const fs::path seq = CopyOfSequence(dir);
  for (const fs::directory_entry& entry : fs::directory_iterator(seq / "depth")) {
    const cv::Mat depth = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
    ASSERT_TRUE(cv::imwrite(entry.path().string(), cv::Mat::zeros(depth.size(), CV_16UC1)));
  }
  const fs::path run = dir / "run";
  const CommandResult r =
      RunNcslam("track --no-trfe --no-recon --data " + seq.string() + " --out " + run.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Tracked 0 of 20 frames")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.output, "no frame could be tracked")) << r.output;
  const std::string yaml = test::ReadFile(run / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "waiting: 20")) << yaml;
  EXPECT_TRUE(Contains(yaml, "no target depth")) << yaml;
}

// A malformed ground-truth file costs the scores, not the run: the summary, poses, trajectory and
// run.yaml are there, and a warning names the file.
TEST_F(TrackReliabilityTest, ABadGroundTruthFileCostsOnlyTheScores) {
  TempDir dir;
  const fs::path seq = CopyOfSequence(dir);
  test::WriteFile(seq / "ob_in_cam" / "000004.txt", "1 0 0\n");
  const fs::path run = dir / "run";
  const CommandResult r =
      RunNcslam("track --no-trfe --no-recon --data " + seq.string() + " --out " + run.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Tracked 20 of 20 frames")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.output, "warning: no scores, the ground truth could not be read: " +
                                     (seq / "ob_in_cam" / "000004.txt").string()))
      << r.output;
  EXPECT_EQ(io::ReadPoseDirectory(run / "ob_in_cam").size(), 20u);
  EXPECT_TRUE(Contains(test::ReadFile(run / "run.yaml"), "state: complete"));
  EXPECT_FALSE(fs::exists(run / "report.txt"));
  EXPECT_TRUE(fs::exists(run / "euler_angles.png"));  // the estimate alone
}

// A second run into the same directory leaves only its own files: no plot, report or model of
// the first beside the second's run.yaml, no pose of a frame the second did not track.
TEST_F(TrackReliabilityTest, ARerunLeavesOnlyItsOwnOutputs) {
  TempDir run;
  const std::string args = "track --no-trfe --data " + Seq() + " --out " + run.path().string();
  ASSERT_EQ(RunNcslam(args).exit_code, 0);
  ASSERT_TRUE(fs::exists(run / "euler_angles.png"));
  ASSERT_TRUE(fs::exists(run / "model.ply"));
  ASSERT_TRUE(fs::exists(run / "model.png"));
  const CommandResult r = RunNcslam(args + " --no-plot --no-recon --max-frames 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(run / "euler_angles.png"));
  EXPECT_FALSE(fs::exists(run / "model.ply"));
  EXPECT_FALSE(fs::exists(run / "model.png"));
  EXPECT_FALSE(Contains(r.stdout_only, "euler_angles.png")) << r.stdout_only;
  EXPECT_EQ(io::ReadPoseDirectory(run / "ob_in_cam").size(), 5u);
  EXPECT_TRUE(Contains(test::ReadFile(run / "run.yaml"), "frames: 5"));
}

// A run killed in the middle: run.yaml says it did not finish, and every pose file there is
// whole (each is written under a temporary name and renamed).
TEST_F(TrackReliabilityTest, AKilledRunLeavesCompleteFilesAndSaysSo) {
  TempDir dir;
  const fs::path seq = dir / "long";
  const CommandResult g = RunNcslam("generate --preset demo --frames 60 --out " + seq.string());
  ASSERT_EQ(g.exit_code, 0) << g.output;
  const fs::path run = dir / "run";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(NCSLAM_BINARY, NCSLAM_BINARY, "track", "--no-trfe", "--draw-axes", "--data", seq.c_str(),
          "--out", run.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(run / "ob_in_cam" / "000005.txt") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  EXPECT_TRUE(Contains(test::ReadFile(run / "run.yaml"), "state: running"));
  const io::PoseMap poses = io::ReadPoseDirectory(run / "ob_in_cam");  // throws on a torn file
  EXPECT_GE(poses.size(), 6u);
  EXPECT_LT(poses.size(), 60u);
}

}  // namespace
}  // namespace ncslam
