#include "ncslam/recon/reconstructor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>
#include <tuple>
#include <utility>

#include "ncslam/core/key.h"
#include "tests/recon/analytic_views.h"

namespace ncslam::recon {
namespace {

std::vector<SE3> BoxCameras() {
  std::vector<SE3> cameras;
  for (double sx : {1.0, -1.0}) {
    for (double sy : {1.0, -1.0}) {
      cameras.push_back(test::LookAtOrigin(Eigen::Vector3d(sx, 0.8 * sy, 0.6), 3.0));
    }
  }
  return cameras;
}

ReconConfig SmallConfig() {
  ReconConfig config;
  config.voxel_size = 0.03;
  config.round_keyframes = 2;
  config.round_samples = 2000;
  return config;
}

// Keyframe i of BoxCameras(): its pose into the graph (frame 0 fixed when `fix_first`), its
// rendered image to the reconstruction.
void AddBoxKeyframe(const test::Box& box, const std::vector<SE3>& cameras, size_t i,
                    FactorGraph& graph, Reconstructor& reconstructor, bool fix_first = true) {
  graph.AddPose(PoseKey(i), cameras[i]);
  if (i == 0 && fix_first) graph.SetFixed(PoseKey(0), true);
  reconstructor.AddKeyframe(std::make_shared<KeyframeImage>(
      test::RenderBox(box, cameras[i], static_cast<int>(i), 160, 120, 150.0)));
}

// Keyframes added while tracking go through background rounds: the refined ones are written
// back to the graph and fixed (the anchor never moves), and Finish() builds the model from all.
TEST(Reconstructor, BackgroundRoundsRefineAndFixKeyframesThenFinishBuildsTheModel) {
  const test::Box box;
  const std::vector<SE3> cameras = BoxCameras();
  FactorGraph graph;
  Reconstructor reconstructor(SmallConfig(), graph);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const int frame = static_cast<int>(10 * i);
    graph.AddPose(PoseKey(frame), cameras[i]);
    if (i == 0) graph.SetFixed(PoseKey(frame), true);  // the anchor, as the tracker does
    reconstructor.AddKeyframe(
        std::make_shared<KeyframeImage>(test::RenderBox(box, cameras[i], frame, 320, 240, 300.0)));
    if (i % 2 == 1) {
      // Wait for the round this pair of keyframes starts (the tracker would go on meanwhile).
      for (int wait = 0; wait < 600 && reconstructor.Summary().rounds.size() < (i + 1) / 2;
           ++wait) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
  }
  EXPECT_EQ(reconstructor.Summary().rounds.size(), 2u);
  reconstructor.Finish();
  reconstructor.Finish();  // a second call does nothing
  const ReconSummary summary = reconstructor.Summary();
  ASSERT_EQ(summary.rounds.size(), 3u);
  EXPECT_DOUBLE_EQ(summary.voxel_size, 0.03);
  EXPECT_EQ(summary.rounds.back().keyframes, 4);
  EXPECT_EQ(summary.rounds.back().free_keyframes, 0);  // the last round moves no pose
  EXPECT_EQ(summary.refined_keyframes + summary.rejected_updates, 3);
  EXPECT_GE(summary.refined_keyframes, 2);
  for (size_t i = 0; i < cameras.size(); ++i) {
    EXPECT_TRUE(graph.IsFixed(PoseKey(10 * i))) << "keyframe " << 10 * i;
    const SE3 T = graph.PoseValue(PoseKey(10 * i));
    // At the truth from the start: refinement keeps the box's corners within a fifth of a voxel.
    EXPECT_LT(test::BoxPoseError(T, cameras[i]), 0.006) << "keyframe " << 10 * i;
  }
  EXPECT_EQ(graph.PoseValue(PoseKey(0)).translation(), cameras[0].translation());
  const io::Mesh mesh = reconstructor.Mesh();
  EXPECT_GT(mesh.NumTriangles(), 500);
  EXPECT_GT(summary.peak_image_bytes, 0u);
  EXPECT_GT(summary.peak_field_bytes, 0u);
}

// A keyframe that left the graph (evicted from the memory pool) is dropped from the next round.
TEST(Reconstructor, DropsKeyframesThatLeftTheGraph) {
  const test::Box box;
  const std::vector<SE3> cameras = BoxCameras();
  FactorGraph graph;
  ReconConfig config = SmallConfig();
  config.background = false;
  config.round_keyframes = 100;  // no round before Finish()
  Reconstructor reconstructor(config, graph);
  for (size_t i = 0; i < 3; ++i) {
    AddBoxKeyframe(box, cameras, i, graph, reconstructor, /*fix_first=*/false);
  }
  graph.RemoveVariable(PoseKey(1));
  reconstructor.Finish();
  ASSERT_EQ(reconstructor.Summary().rounds.size(), 1u);
  EXPECT_EQ(reconstructor.Summary().rounds[0].keyframes, 2);
}

// Without the background thread a round runs inside AddKeyframe when it comes due: the same
// rounds at the same keyframes on every run.
TEST(Reconstructor, ForegroundRoundsRunWhenDue) {
  const test::Box box;
  const std::vector<SE3> cameras = BoxCameras();
  FactorGraph graph;
  ReconConfig config = SmallConfig();
  config.background = false;
  Reconstructor reconstructor(config, graph);
  for (size_t i = 0; i < 4; ++i) {
    AddBoxKeyframe(box, cameras, i, graph, reconstructor);
    EXPECT_EQ(reconstructor.Summary().rounds.size(), (i + 1) / 2) << "after keyframe " << i;
  }
  EXPECT_TRUE(graph.IsFixed(PoseKey(1)));  // refined by the first round
}

// The application's memory release (pipeline/heap_tuning.h) runs once after every round, in
// the thread that ran it, and once more before the last round, so that the memory a round freed
// is not kept beside the last round's.
TEST(Reconstructor, ReleasesMemoryAfterEveryRoundAndBeforeTheLast) {
  const test::Box box;
  const std::vector<SE3> cameras = BoxCameras();
  FactorGraph graph;
  ReconConfig config = SmallConfig();
  config.background = false;
  std::vector<size_t> rounds_at_release;
  Reconstructor* self = nullptr;
  Reconstructor reconstructor(config, graph,
                              [&] { rounds_at_release.push_back(self->Summary().rounds.size()); });
  self = &reconstructor;
  for (size_t i = 0; i < 4; ++i) {
    AddBoxKeyframe(box, cameras, i, graph, reconstructor);
  }
  reconstructor.Finish();
  // Rounds after keyframes 2 and 4 (round_keyframes 2), then the release before the last round.
  EXPECT_EQ(rounds_at_release, (std::vector<size_t>{1, 2, 2}));
  EXPECT_EQ(reconstructor.Summary().rounds.size(), 3u);
  EXPECT_GT(reconstructor.Mesh().NumTriangles(), 0);
}

// Every BoxCameras() keyframe through a foreground reconstruction with `config`, then Finish():
// its summary and the model's triangle count.
std::pair<ReconSummary, int> ReconstructAllBoxViews(ReconConfig config) {
  const test::Box box;
  const std::vector<SE3> cameras = BoxCameras();
  FactorGraph graph;
  config.background = false;
  Reconstructor reconstructor(config, graph);
  for (size_t i = 0; i < cameras.size(); ++i) AddBoxKeyframe(box, cameras, i, graph, reconstructor);
  reconstructor.Finish();
  return {reconstructor.Summary(), reconstructor.Mesh().NumTriangles()};
}

// Bounded memory: with recon.held_images = 1, the images of older keyframes are fused into
// the base field after each round and dropped. The last round then fuses only what is held, on
// top of that field, and the model still covers every view: about as many triangles as with
// every image kept (0), from a quarter of the images.
TEST(Reconstructor, RetiredImagesStayInTheModel) {
  std::map<int, ReconSummary> summaries;
  std::map<int, int> triangles;
  for (const int held : {0, 1}) {
    ReconConfig config = SmallConfig();
    config.held_images = held;
    std::tie(summaries[held], triangles[held]) = ReconstructAllBoxViews(config);
  }
  EXPECT_EQ(summaries[0].retired_images, 0);
  EXPECT_EQ(summaries[0].rounds.back().keyframes, 4);
  EXPECT_EQ(summaries[1].retired_images, 3);  // after round 1 one, after round 2 two more
  EXPECT_EQ(summaries[1].rounds.back().keyframes, 1);
  EXPECT_GT(summaries[1].peak_base_field_bytes, 0u);
  EXPECT_LT(summaries[1].peak_image_bytes, summaries[0].peak_image_bytes);
  ASSERT_GT(triangles[0], 500);
  EXPECT_NEAR(triangles[1], triangles[0], 0.15 * triangles[0]);
}

// The last round keeps to a round's budget: with every image held (held_images 0) it refines
// the newest window_keyframes of them on top of a base field into which the older ones are
// fused first, and the model still covers every view.
TEST(Reconstructor, TheLastRoundRefinesAtMostAWindowOfKeyframes) {
  std::map<int, ReconSummary> summaries;
  std::map<int, int> triangles;
  for (const int window : {4, 2}) {
    ReconConfig config = SmallConfig();
    config.held_images = 0;
    config.round_keyframes = 100;  // no round before the last
    config.window_keyframes = window;
    std::tie(summaries[window], triangles[window]) = ReconstructAllBoxViews(config);
  }
  ASSERT_EQ(summaries[4].rounds.size(), 1u);
  EXPECT_EQ(summaries[4].rounds.back().keyframes, 4);
  EXPECT_EQ(summaries[4].retired_images, 0);
  ASSERT_EQ(summaries[2].rounds.size(), 1u);
  EXPECT_EQ(summaries[2].rounds.back().keyframes, 2);
  EXPECT_EQ(summaries[2].retired_images, 2);
  EXPECT_LT(summaries[2].rounds.back().residuals, summaries[4].rounds.back().residuals);
  ASSERT_GT(triangles[4], 500);
  EXPECT_NEAR(triangles[2], triangles[4], 0.15 * triangles[4]);
}

TEST(Reconstructor, RejectsBadConfigAndImages) {
  FactorGraph graph;
  ReconConfig config;
  config.truncation_voxels = 0.5;
  EXPECT_THROW(Reconstructor(config, graph), std::invalid_argument);
  config = ReconConfig();
  config.min_voxel_size = 0.1;
  config.max_voxel_size = 0.01;
  EXPECT_THROW(Reconstructor(config, graph), std::invalid_argument);
  Reconstructor reconstructor(ReconConfig(), graph);
  EXPECT_THROW(reconstructor.AddKeyframe(nullptr), std::invalid_argument);
  auto bad = std::make_shared<KeyframeImage>();
  bad->width = 2;
  bad->height = 2;
  EXPECT_THROW(reconstructor.AddKeyframe(bad), std::invalid_argument);
  reconstructor.Finish();
  EXPECT_FALSE(reconstructor.Summary().note.empty());  // nothing to reconstruct, and why
  EXPECT_EQ(reconstructor.Mesh().NumVertices(), 0);
}

}  // namespace
}  // namespace ncslam::recon
