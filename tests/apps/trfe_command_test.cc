// `ncslam trfe train | eval | predict` and TRFE inside `ncslam track`, end to end: the binary
// on weights from a tiny training run and on small generated sequences and clouds.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "ncslam/eval/primitive_meshes.h"
#include "ncslam/io/mesh.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/io/ply_writer.h"
#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::TempDir;

class TrfeCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    // A few steps of training: the weights are untrained but real, enough for the plumbing.
    train_ = new CommandResult(RunNcslam(
        "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 1 --epochs 1 --batch 2 "
        "--max-steps 2 --out " +
        Weights()));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete dir_;
  }
  static std::string Weights() { return (dir_->path() / "w.pt").string(); }
  static TempDir* dir_;
  static CommandResult* train_;
};
TempDir* TrfeCommandTest::dir_ = nullptr;
CommandResult* TrfeCommandTest::train_ = nullptr;

// A box as a point cloud with outward normals: three points inside each triangle.
io::Mesh BoxCloud() {
  io::Mesh box = eval::MakeBox(Eigen::Vector3d(2.0, 1.0, 0.5));
  io::Mesh cloud;
  cloud.vertices.resize(3 * box.NumTriangles(), 3);
  cloud.normals.resize(3 * box.NumTriangles(), 3);
  for (int t = 0; t < box.NumTriangles(); ++t) {
    const Eigen::Vector3d a = box.vertices.row(box.triangles(t, 0)),
                          b = box.vertices.row(box.triangles(t, 1)),
                          c = box.vertices.row(box.triangles(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d corners[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {  // inside the triangle, near each corner
      cloud.vertices.row(3 * t + k) =
          (0.6 * corners[k] + 0.2 * corners[(k + 1) % 3] + 0.2 * corners[(k + 2) % 3]).transpose();
      cloud.normals.row(3 * t + k) = n.transpose();
    }
  }
  return cloud;
}

TEST_F(TrfeCommandTest, TrainsWithProgressAndWritesWeights) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  EXPECT_TRUE(Contains(train_->stdout_only, "epoch   1/2 [pretrain]")) << train_->stdout_only;
  EXPECT_TRUE(Contains(train_->stdout_only, "epoch   2/2")) << train_->stdout_only;
  EXPECT_TRUE(Contains(train_->stdout_only, "validation: accuracy")) << train_->stdout_only;
  EXPECT_TRUE(Contains(train_->stdout_only, "direction head")) << train_->stdout_only;
  EXPECT_FALSE(Contains(train_->stdout_only, "flip views")) << train_->stdout_only;
  EXPECT_TRUE(fs::exists(Weights()));
}

// The ablation flags reach the network that is trained (its description is printed first).
TEST_F(TrfeCommandTest, AblationFlagsChangeTheTrainedNetwork) {
  TempDir tmp;
  const std::string tiny =
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --out " +
      (tmp / "a.pt").string();
  CommandResult r = RunNcslam(tiny + " --no-direction-head --no-two-stage");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "one shared regressor, X/Y output,")) << r.stdout_only;
  EXPECT_FALSE(Contains(r.stdout_only, "direction head")) << r.stdout_only;
  r = RunNcslam(tiny + " --flip-views");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "with flip views")) << r.stdout_only;
  // The weights record it: eval and predict then combine four views by default.
  CommandResult e =
      RunNcslam("trfe eval --shapes 1 --clouds 1 --weights " + (tmp / "a.pt").string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_TRUE(Contains(e.stdout_only, "with flip views; 4 views")) << e.stdout_only;
  r = RunNcslam(tiny + " --flip-views --raw-frame");  // the flips are of the principal axes
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "raw input frame")) << r.stdout_only;
  EXPECT_FALSE(Contains(r.stdout_only, "flip views")) << r.stdout_only;
  // The face-aligned frame and the Z decision are the defaults; the old flags still run.
  for (const char* flags : {"", " --face-aligned-frame --z-direction"}) {
    r = RunNcslam(tiny + flags);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(Contains(r.stdout_only, "face-aligned principal-axes input frame"))
        << r.stdout_only;
    EXPECT_TRUE(Contains(r.stdout_only, "direction head (X, Y, Z)")) << r.stdout_only;
  }
  r = RunNcslam(tiny + " --principal-axes-frame --no-z-direction");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(Contains(r.stdout_only, "face-aligned")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "principal-axes input frame")) << r.stdout_only;
  EXPECT_FALSE(Contains(r.stdout_only, "(X, Y, Z)")) << r.stdout_only;
  r = RunNcslam(tiny + " --face-aligned-frame --raw-frame");  // it turns the principal axes
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--raw-frame excludes --face-aligned-frame")) << r.output;
  r = RunNcslam(tiny + " --z-direction --no-z-direction");
  EXPECT_NE(r.exit_code, 0);
  r = RunNcslam(tiny + " --keypoints 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, ", 4 keypoints")) << r.stdout_only;
  r = RunNcslam(tiny + " --quaternion");  // a quaternion has no axes to give directions to
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "quaternion output,")) << r.stdout_only;
  EXPECT_FALSE(Contains(r.stdout_only, "direction head")) << r.stdout_only;
}

TEST_F(TrfeCommandTest, EvalPrintsTheTableWithThePcaBaseline) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  const CommandResult r = RunNcslam("trfe eval --shapes 2 --clouds 1 --weights " + Weights());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"nosym", "twofold", "axial", "square", "lines", "PCA baseline", "w.pt",
                           "8 test clouds", "; 1 view"}) {
    EXPECT_TRUE(Contains(r.stdout_only, text)) << text << "\n" << r.stdout_only;
  }
  // Each row has its own scores: the network's row is not the baseline's.
  std::string net_row, pca_row;
  std::istringstream lines(r.stdout_only);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() < 40 || !Contains(line, " / ")) continue;  // the table's rows only
    if (Contains(line, "w.pt")) net_row = line.substr(29);
    if (line.rfind("PCA baseline", 0) == 0) pca_row = line.substr(29);
  }
  ASSERT_FALSE(net_row.empty()) << r.stdout_only;
  ASSERT_FALSE(pca_row.empty()) << r.stdout_only;
  EXPECT_NE(net_row, pca_row) << r.stdout_only;
  // --per-cloud lists every cloud of every row.
  TempDir tmp;
  const fs::path csv = tmp / "clouds.csv";
  const CommandResult listed = RunNcslam("trfe eval --shapes 2 --clouds 1 --per-cloud " +
                                         csv.string() + " --weights " + Weights());
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  std::ifstream in(csv);
  std::vector<std::string> csv_lines;
  for (std::string line; std::getline(in, line);) csv_lines.push_back(line);
  ASSERT_EQ(csv_lines.size(), 1u + 2 * 8) << listed.output;  // header, network's, baseline's
  EXPECT_TRUE(Contains(csv_lines[0], "shape,category,correct_category,error_deg")) << csv_lines[0];
  EXPECT_TRUE(Contains(csv_lines[0],
                       ",x_reversed,y_reversed,z_reversed,half_turn_defect_x,"
                       "half_turn_defect_y,half_turn_defect_z"))
      << csv_lines[0];
  // A nosym cloud says of each axis whether it came out reversed, and every cloud how visible
  // each half turn is on its shape: a nosym shape has no half turn as a symmetry (>= 0.7), a
  // square prism all three.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(csv_lines[1], m,
                                std::regex(",[01],[01],[01],([0-9.]+),([0-9.]+),([0-9.]+)$")))
      << csv_lines[1];
  for (int k = 1; k <= 3; ++k) EXPECT_GT(std::stod(m[k].str()), 0.7) << csv_lines[1];
  ASSERT_TRUE(std::regex_search(csv_lines[16], m, std::regex(",,,([0-9.]+),([0-9.]+),([0-9.]+)$")))
      << csv_lines[16];
  for (int k = 1; k <= 3; ++k) EXPECT_LT(std::stod(m[k].str()), 0.7) << csv_lines[16];
  EXPECT_TRUE(Contains(csv_lines[1], "w.pt\",random_nosym_")) << csv_lines[1];
  EXPECT_TRUE(Contains(csv_lines[16], "\"PCA baseline\",random_square_")) << csv_lines[16];
  EXPECT_TRUE(Contains(csv_lines[16], ",-1.0000,-1.0000,,,,")) << csv_lines[16];
  const CommandResult unwritable = RunNcslam(
      "trfe eval --shapes 1 --clouds 1 --per-cloud /nonexistent/dir/c.csv --weights " + Weights());
  EXPECT_NE(unwritable.exit_code, 0);
  EXPECT_TRUE(Contains(unwritable.output, "/nonexistent/dir/c.csv")) << unwritable.output;
  // --views overrides the weights' default.
  const CommandResult two =
      RunNcslam("trfe eval --shapes 1 --clouds 1 --views 2 --weights " + Weights());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_TRUE(Contains(two.stdout_only, "; 2 views\n")) << two.stdout_only;
  EXPECT_NE(RunNcslam("trfe eval --views 5 --weights " + Weights()).exit_code, 0);
}

// A held-out family: trained without it, scored on it alone.
TEST_F(TrfeCommandTest, FamiliesAreHeldOutOfTrainingAndScoredAlone) {
  TempDir tmp;
  const CommandResult trained = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --hold-out-family hex_bus --telescope-share 0.5 --out " +
      (tmp / "h.pt").string());
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  EXPECT_TRUE(Contains(trained.stdout_only, "50% of the nosym shapes telescopes, without hex_bus"))
      << trained.stdout_only;
  const CommandResult r =
      RunNcslam("trfe eval --shapes 2 --clouds 1 --family hex_bus --per-cloud " +
                (tmp / "c.csv").string() + " --weights " + (tmp / "h.pt").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Hexagonal buses are nosym and twofold shapes: 4 clouds, the other columns empty.
  EXPECT_TRUE(Contains(r.stdout_only, "only hex_bus")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "(4 test clouds")) << r.stdout_only;
  std::ifstream in(tmp / "c.csv");
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (Contains(line, "h.pt\"")) {
      ++rows;
      EXPECT_TRUE(Contains(line, ",nosym,") || Contains(line, ",twofold,")) << line;
    }
  }
  EXPECT_EQ(rows, 4);
  const CommandResult unknown =
      RunNcslam("trfe eval --shapes 1 --clouds 1 --family dish --weights " + Weights());
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_TRUE(Contains(unknown.output, "unknown shape family 'dish'")) << unknown.output;
  EXPECT_TRUE(Contains(unknown.output, "telescope, box_bus, hex_bus")) << unknown.output;
}

// The part loss: the network gets a part head, the training log its loss, and `trfe eval`
// scores the head on the test clouds' centres.
TEST_F(TrfeCommandTest, TrainsAPartHeadAndEvalScoresIt) {
  TempDir tmp;
  const CommandResult trained = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 1 --epochs 1 --batch 2 "
      "--max-steps 1 --part-weight 0.5 --part-pooling --out " +
      (tmp / "p.pt").string());
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  EXPECT_TRUE(Contains(trained.stdout_only, "part head (7 parts, pooled)")) << trained.stdout_only;
  EXPECT_TRUE(Contains(trained.stdout_only, ", parts ")) << trained.stdout_only;
  const CommandResult r = RunNcslam("trfe eval --shapes 1 --clouds 1 --weights " +
                                    (tmp / "p.pt").string() + " --weights " + Weights());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Only the file with a part head is scored; a telescope's door is among the test parts.
  EXPECT_TRUE(Contains(r.stdout_only, "Part head of " + (tmp / "p.pt").string())) << r.stdout_only;
  EXPECT_FALSE(Contains(r.stdout_only, "Part head of " + Weights())) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "solar_panel     recall")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "body            recall")) << r.stdout_only;
  // predict names each centre's part and writes the centres coloured by it: each a point of the
  // cloud as given (its frame and units, not the network's normalised one).
  const io::Mesh box = BoxCloud();
  io::WritePly(tmp / "cloud.ply", box);
  const CommandResult predicted =
      RunNcslam("trfe predict --weights " + (tmp / "p.pt").string() + " --cloud " +
                (tmp / "cloud.ply").string() + " --parts-out " + (tmp / "parts.ply").string());
  ASSERT_EQ(predicted.exit_code, 0) << predicted.output;
  EXPECT_TRUE(Contains(predicted.stdout_only, "what the part head names the network's 256 centres"))
      << predicted.stdout_only;
  const io::Mesh parts = io::ReadMesh(tmp / "parts.ply");
  ASSERT_EQ(parts.NumVertices(), 256);
  EXPECT_TRUE(parts.HasColors());
  for (int i = 0; i < parts.NumVertices(); ++i) {
    const double nearest =
        (box.vertices.rowwise() - parts.vertices.row(i)).rowwise().norm().minCoeff();
    ASSERT_LT(nearest, 1e-5) << "centre " << i << " is no point of the cloud";
  }
  const CommandResult headless =
      RunNcslam("trfe predict --weights " + Weights() + " --cloud " + (tmp / "cloud.ply").string() +
                " --parts-out " + (tmp / "none.ply").string());
  EXPECT_NE(headless.exit_code, 0);
  EXPECT_TRUE(Contains(headless.output, "--parts-out needs weights with a part head"))
      << headless.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "none.ply"));
  const CommandResult bad =
      RunNcslam("trfe train --part-weight -1 --out " + (tmp / "x.pt").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.output, "--part-weight")) << bad.output;
  const CommandResult no_head =
      RunNcslam("trfe train --part-pooling --out " + (tmp / "y.pt").string());
  EXPECT_NE(no_head.exit_code, 0);
  EXPECT_TRUE(Contains(no_head.output, "--part-pooling needs the part head")) << no_head.output;
}

// Clouds rendered as the tracker sees them, for training and for the test table.
TEST_F(TrfeCommandTest, TrainsAndScoresOnRenderedClouds) {
  TempDir tmp;
  const CommandResult trained = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --rendered-share 0.5 --rendered-clouds 1 --out " +
      (tmp / "r.pt").string());
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  EXPECT_TRUE(Contains(trained.stdout_only, "rendered clouds: 1 per training shape, 50%"))
      << trained.stdout_only;
  EXPECT_TRUE(Contains(trained.output, "render: 8/8 (100%)")) << trained.output;
  const CommandResult r =
      RunNcslam("trfe eval --shapes 1 --clouds 1 --rendered --weights " + (tmp / "r.pt").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "rendered through the sensors")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "(4 test clouds")) << r.stdout_only;
  // Rendered clouds are not augmented; asking for both is an error, as is a share above 1.
  const CommandResult both =
      RunNcslam("trfe eval --shapes 1 --clouds 1 --rendered --augment --weights " + Weights());
  EXPECT_NE(both.exit_code, 0);
  EXPECT_TRUE(Contains(both.output, "--augment")) << both.output;
  const CommandResult share =
      RunNcslam("trfe train --rendered-share 2 --out " + (tmp / "x.pt").string());
  EXPECT_NE(share.exit_code, 0);
  EXPECT_TRUE(Contains(share.output, "--rendered-share")) << share.output;
}

TEST_F(TrfeCommandTest, PredictsOnACloudWithNormalsAndOnAMesh) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  io::WritePly(tmp / "cloud.ply", BoxCloud());
  io::WritePly(tmp / "mesh.ply", eval::MakeBox(Eigen::Vector3d(2.0, 1.0, 0.5)));
  for (const char* file : {"cloud.ply", "mesh.ply"}) {
    const CommandResult r =
        RunNcslam("trfe predict --weights " + Weights() + " --cloud " + (tmp / file).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* text :
         {"category", "confidence", "directions", "X (payload)", "R_cloud_trf", "ms", "1 view)"}) {
      EXPECT_TRUE(Contains(r.stdout_only, text)) << text << "\n" << r.stdout_only;
    }
  }
  const CommandResult two = RunNcslam("trfe predict --views 2 --weights " + Weights() +
                                      " --cloud " + (tmp / "cloud.ply").string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_TRUE(Contains(two.stdout_only, "2 views")) << two.stdout_only;
  // --threads changes the speed, not the answer.
  const auto axes = [](const std::string& out) {
    std::istringstream lines(out);
    std::string text;
    for (std::string line; std::getline(lines, line);) {
      if (Contains(line, "X (payload)") || Contains(line, "category")) text += line + "\n";
    }
    return text;
  };
  const std::string cloud = (tmp / "cloud.ply").string();
  const CommandResult all = RunNcslam("trfe predict --weights " + Weights() + " --cloud " + cloud);
  const CommandResult one =
      RunNcslam("trfe predict --threads 1 --weights " + Weights() + " --cloud " + cloud);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_FALSE(axes(one.stdout_only).empty()) << one.stdout_only;
  EXPECT_EQ(axes(one.stdout_only), axes(all.stdout_only));
  EXPECT_NE(
      RunNcslam("trfe predict --threads -1 --weights " + Weights() + " --cloud " + cloud).exit_code,
      0);
}

// `trfe fit-origin` fits the learned origin on rendered clouds, prints the origin table and
// writes weights that carry it: predict then reports the origin. Bad values are clear errors.
TEST_F(TrfeCommandTest, FitsTheLearnedOriginAndPredictReportsIt) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  const std::string out = (tmp / "o.pt").string();
  const CommandResult r = RunNcslam(
      "trfe fit-origin --shapes 2 --clouds 1 --test-shapes 1 "
      "--test-clouds 1 --weights " +
      Weights() + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"Origin error on 4 rendered test clouds", "learned centred", "nosym",
                           "square", "render training clouds: 8/8 (100%)", "written to"}) {
    EXPECT_TRUE(Contains(r.output, text)) << text << "\n" << r.output;
  }
  io::WritePly(tmp / "cloud.ply", BoxCloud());
  const CommandResult with =
      RunNcslam("trfe predict --weights " + out + " --cloud " + (tmp / "cloud.ply").string());
  ASSERT_EQ(with.exit_code, 0) << with.output;
  EXPECT_TRUE(Contains(with.stdout_only, "(learned: the whole target's surface centroid)"))
      << with.stdout_only;
  const CommandResult without =
      RunNcslam("trfe predict --weights " + Weights() + " --cloud " + (tmp / "cloud.ply").string());
  EXPECT_FALSE(Contains(without.stdout_only, "learned")) << without.stdout_only;
  // With trfe.learned_origin the tracker takes its origin from such weights; run.yaml says so.
  CommandResult run =
      RunNcslam("generate --preset demo --frames 12 --out " + (tmp / "seq").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ofstream(tmp / "learned.yaml") << "trfe: {learned_origin: true}\n";
  run = RunNcslam("track --no-plot --no-recon --trfe-weights " + out + " --config " +
                  (tmp / "learned.yaml").string() + " --data " + (tmp / "seq").string() +
                  " --out " + (tmp / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string yaml = test::ReadFile(tmp / "run" / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "  origin: \"learned origin of the merged keyframe cloud")) << yaml;
  EXPECT_TRUE(Contains(yaml, "learned_origin: true")) << yaml;
  // Fitting again prints the origin the file had beside the new one.
  const CommandResult again =
      RunNcslam("trfe fit-origin --shapes 1 --clouds 1 --test-shapes 1 --test-clouds 1 --weights " +
                out + " --out " + (tmp / "o2.pt").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(Contains(again.stdout_only, "The learned origin the file had")) << again.output;
  EXPECT_NE(
      RunNcslam("trfe fit-origin --lambda 0 --weights " + Weights() + " --out " + out).exit_code,
      0);
  const CommandResult missing =
      RunNcslam("trfe fit-origin --weights " + (tmp / "absent.pt").string() + " --out " + out);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(Contains(missing.output, "absent.pt")) << missing.output;
}

// trfe.views: the tracker combines that many input views per prediction; run.yaml names the
// network and its views. Views outside 0..4 are refused before the run, naming the key.
TEST_F(TrfeCommandTest, TrackCombinesTheConfiguredViews) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  CommandResult run =
      RunNcslam("generate --preset demo --frames 12 --out " + (tmp / "seq").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto track = [&](const std::string& yaml, const std::string& out) {
    std::ofstream(tmp / "views.yaml") << yaml;
    return RunNcslam("track --no-plot --no-recon --trfe-weights " + Weights() + " --config " +
                     (tmp / "views.yaml").string() + " --data " + (tmp / "seq").string() +
                     " --out " + (tmp / out).string());
  };
  for (const int views : {1, 2}) {
    const std::string out = "run" + std::to_string(views);
    run = track("trfe: {views: " + std::to_string(views) + "}\n", out);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string yaml = test::ReadFile(tmp / out / "run.yaml");
    const std::string expected = views == 1 ? "; 1 view)\"" : "; 2 views)\"";
    EXPECT_TRUE(Contains(yaml, "  network: \"" + Weights())) << yaml;
    EXPECT_TRUE(Contains(yaml, expected)) << expected << "\n" << yaml;
    EXPECT_TRUE(Contains(yaml, "views: " + std::to_string(views))) << yaml;
  }
  run = track("trfe: {views: 5}\n", "run5");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_TRUE(Contains(run.output, "trfe.views")) << run.output;
  // A network without the principal-axes input frame has one view only: the error names the
  // weights file and the key.
  const std::string raw = (tmp / "raw.pt").string();
  run = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --raw-frame --out " +
      raw);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ofstream(tmp / "views.yaml") << "trfe: {views: 2}\n";
  run = RunNcslam("track --no-plot --no-recon --trfe-weights " + raw + " --config " +
                  (tmp / "views.yaml").string() + " --data " + (tmp / "seq").string() + " --out " +
                  (tmp / "raw_run").string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_TRUE(Contains(run.output, raw)) << run.output;
  EXPECT_TRUE(Contains(run.output, "(trfe.views: 2 in the configuration)")) << run.output;
}

// trfe.save_clouds: every prediction's input cloud is written, one PLY per entry of run.yaml's
// history, and `trfe predict` on one gives that prediction again; a later run without the key
// leaves none behind.
TEST_F(TrfeCommandTest, TrackSavesEachPredictionsCloud) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  CommandResult r = RunNcslam("generate --preset demo --frames 12 --out " + (tmp / "seq").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ofstream(tmp / "save.yaml") << "trfe: {save_clouds: true}\n";
  const std::string track = "track --no-plot --no-recon --trfe-weights " + Weights() + " --data " +
                            (tmp / "seq").string() + " --out " + (tmp / "run").string();
  r = RunNcslam(track + " --config " + (tmp / "save.yaml").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string yaml = test::ReadFile(tmp / "run" / "run.yaml");
  std::vector<std::string> confidences, files;  // each history entry's confidence and cloud
  const std::regex entry(
      R"re(- \{after_frame: \d+, .*?, confidence: ([0-9.e-]+),[^\n]*, cloud: "([^"]+)"\})re");
  for (std::sregex_iterator it(yaml.begin(), yaml.end(), entry), end; it != end; ++it) {
    confidences.push_back((*it)[1]);
    files.push_back((*it)[2]);
  }
  ASSERT_GE(confidences.size(), 1u) << yaml;
  for (size_t k = 1; k <= confidences.size() + 1; ++k) {
    const fs::path ply =
        tmp / "run" / "trfe_clouds" / ("prediction_0" + std::to_string(k) + ".ply");
    if (k > confidences.size()) {
      EXPECT_FALSE(fs::exists(ply)) << "one cloud per prediction, no more";
      break;
    }
    EXPECT_EQ(tmp / "run" / files[k - 1], ply) << "run.yaml names each prediction's cloud";
    ASSERT_TRUE(fs::exists(ply)) << ply;
    const io::Mesh cloud = io::ReadMesh(ply);
    EXPECT_TRUE(cloud.IsPointCloud());
    EXPECT_TRUE(cloud.HasNormals());
    EXPECT_GE(cloud.NumVertices(), 64);
    const CommandResult p =
        RunNcslam("trfe predict --weights " + Weights() + " --cloud " + ply.string());
    ASSERT_EQ(p.exit_code, 0) << p.output;
    const double recorded = std::stod(confidences[k - 1]);
    char expected[64];
    std::snprintf(expected, sizeof(expected), "(confidence %.3f;", recorded);
    EXPECT_TRUE(Contains(p.stdout_only, expected))
        << "prediction " << k << " recorded " << recorded << "\n"
        << p.stdout_only;
  }
  r = RunNcslam(track);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(tmp / "run" / "trfe_clouds" / "prediction_01.ply"));
  EXPECT_FALSE(Contains(test::ReadFile(tmp / "run" / "run.yaml"), "cloud: \""))
      << "no cloud files named without trfe.save_clouds";
}

// `trfe ensemble` writes one file of several networks; eval scores it as one row and predict
// uses every member, as --ensemble does for separate files.
TEST_F(TrfeCommandTest, EnsembleFilesAreScoredAndUsedAsOne) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  const std::string ensemble = (tmp / "ens.pt").string();
  CommandResult r = RunNcslam("trfe ensemble --out " + ensemble + " --weights " + Weights() +
                              " --weights " + Weights());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "Ensemble of 2 networks")) << r.stdout_only;
  r = RunNcslam("trfe eval --shapes 1 --clouds 1 --weights " + ensemble);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "ensemble of 2 networks")) << r.stdout_only;
  r = RunNcslam("trfe eval --shapes 1 --clouds 1 --ensemble --weights " + ensemble + " --weights " +
                Weights());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "ensemble of 3 networks")) << r.stdout_only;
  io::WritePly(tmp / "cloud.ply", BoxCloud());
  r = RunNcslam("trfe predict --weights " + ensemble + " --cloud " + (tmp / "cloud.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "ensemble of 2 networks")) << r.stdout_only;
  r = RunNcslam("trfe ensemble --out " + ensemble + " --weights /nonexistent.pt");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "/nonexistent.pt")) << r.output;
}

TEST_F(TrfeCommandTest, BadInputsAreClearErrors) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  CommandResult r = RunNcslam("trfe predict --weights " + Weights() + " --cloud /nonexistent.ply");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "/nonexistent.ply")) << r.output;
  io::Mesh no_normals = BoxCloud();
  no_normals.normals.resize(0, 3);
  io::WritePly(tmp / "bare.ply", no_normals);
  r = RunNcslam("trfe predict --weights " + Weights() + " --cloud " + (tmp / "bare.ply").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "normals")) << r.output;
  test::WriteFile(tmp / "junk.pt", "not a weights file");
  r = RunNcslam("trfe eval --shapes 1 --clouds 1 --weights " + (tmp / "junk.pt").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "junk.pt")) << r.output;
  r = RunNcslam("trfe train --epochs 1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--out")) << r.output;
  // The side crop is a share: outside 0..1 refused by name; inside, the training runs.
  r = RunNcslam("trfe train --side-crop-share 1.5 --out " + (tmp / "s.pt").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--side-crop-share")) << r.output;
  r = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --side-crop-share 1 --out " +
      (tmp / "s.pt").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp / "s.pt"));
  // --width-scale widens every layer (recorded in the weights); outside its range refused.
  r = RunNcslam(
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --width-scale 1.5 --neighbours 4 --out " +
      (tmp / "wide.pt").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "embed 48, group 512x48 -> 256x96, k 4")) << r.stdout_only;
  EXPECT_TRUE(Contains(r.stdout_only, "fused 192, head 192")) << r.stdout_only;
  r = RunNcslam("trfe eval --shapes 1 --clouds 1 --weights " + (tmp / "wide.pt").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "embed 48")) << r.stdout_only;  // read from the file
  r = RunNcslam("trfe train --width-scale 8 --out " + (tmp / "w8.pt").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, "--width-scale")) << r.output;
  // --resume: without a state the training starts at epoch 1 and, complete, leaves none; a
  // state that is not one is named.
  const std::string tiny =
      "trfe train --shapes 2 --validation-shapes 1 --pretrain-epochs 0 --epochs 1 --batch 2 "
      "--max-steps 1 --resume --out " +
      (tmp / "r.pt").string();
  r = RunNcslam(tiny);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "to resume: starting at epoch 1")) << r.stdout_only;
  EXPECT_TRUE(fs::exists(tmp / "r.pt"));
  EXPECT_FALSE(fs::exists(tmp / "r.pt.state"));
  test::WriteFile(tmp / "r.pt.state", "not a training state");
  r = RunNcslam(tiny);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.output, (tmp / "r.pt.state").string())) << r.output;
}

TEST_F(TrfeCommandTest, TrackingReportsTheBodyFrame) {
  ASSERT_EQ(train_->exit_code, 0) << train_->output;
  TempDir tmp;
  CommandResult r = RunNcslam("generate --preset demo --frames 12 --out " + (tmp / "seq").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunNcslam("track --no-plot --trfe-weights " + Weights() + " --data " +
                (tmp / "seq").string() + " --out " + (tmp / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.stdout_only, "TRFE: body frame fused from")) << r.stdout_only;
  std::string yaml = test::ReadFile(tmp / "run" / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "pose_frame: trf")) << yaml;
  EXPECT_TRUE(Contains(yaml, "trfe:\n  state: done")) << yaml;
  EXPECT_TRUE(Contains(yaml, "T_srf_trf:")) << yaml;
  EXPECT_TRUE(Contains(yaml, "direction_confidence: ")) << yaml;
  // The fusion's record: its confidence, the origin's source, every prediction made.
  for (const char* key : {"  confident: ", "  support: ", "  origin: ", "  history:\n    - {"}) {
    EXPECT_TRUE(Contains(yaml, key)) << key << "\n" << yaml;
  }
  const std::string report = test::ReadFile(tmp / "run" / "report.txt");
  EXPECT_TRUE(Contains(report, "trf (estimate scored")) << report;
  // Every prediction's rotation is recorded, and eval scores each against the truth.
  size_t predictions = 0;
  for (size_t at = yaml.find("q_srf_trf: ["); at != std::string::npos;
       at = yaml.find("q_srf_trf: [", at + 1)) {
    ++predictions;
  }
  EXPECT_GE(predictions, 1u) << yaml;
  EXPECT_TRUE(Contains(report, "TRFE predictions, each scored as if the run had kept its frame"))
      << report;
  r = RunNcslam("eval --json --no-observed --align trf --gt " + (tmp / "seq").string() + " --est " +
                (tmp / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  size_t scored = 0;
  for (size_t at = r.stdout_only.find("\"E_R_deg\": "); at != std::string::npos;
       at = r.stdout_only.find("\"E_R_deg\": ", at + 1)) {
    const double e_r = std::stod(r.stdout_only.substr(at + 11));
    EXPECT_GE(e_r, 0.0) << r.stdout_only;
    EXPECT_LE(e_r, 180.0) << r.stdout_only;
    ++scored;
  }
  EXPECT_TRUE(Contains(r.stdout_only, "\"trf_predictions\": [{\"after_frame\": ")) << r.stdout_only;
  EXPECT_EQ(scored, predictions + 1) << r.stdout_only;  // the fused frame's, then each one's
  // model.ply is in the poses' frame (the TRF): moved to the true object frame by the same
  // alignment as the poses it lies on the true model (a model left in the SRF would be off by
  // T_srf_trf, decimetres and tens of degrees).
  r = RunNcslam("eval --json --gt " + (tmp / "seq").string() + " --est " + (tmp / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const size_t at = r.stdout_only.find("\"accuracy_cm\": ");
  ASSERT_NE(at, std::string::npos) << r.stdout_only;
  EXPECT_LT(std::stod(r.stdout_only.substr(at + 15)), 3.0) << r.stdout_only;

  r = RunNcslam("track --no-plot --no-trfe --no-recon --data " + (tmp / "seq").string() +
                " --out " + (tmp / "run2").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  yaml = test::ReadFile(tmp / "run2" / "run.yaml");
  EXPECT_TRUE(Contains(yaml, "pose_frame: srf")) << yaml;
  EXPECT_TRUE(Contains(yaml, "state: not run")) << yaml;
}

}  // namespace
}  // namespace ncslam
