#include "ncslam/sim/generate_sequence.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "ncslam/io/camera_io.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/sequence_meta.h"
#include "ncslam/io/symmetry_io.h"
#include "ncslam/sim/mesh_model_loader.h"
#include "ncslam/sim/presets.h"
#include "tests/file_test_util.h"

namespace ncslam::sim {
namespace {

namespace fs = std::filesystem;

GenerateOptions SmallDemo(const fs::path& out, unsigned seed) {
  GenerateOptions options;
  options.preset = "demo";
  options.out = out;
  options.frames = 4;
  options.width = 160;
  options.height = 120;
  options.seed = seed;
  return options;
}

TEST(GenerateSequence, WritesTheSequenceFormat) {
  test::TempDir dir;
  int progress_calls = 0;
  GenerateOptions options = SmallDemo(dir.path(), 1);
  options.progress = [&](int done, int total) {
    ++progress_calls;
    EXPECT_EQ(total, 4);
    EXPECT_EQ(done, progress_calls);
  };
  const GenerateSummary summary = GenerateSequence(options);
  EXPECT_EQ(summary.frames, 4);
  EXPECT_EQ(progress_calls, 4);
  EXPECT_EQ(summary.model, "gaofen");
  for (int k = 0; k < 4; ++k) {
    const std::string stem = io::PoseFileName(k).substr(0, 6);
    const cv::Mat rgb = cv::imread((dir / "rgb" / (stem + ".png")).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat depth =
        cv::imread((dir / "depth" / (stem + ".png")).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat mask =
        cv::imread((dir / "masks" / (stem + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    ASSERT_EQ(depth.type(), CV_16UC1);
    ASSERT_EQ(mask.type(), CV_8UC1);
    EXPECT_EQ(rgb.cols, 160);
    EXPECT_EQ(rgb.rows, 120);
    EXPECT_GT(cv::countNonZero(mask), 100);
    // Depth values lie around the preset's range (11 -> 9 m, object radius a few metres).
    double min_depth, max_depth;
    cv::minMaxLoc(depth, &min_depth, &max_depth, nullptr, nullptr, mask);
    const io::SequenceMeta meta = io::ReadSequenceMeta(dir / "meta.yaml");
    EXPECT_GT(max_depth * meta.depth_scale, 5.0);
    EXPECT_LT(max_depth * meta.depth_scale, 18.0);
  }
  const io::SequenceMeta meta = io::ReadSequenceMeta(dir / "meta.yaml");
  EXPECT_EQ(meta.preset.value_or(""), "demo");
  EXPECT_EQ(meta.sensor.value_or(""), "auto");
  EXPECT_EQ(meta.seed.value_or(0), 1u);
  EXPECT_EQ(io::ReadPoseDirectory(dir / "ob_in_cam").size(), 4u);
  EXPECT_GT(io::ReadCameraIntrinsics(dir / "cam_K.txt")(0, 0), 100.0);
  EXPECT_GT(io::ReadMesh(dir / "model" / "mesh.ply").NumTriangles(), 100);
  EXPECT_EQ(io::ReadSymmetries(dir / "model" / "symmetries.txt").size(), 1u);
  EXPECT_NE(test::ReadFile(dir / "frame_info.txt").find("# frame"), std::string::npos);
}

// Generating into an existing sequence replaces it: no frame of the earlier, longer sequence is
// left beside the new meta.yaml; files that are not frames stay.
TEST(GenerateSequence, RegeneratingReplacesTheEarlierFrames) {
  test::TempDir dir;
  GenerateOptions options = SmallDemo(dir.path(), 1);
  GenerateSequence(options);
  test::WriteFile(dir / "rgb" / "README.txt", "notes of the user");
  options.frames = 2;
  GenerateSequence(options);
  for (const char* folder : {"rgb", "depth", "ob_in_cam"}) {
    int frames = 0;
    for (const auto& entry : fs::directory_iterator(dir / folder)) {
      frames += entry.path().filename().string().rfind("00000", 0) == 0 ? 1 : 0;
    }
    EXPECT_EQ(frames, 2) << folder;
  }
  EXPECT_TRUE(fs::exists(dir / "rgb" / "README.txt"));
  EXPECT_EQ(io::ReadPoseDirectory(dir / "ob_in_cam").size(), 2u);
}

TEST(GenerateSequence, SameSeedGivesByteIdenticalFiles) {
  test::TempDir a, b, c;
  GenerateSequence(SmallDemo(a.path(), 7));
  GenerateSequence(SmallDemo(b.path(), 7));
  GenerateSequence(SmallDemo(c.path(), 8));
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a.path());
    EXPECT_EQ(test::ReadFile(entry.path()), test::ReadFile(b.path() / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 15);
  EXPECT_NE(test::ReadFile(a / "rgb/000001.png"), test::ReadFile(c / "rgb/000001.png"));
}

TEST(GenerateSequence, EveryPresetGenerates) {
  for (const Preset& preset : Presets()) {
    test::TempDir dir;
    GenerateOptions options = SmallDemo(dir.path(), 2);
    options.preset = preset.name;
    options.frames = 2;
    const GenerateSummary s = GenerateSequence(options);
    EXPECT_EQ(s.frames, 2) << preset.name;
    EXPECT_GE(65535.0 * s.depth_scale, preset.trajectory.start_range) << preset.name;
  }
}

TEST(GenerateSequence, DepthScaleFitsTheRange) {
  EXPECT_EQ(ChooseDepthScale(20.0), 0.0005);
  EXPECT_EQ(ChooseDepthScale(50.0), 0.001);
  EXPECT_EQ(ChooseDepthScale(100.0), 0.002);  // 100 m must be representable
  EXPECT_GE(65535.0 * ChooseDepthScale(100.0), 100.0);
}

// A box of half extents (x, y, z) as a Wavefront OBJ.
std::string BoxObj(double x, double y, double z) {
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    const int sx = (i == 1 || i == 2 || i == 5 || i == 6) ? 1 : -1;
    const int sy = (i == 2 || i == 3 || i == 6 || i == 7) ? 1 : -1;
    obj += "v " + std::to_string(sx * x) + " " + std::to_string(sy * y) + " " +
           std::to_string(i < 4 ? -z : z) + "\n";
  }
  return obj +
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\n"
         "f 3 8 7\nf 4 1 5\nf 4 5 8\n";
}

TEST(GenerateSequence, RendersAMeshFile) {
  test::TempDir dir;
  test::WriteFile(dir / "box.obj", BoxObj(1, 1, 1));  // a 2 m box
  GenerateOptions options = SmallDemo(dir / "seq", 1);
  options.mesh = dir / "box.obj";
  options.mesh_scale = 0.5;
  options.frames = 1;
  const GenerateSummary s = GenerateSequence(options);
  EXPECT_EQ(s.model, "box");
  const io::Mesh written = io::ReadMesh(dir / "seq" / "model" / "mesh.ply");
  EXPECT_NEAR(written.vertices.col(0).maxCoeff(), 0.5, 1e-6);  // scaled and centred
}

// --mesh-axes puts the file's axes into the body frame: a box long along file z, labelled
// "+z,-x", is long along body X; its ground truth is then in that frame.
TEST(GenerateSequence, MeshAxesTurnTheFileIntoTheBodyFrame) {
  test::TempDir dir;
  test::WriteFile(dir / "long.obj", BoxObj(1, 1, 3));
  GenerateOptions options = SmallDemo(dir / "seq", 1);
  options.mesh = dir / "long.obj";
  options.mesh_axes = "+z,-x";
  options.frames = 1;
  GenerateSequence(options);
  const io::Mesh written = io::ReadMesh(dir / "seq" / "model" / "mesh.ply");
  EXPECT_NEAR(written.vertices.col(0).maxCoeff(), 3.0, 1e-6);
  EXPECT_NEAR(written.vertices.col(1).maxCoeff(), 1.0, 1e-6);
  const Eigen::Matrix3d R = ParseMeshAxes("+z,-x");
  EXPECT_TRUE(R.isApprox((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  for (const std::string bad : {"+z", "+z,+z", "z,x", "+z,-w", "+z,-x,+y"}) {
    EXPECT_THROW(ParseMeshAxes(bad), std::invalid_argument) << bad;
  }
}

TEST(GenerateSequence, BadInputsAreClearErrors) {
  test::TempDir dir;
  GenerateOptions options = SmallDemo(dir.path(), 1);
  options.preset = "voyager";
  EXPECT_NE(test::ErrorOf([&] { GenerateSequence(options); }).find("unknown preset 'voyager'"),
            std::string::npos);
  options = SmallDemo(dir.path(), 1);
  options.mesh = dir / "missing.glb";
  EXPECT_NE(test::ErrorOf([&] { GenerateSequence(options); }).find("missing.glb"),
            std::string::npos);
  test::WriteFile(dir / "corrupt.obj", "this is not a mesh\n\x01\x02");
  options.mesh = dir / "corrupt.obj";
  EXPECT_NE(test::ErrorOf([&] { GenerateSequence(options); }).find("corrupt.obj"),
            std::string::npos);
  options = SmallDemo(dir.path(), 1);
  options.frames = 0;
  EXPECT_THROW(GenerateSequence(options), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::sim
