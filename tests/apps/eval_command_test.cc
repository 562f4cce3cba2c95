// `ncslam eval` end to end: hand-made ground truth and estimates in a temp directory, the
// binary run as a user would, its table, JSON and errors checked.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <regex>
#include <sstream>
#include <string>

#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

using test::Contains;
using test::TempDir;
using test::WriteFile;

constexpr double kDeg = M_PI / 180.0;

std::string PoseText(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (int r = 0; r < 3; ++r)
    out << R(r, 0) << " " << R(r, 1) << " " << R(r, 2) << " " << t(r) << "\n";
  out << "0 0 0 1\n";
  return out.str();
}

// Ground truth for frames 0-3: no rotation, 5 m ahead. The estimate, in the target's frame, is
// exact at frame 0, 0.1 m off sideways at frame 1 (E_T = 0.02), rotated 10 degrees at frame 2,
// missing at frame 3, and has an extra frame 9 that has no ground truth. So E_T = 0.02 / 3,
// E_R = 10 / 3 degrees, E_P = E_T + (10 degrees in radians) / 3.
class EvalCommandTest : public ::testing::Test {
 protected:
  struct SE3Like {
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
  };

  void SetUp() override {
    const Eigen::Vector3d t(0.0, 0.0, 5.0);
    for (const char* name : {"000000.txt", "000001.txt", "000002.txt", "000003.txt"}) {
      WriteFile(seq() / "ob_in_cam" / name, PoseText(Eigen::Matrix3d::Identity(), t));
    }
    WriteEstimate({Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()});
  }

  // Writes the estimates composed with a constant T_obj_srf (identity: the estimate is in the
  // target's frame; anything else: the tracker's own frame, for first-frame alignment).
  void WriteEstimate(const SE3Like& T_obj_srf) {
    const Eigen::Vector3d t(0.0, 0.0, 5.0);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d Rz10 = Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitZ()).matrix();
    const SE3Like T_cam_obj[] = {{I, t}, {I, t + Eigen::Vector3d(0.0, 0.1, 0.0)}, {Rz10, t}};
    for (int k = 0; k < 3; ++k) {
      WriteFile(
          run() / "ob_in_cam" / ("00000" + std::to_string(k) + ".txt"),
          PoseText(T_cam_obj[k].R * T_obj_srf.R, T_cam_obj[k].R * T_obj_srf.t + T_cam_obj[k].t));
    }
    WriteFile(run() / "ob_in_cam" / "000009.txt", PoseText(I, t));
  }

  std::filesystem::path seq() const { return dir_ / "seq"; }
  std::filesystem::path run() const { return dir_ / "run"; }
  std::string Dirs() const { return "--gt " + seq().string() + " --est " + run().string(); }

  TempDir dir_;
  const double e_t_ = 0.02 / 3.0;
  const double e_r_deg_ = 10.0 / 3.0;
  const double e_p_ = 0.02 / 3.0 + 10.0 * kDeg / 3.0;
};

TEST_F(EvalCommandTest, PrintsALabelledTable) {
  const CommandResult result = RunNcslam("eval " + Dirs());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(Contains(result.output, "alignment       first-frame"));
  EXPECT_TRUE(Contains(result.output, "frames scored   3 of 4 ground-truth frames"));
  EXPECT_TRUE(Contains(result.output, "frames missing  1: 3"));
  EXPECT_TRUE(Contains(result.output, "ignored         1 estimates"));
  EXPECT_TRUE(Contains(result.output, "E_T             0.006667"));
  EXPECT_TRUE(Contains(result.output, "E_R             3.3333 deg"));
  EXPECT_TRUE(Contains(result.output, "E_P             0.064844"));
  EXPECT_FALSE(Contains(result.output, "chamfer"));
}

TEST_F(EvalCommandTest, JsonIsOneObjectWithTheScores) {
  for (const char* align : {"trf", "first-frame"}) {
    const CommandResult result = RunNcslam("eval " + Dirs() + " --json --align " + align);
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const std::string& json = result.stdout_only;
    ASSERT_FALSE(json.empty());
    EXPECT_EQ(json.front(), '{');
    EXPECT_EQ(json.substr(json.size() - 2), "}\n");
    EXPECT_EQ(json.find('\n'), json.size() - 1) << "more than one line: " << json;
    EXPECT_TRUE(Contains(json, std::string("\"align\": \"") + align + "\""));
    EXPECT_NEAR(JsonNumber(json, "E_T"), e_t_, 1e-12);
    EXPECT_NEAR(JsonNumber(json, "E_R_deg"), e_r_deg_, 1e-9);
    EXPECT_NEAR(JsonNumber(json, "E_P"), e_p_, 1e-12);
    EXPECT_EQ(JsonNumber(json, "frames"), 3.0);
    EXPECT_EQ(JsonNumber(json, "missing"), 1.0);
    EXPECT_TRUE(Contains(json, "\"missing_frames\": [3]"));
    EXPECT_FALSE(Contains(json, "chamfer"));
  }
}

TEST_F(EvalCommandTest, FirstFrameAlignmentRemovesTheTrackerFrame) {
  // The estimate in a tracker frame rotated 90 degrees and shifted from the target's frame.
  WriteEstimate({Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix(),
                 Eigen::Vector3d(0.3, -0.2, 0.1)});
  const CommandResult aligned = RunNcslam("eval " + Dirs() + " --json --align first-frame");
  ASSERT_EQ(aligned.exit_code, 0) << aligned.output;
  EXPECT_NEAR(JsonNumber(aligned.stdout_only, "E_T"), e_t_, 1e-12);
  EXPECT_NEAR(JsonNumber(aligned.stdout_only, "E_R_deg"), e_r_deg_, 1e-9);
  const CommandResult direct = RunNcslam("eval " + Dirs() + " --json --align trf");
  ASSERT_EQ(direct.exit_code, 0) << direct.output;
  EXPECT_GT(JsonNumber(direct.stdout_only, "E_R_deg"), 80.0);
}

TEST_F(EvalCommandTest, ChamferWithMeshes) {
  const std::string cube =
      "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
      "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  WriteFile(seq() / "model" / "cube.obj", cube);
  WriteFile(run() / "model.obj", cube);
  const std::string meshes = " --gt-mesh " + (seq() / "model" / "cube.obj").string() +
                             " --est-mesh " + (run() / "model.obj").string();
  const CommandResult json = RunNcslam("eval " + Dirs() + meshes + " --json --spacing-mm 20");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  EXPECT_EQ(JsonNumber(json.stdout_only, "chamfer_cm"), 0.0);
  EXPECT_EQ(JsonNumber(json.stdout_only, "chamfer_rel"), 0.0);
  EXPECT_EQ(JsonNumber(json.stdout_only, "chamfer_spacing_mm"), 20.0);
  const CommandResult table = RunNcslam("eval " + Dirs() + meshes + " --spacing-mm 20");
  EXPECT_TRUE(Contains(table.output, "chamfer         0.0000 cm"));

  const CommandResult capped = RunNcslam("eval " + Dirs() + meshes + " --max-samples 1000");
  ASSERT_EQ(capped.exit_code, 0) << capped.output;
  EXPECT_TRUE(Contains(capped.output, "warning: " + (seq() / "model" / "cube.obj").string()));

  const CommandResult one_mesh =
      RunNcslam("eval " + Dirs() + " --gt-mesh " + (run() / "model.obj").string());
  EXPECT_NE(one_mesh.exit_code, 0);
  EXPECT_TRUE(Contains(one_mesh.output, "--est-mesh")) << one_mesh.output;
}

TEST_F(EvalCommandTest, MalformedPoseFileIsAnErrorNamingIt) {
  const std::filesystem::path bad = run() / "ob_in_cam" / "000001.txt";
  WriteFile(bad, "1 0 0 0\n0 1 0 nan\n0 0 1 5\n0 0 0 1\n");
  const CommandResult result = RunNcslam("eval " + Dirs());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.output, "ncslam: error: " + bad.string()));
  EXPECT_TRUE(Contains(result.output, "non-finite"));
  EXPECT_TRUE(result.stdout_only.empty()) << result.stdout_only;

  WriteFile(bad, "1 0 0 0\n0 1 0 0\n0 0 1 5\n");
  EXPECT_TRUE(Contains(RunNcslam("eval " + Dirs()).output, "expected 16 numbers"));
}

TEST_F(EvalCommandTest, MissingDirectoriesAndBadOptionsAreErrors) {
  const std::string absent = (dir_.path() / "absent").string();
  CommandResult result = RunNcslam("eval --gt " + absent + " --est " + run().string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_TRUE(Contains(result.output, absent));

  std::filesystem::create_directories(dir_.path() / "empty_run");
  result =
      RunNcslam("eval --gt " + seq().string() + " --est " + (dir_.path() / "empty_run").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.output, "no ob_in_cam/ directory"));

  result = RunNcslam("eval " + Dirs() + " --align icp");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_TRUE(Contains(result.output, "icp"));

  result = RunNcslam("eval --est " + run().string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_TRUE(Contains(result.output, "--gt"));
}

TEST(EvalCommandHelpTest, HelpExplainsTheOptions) {
  const CommandResult result = RunNcslam("eval --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* text : {"--gt", "--est", "--align", "first-frame", "trf", "--gt-mesh",
                           "--est-mesh", "--json", "docs/METRICS.md"}) {
    EXPECT_TRUE(Contains(result.output, text));
  }
}

}  // namespace
}  // namespace ncslam
