// The tracker end to end on a short generated sequence, and its degraded states.
#include "ncslam/frontends/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <fstream>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/pipeline/track_sequence.h"
#include "ncslam/sim/generate_sequence.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;

// Rotation error (degrees) of frame k's tracked pose against the truth, both relative to frame
// 0 (the SRF is frame 0's camera, so the first-frame alignment is this).
double RelativeRotationErrorDeg(const std::vector<FrameResult>& results, const io::PoseMap& gt,
                                int k) {
  const SE3 est = results[k].T_cam_srf * results[0].T_cam_srf.Inverse();
  const SE3 truth = gt.at(k) * gt.at(0).Inverse();
  return RotationGeodesicDistance(est.rotation(), truth.rotation()) * 180 / M_PI;
}

// `frames` frames of a preset, generated into dir/seq.
fs::path GeneratePreset(const fs::path& dir, const std::string& preset, unsigned seed, int frames) {
  sim::GenerateOptions options;
  options.preset = preset;
  options.seed = seed;
  options.frames = frames;
  options.out = dir / "seq";
  sim::GenerateSequence(options);
  return options.out;
}

// 40 frames of the demo preset, generated once for the whole suite.
class TrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    sim::GenerateOptions options;
    options.preset = "demo";
    options.frames = 40;
    options.out = dir_->path() / "seq";
    sim::GenerateSequence(options);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Sequence() { return dir_->path() / "seq"; }
  static test::TempDir* dir_;
};
test::TempDir* TrackerTest::dir_ = nullptr;

// The demo preset is tracked to well under 3 degrees on average (measured: 0.7 degrees over 60
// frames); a broken stage (wrong frame convention, a lost track) gives tens of degrees.
TEST_F(TrackerTest, TracksTheDemoSequence) {
  test::TempDir run;
  TrackOptions options;
  options.data = Sequence();
  options.out = run.path();
  const TrackSummary s = TrackSequence(options);
  EXPECT_EQ(s.frames, 40);
  EXPECT_EQ(s.states.count("lost"), 0u);
  ASSERT_TRUE(s.evaluation.has_value());
  EXPECT_EQ(s.evaluation->kpec.missing_frames.size(), 0u);
  EXPECT_LT(s.evaluation->kpec.e_r * 180 / M_PI, 3.0);
  EXPECT_LT(s.evaluation->kpec.e_t, 0.03);
  EXPECT_GE(s.keyframes, 2);
  for (const char* f : {"trajectory_tum.txt", "run.yaml", "report.txt", "euler_angles.png"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  EXPECT_EQ(io::ReadPoseDirectory(run / "ob_in_cam").size(), 40u);
  EXPECT_NE(test::ReadFile(run / "run.yaml").find("state: tracking"), std::string::npos);
}

// Hubble's tube rolling about its own axis at 40 m: keypoints on its shading and silhouette
// stay put and the feature-only graph under-rotates (dense.enabled false: 5.1 deg mean over
// these 60 frames); the dense point-to-plane rounds hold it (measured 0.07 deg).
TEST(TrackerDense, HoldsTheRollOfASurfaceOfRevolution) {
  test::TempDir dir;
  TrackOptions options;
  options.data = GeneratePreset(dir.path(), "hubble_large_motion", 3, 60);
  options.out = dir.path() / "run";
  options.config.trfe.enabled = false;
  const TrackSummary s = TrackSequence(options);
  ASSERT_TRUE(s.evaluation.has_value());
  EXPECT_EQ(s.states.count("lost"), 0u);
  EXPECT_LT(s.evaluation->kpec.e_r * 180 / M_PI, 1.0);
}

TEST_F(TrackerTest, FrameZeroDefinesTheSrf) {
  const SequenceReader reader(Sequence());
  Tracker tracker{TrackerConfig{}};
  const FrameResult r = tracker.Track(reader.Read(0));
  EXPECT_EQ(r.state, TrackingState::kInitialised);
  EXPECT_TRUE(r.has_pose);
  EXPECT_TRUE(r.T_cam_srf.rotation().isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_GT(r.T_cam_srf.translation().z(), 5.0);  // the target's centroid, ~10 m away
  EXPECT_TRUE(r.keyframe);
}

// The keyframe graph follows the pool: it holds the pool's keyframes (and the previous frame
// when that is not one), the anchor fixed; keyframes the bounded pool evicts leave the graph with
// their edges, and every edge joins two frames still there.
TEST_F(TrackerTest, TheKeyframeGraphFollowsThePool) {
  const SequenceReader reader(Sequence());
  TrackerConfig config;
  config.pool.max_keyframes = 2;
  config.pool.keyframe_rotation_deg = 0.5;  // a keyframe every few frames, so the pool evicts
  config.graph.memory_edges = true;
  Tracker tracker(config);
  int keyframes = 0;
  for (int k = 0; k < reader.NumFrames(); ++k) {
    const FrameResult r = tracker.Track(reader.Read(k));
    keyframes += r.keyframe ? 1 : 0;
    std::set<Key> expected;
    for (const auto& kf : tracker.pool().keyframes()) expected.insert(PoseKey(kf->frame_index));
    const int last_tracked = r.state == TrackingState::kLost ? -1 : r.frame_index;
    if (last_tracked >= 0) expected.insert(PoseKey(last_tracked));
    const std::vector<Key> keys = tracker.graph().graph().Keys();
    if (r.state != TrackingState::kLost) {
      ASSERT_EQ(std::set<Key>(keys.begin(), keys.end()), expected) << "frame " << k;
    }
    for (const auto& [id, factor] : tracker.graph().graph().factors()) {
      for (Key key : factor->keys()) {
        ASSERT_TRUE(tracker.graph().graph().HasVariable(key)) << KeyString(key);
      }
    }
  }
  EXPECT_GT(keyframes, config.pool.max_keyframes);  // the pool did evict
  EXPECT_EQ(tracker.pool().size(), config.pool.max_keyframes);
  EXPECT_TRUE(tracker.graph().IsFixed(tracker.pool().anchor().frame_index));
  EXPECT_GT(tracker.graph().NumEdges(), 0u);  // edges between the keyframes left
  Tracker other{TrackerConfig{}};
  other.Track(reader.Read(3));
  EXPECT_THROW(other.Track(reader.Read(2)), std::invalid_argument);  // frames out of order
}

// By default (graph.memory_edges off, keyframes fixed) the graph keeps no edge between two
// keyframes, which no window would read: every edge left after a frame is one of that frame's.
// With memory_edges on, the new keyframes' edges to their references stay.
TEST_F(TrackerTest, KeyframeEdgesAreKeptOnlyWhenAskedFor) {
  const SequenceReader reader(Sequence());
  for (const bool keep : {false, true}) {
    TrackerConfig config;
    config.pool.keyframe_rotation_deg = 0.5;
    config.graph.memory_edges = keep;
    Tracker tracker(config);
    size_t between_keyframes = 0;
    for (int k = 0; k < reader.NumFrames(); ++k) {
      const FrameResult r = tracker.Track(reader.Read(k));
      between_keyframes = 0;
      for (const auto& [id, factor] : tracker.graph().graph().factors()) {
        const std::vector<Key>& keys = factor->keys();
        if (std::find(keys.begin(), keys.end(), PoseKey(r.frame_index)) == keys.end() ||
            r.keyframe) {
          ++between_keyframes;
        }
      }
      if (!keep) {
        ASSERT_EQ(between_keyframes, 0u) << "frame " << k;
      }
    }
    if (keep) {
      EXPECT_GT(between_keyframes, 0u);
    }
  }
}

// Frames with empty depth (the target out of range, a sensor dropout) are lost with the
// prediction as pose; tracking comes back after them.
TEST_F(TrackerTest, EmptyDepthIsLostThenRecovered) {
  const SequenceReader reader(Sequence());
  Tracker tracker{TrackerConfig{}};
  std::vector<FrameResult> results;
  for (int k = 0; k < 16; ++k) {
    RgbdFrame frame = reader.Read(k);
    if (k >= 8 && k < 11) frame.depth.setTo(0.0f);
    results.push_back(tracker.Track(frame));
  }
  for (int k = 8; k < 11; ++k) {
    EXPECT_EQ(results[k].state, TrackingState::kLost) << k;
    EXPECT_TRUE(results[k].has_pose);
    EXPECT_NE(results[k].note.find("no target depth"), std::string::npos);
  }
  EXPECT_EQ(results[11].state, TrackingState::kRelocalised);
  for (int k = 12; k < 16; ++k) EXPECT_EQ(results[k].state, TrackingState::kTracking) << k;
}

// Frames whose image has no texture (no keypoints: a face seen head-on, a blinded camera) but
// whose depth is fine are tracked by the dense term alone from the prediction, within a degree
// of the truth; without the dense term they are lost.
TEST_F(TrackerTest, FeaturelessFramesAreTrackedByTheDenseTerm) {
  const SequenceReader reader(Sequence());
  const io::PoseMap gt = io::ReadPoseDirectory(Sequence() / "ob_in_cam");
  for (const bool dense : {true, false}) {
    TrackerConfig config;
    config.dense.enabled = dense;
    Tracker tracker{config};
    std::vector<FrameResult> results;
    for (int k = 0; k < 14; ++k) {
      RgbdFrame frame = reader.Read(k);
      if (k >= 8 && k < 11) frame.rgb.setTo(cv::Scalar::all(90));
      results.push_back(tracker.Track(frame));
    }
    for (int k = 8; k < 11; ++k) {
      if (!dense) {
        EXPECT_EQ(results[k].state, TrackingState::kLost) << k;
        continue;
      }
      EXPECT_EQ(results[k].state, TrackingState::kTracking) << k;
      EXPECT_TRUE(results[k].has_pose) << k;
      EXPECT_NE(results[k].note.find("dense only"), std::string::npos) << results[k].note;
      // T_cam_srf against the truth, both relative to frame 0 (the SRF is frame 0's camera).
      EXPECT_LT(RelativeRotationErrorDeg(results, gt, k), 1.0);
    }
    EXPECT_EQ(results[13].state, TrackingState::kTracking);
  }
}

// Lost frames (no depth) followed by frames without texture: the features cannot relocalise,
// so the dense term tries from the constant-velocity prediction at every lost frame and brings
// the track back (state relocalised, then tracking by the dense term alone) within a degree or
// two of the truth; a track lost on a feature-poor view no longer stays lost.
TEST_F(TrackerTest, LostFramesWithoutFeaturesAreRelocalisedByTheDenseTerm) {
  const SequenceReader reader(Sequence());
  const io::PoseMap gt = io::ReadPoseDirectory(Sequence() / "ob_in_cam");
  Tracker tracker{TrackerConfig{}};
  std::vector<FrameResult> results;
  for (int k = 0; k < 16; ++k) {
    RgbdFrame frame = reader.Read(k);
    if (k >= 8 && k < 10) frame.depth.setTo(0.0f);
    if (k >= 10) frame.rgb.setTo(cv::Scalar::all(90));
    results.push_back(tracker.Track(frame));
  }
  for (int k : {8, 9}) EXPECT_EQ(results[k].state, TrackingState::kLost) << k;
  EXPECT_EQ(results[10].state, TrackingState::kRelocalised) << results[10].note;
  EXPECT_TRUE(results[10].dense_only);
  EXPECT_NE(results[10].note.find("relocalised by the dense term"), std::string::npos)
      << results[10].note;
  for (int k = 11; k < 16; ++k) {
    EXPECT_EQ(results[k].state, TrackingState::kTracking) << k << ": " << results[k].note;
    EXPECT_NE(results[k].note.find("dense only"), std::string::npos) << results[k].note;
  }
  for (int k = 10; k < 16; ++k) {
    EXPECT_LT(RelativeRotationErrorDeg(results, gt, k), 2.0) << k;
  }
}

// A 1U CubeSat at 3 m, backlit (the cubesat_small_dark preset, seed 2: about 900 target pixels,
// under 12 RANSAC inliers from frame 1 on). Its keyframes keep a cloud dense enough for the
// dense term to hold the frames the features lose; at the fixed stride of 8 pixels the cloud
// has about 13 points and every frame after the first is lost.
TEST(TrackerSmallTarget, ASmallDarkTargetIsHeldByTheDenseTerm) {
  test::TempDir dir;
  const fs::path seq = GeneratePreset(dir.path(), "cubesat_small_dark", 2, 30);
  const SequenceReader reader(seq);
  const io::PoseMap gt = io::ReadPoseDirectory(seq / "ob_in_cam");
  for (const int min_cloud_points : {100, 0}) {
    TrackerConfig config;
    config.pool.min_cloud_points = min_cloud_points;
    Tracker tracker{config};
    std::vector<FrameResult> results;
    for (int k = 0; k < reader.NumFrames(); ++k) results.push_back(tracker.Track(reader.Read(k)));
    ASSERT_EQ(results[0].state, TrackingState::kInitialised);
    int lost = 0, dense_only = 0;
    double max_error_deg = 0.0;
    for (int k = 1; k < reader.NumFrames(); ++k) {
      if (results[k].state == TrackingState::kLost) {
        ++lost;
        continue;
      }
      if (results[k].note.find("dense only") != std::string::npos) ++dense_only;
      max_error_deg = std::max(max_error_deg, RelativeRotationErrorDeg(results, gt, k));
    }
    if (min_cloud_points == 0) {
      EXPECT_GT(lost, 20);  // the sparse cloud: the track is not held
      continue;
    }
    EXPECT_EQ(lost, 0);
    EXPECT_GT(dense_only, 0);
    EXPECT_LT(max_error_deg, 5.0);
  }
}

// A run into the directory of an earlier one replaces its pose files: a frame this run does not
// write must not be scored with the earlier run's pose. Other files stay.
TEST_F(TrackerTest, ARunReplacesThePoseFilesOfAnEarlierRun) {
  test::TempDir run;
  fs::create_directories(run.path() / "ob_in_cam");
  const fs::path stale = run.path() / "ob_in_cam" / "000039.txt";
  const fs::path other = run.path() / "ob_in_cam" / "notes.md";
  for (const fs::path& f : {stale, other})
    std::ofstream(f) << "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  TrackOptions options;
  options.data = Sequence();
  options.out = run.path();
  options.max_frames = 5;
  options.config.trfe.enabled = false;
  const TrackSummary s = TrackSequence(options);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_EQ(io::ReadPoseDirectory(run.path() / "ob_in_cam").size(), 5u);
  ASSERT_TRUE(s.evaluation.has_value());
  EXPECT_EQ(s.evaluation->kpec.missing_frames.size(), 35u);
}

// The target sliding out of the image and back (columns blanked from the left, as when it
// leaves the field of view): partly visible frames keep a pose, frames without it are lost with
// the prediction, and tracking resumes within a few degrees of the truth once it is back.
TEST_F(TrackerTest, ATargetLeavingTheViewIsLostThenFoundAgain) {
  const SequenceReader reader(Sequence());
  const io::PoseMap gt = io::ReadPoseDirectory(Sequence() / "ob_in_cam");
  Tracker tracker{TrackerConfig{}};
  const std::vector<double> hidden{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.45,
                                   0.6, 1.0, 1.0, 0.6, 0.3, 0.0, 0.0, 0.0, 0.0};
  std::vector<FrameResult> results;
  for (int k = 0; k < static_cast<int>(hidden.size()); ++k) {
    RgbdFrame frame = reader.Read(k);
    const int cols = static_cast<int>(hidden[k] * frame.depth.cols);
    if (cols > 0) {
      frame.depth(cv::Rect(0, 0, cols, frame.depth.rows)).setTo(0.0f);
      frame.rgb(cv::Rect(0, 0, cols, frame.rgb.rows)).setTo(cv::Scalar::all(0));
      if (!frame.mask.empty()) frame.mask(cv::Rect(0, 0, cols, frame.mask.rows)).setTo(0);
    }
    results.push_back(tracker.Track(frame));
    EXPECT_TRUE(results.back().has_pose) << k;
  }
  for (int k : {8, 9}) EXPECT_EQ(results[k].state, TrackingState::kTracking) << k;
  EXPECT_EQ(results[12].state, TrackingState::kRelocalised) << results[12].note;
  for (int k : {10, 11}) {
    EXPECT_EQ(results[k].state, TrackingState::kLost) << k;
    EXPECT_NE(results[k].note.find("no target depth"), std::string::npos) << results[k].note;
  }
  for (int k = 15; k < static_cast<int>(hidden.size()); ++k) {
    EXPECT_EQ(results[k].state, TrackingState::kTracking) << k << ": " << results[k].note;
    EXPECT_LT(RelativeRotationErrorDeg(results, gt, k), 3.0) << k;
  }
}

// Before the target is seen there is nothing to track: no pose, no SRF.
// A run written into the sequence would overwrite its ground truth: refused before anything is
// written, naming the directory; the sequence's files are untouched.
TEST_F(TrackerTest, RefusesToWriteTheRunIntoTheSequence) {
  const std::string before = test::ReadFile(Sequence() / "ob_in_cam" / "000005.txt");
  for (const fs::path& out : {Sequence(), Sequence() / "run", Sequence() / "." / "ob_in_cam"}) {
    TrackOptions options;
    options.data = Sequence();
    options.out = out;
    const std::string e = test::ErrorOf([&] { TrackSequence(options); });
    EXPECT_NE(e.find("would overwrite the ground truth"), std::string::npos) << out << ": " << e;
  }
  EXPECT_EQ(test::ReadFile(Sequence() / "ob_in_cam" / "000005.txt"), before);
  EXPECT_FALSE(fs::exists(Sequence() / "run"));
}

TEST_F(TrackerTest, WaitsForTheTarget) {
  const SequenceReader reader(Sequence());
  Tracker tracker{TrackerConfig{}};
  RgbdFrame blank = reader.Read(0);
  blank.depth.setTo(0.0f);
  const FrameResult r = tracker.Track(blank);
  EXPECT_EQ(r.state, TrackingState::kWaiting);
  EXPECT_FALSE(r.has_pose);
  EXPECT_EQ(tracker.Track(reader.Read(1)).state, TrackingState::kInitialised);
}

// An unreadable frame is skipped and named; the frames before and after it are tracked and
// written, and the run completes.
TEST_F(TrackerTest, UnreadableFramesAreSkippedNamingTheFile) {
  test::TempDir copy;
  fs::copy(Sequence(), copy / "seq", fs::copy_options::recursive);
  test::WriteFile(copy / "seq" / "depth" / "000003.png", "not a png");
  TrackOptions options;
  options.data = copy / "seq";
  options.out = copy / "run";
  const TrackSummary s = TrackSequence(options);
  ASSERT_EQ(s.skipped.size(), 1u);
  EXPECT_EQ(s.skipped[0].first, 3);
  EXPECT_NE(s.skipped[0].second.find("000003.png"), std::string::npos) << s.skipped[0].second;
  EXPECT_EQ(s.states.at("skipped"), 1);
  EXPECT_TRUE(fs::exists(copy / "run" / "ob_in_cam" / "000002.txt"));
  EXPECT_FALSE(fs::exists(copy / "run" / "ob_in_cam" / "000003.txt"));
  EXPECT_TRUE(fs::exists(copy / "run" / "ob_in_cam" / "000039.txt"));
  EXPECT_EQ(s.states.count("lost"), 0u);
  ASSERT_TRUE(s.evaluation.has_value());
  EXPECT_LT(s.evaluation->kpec.e_r * 180 / M_PI, 3.0);
}

// Stereo at 9 m (sigma 6 cm) and lidar at 40 m (2 cm, but 5.8 cm per pixel at f = 686).
TEST(NoiseMatchThreshold, FollowsDepthNoiseAndPixelFootprint) {
  TrackingConfig c;
  EXPECT_NEAR(NoiseMatchThreshold(c, 0.06, 9.0, 686.0), 3.0 * std::hypot(0.06, 9.0 / 686.0), 1e-12);
  EXPECT_NEAR(NoiseMatchThreshold(c, 0.02, 40.0, 686.0), 3.0 * std::hypot(0.02, 40.0 / 686.0),
              1e-12);
  EXPECT_EQ(NoiseMatchThreshold(c, 0.0, 9.0, 686.0), 0.0);  // noise unknown
  c.adaptive_thresholds = false;
  EXPECT_EQ(NoiseMatchThreshold(c, 0.06, 9.0, 686.0), 0.0);
}

}  // namespace
}  // namespace ncslam
