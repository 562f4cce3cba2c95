// The first half of the frontend end to end on a short generated sequence: read, preprocess,
// features, matching, 3D filter and RANSAC between frames k and k + 5, against the ground truth.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "ncslam/frontends/consistency_filter.h"
#include "ncslam/frontends/descriptor_matching.h"
#include "ncslam/frontends/feature_extraction.h"
#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/ransac.h"
#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/sim/generate_sequence.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;

class FrontendPipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    sim::GenerateOptions options;
    options.preset = "demo";  // Gaofen-like satellite at ~10 m, stereo depth, 6.6 cm noise
    options.frames = 12;
    options.out = dir_->path() / "seq";
    sim::GenerateSequence(options);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Sequence() { return dir_->path() / "seq"; }
  static test::TempDir* dir_;
};
test::TempDir* FrontendPipelineTest::dir_ = nullptr;

struct CoarsePose {
  int matches = 0;
  int kept = 0;
  RansacResult ransac;
};

CoarsePose Estimate(const SequenceReader& reader, int i, int j) {
  const RgbdFrame frame_i = reader.Read(i), frame_j = reader.Read(j);
  const FeatureConfig feature_config;
  const FrameFeatures f_i = ExtractFeatures(frame_i, Preprocess(frame_i, {}), feature_config);
  const FrameFeatures f_j = ExtractFeatures(frame_j, Preprocess(frame_j, {}), feature_config);
  const std::vector<PointMatch> matches =
      ToPointMatches(f_i, f_j, MatchFeatures(f_i, f_j, MatchConfig{}));
  const ConsistencyFilterResult filtered = FilterConsistentMatches(matches, {});
  std::vector<PointMatch> kept;
  for (int m : filtered.kept) kept.push_back(matches[m]);
  return {static_cast<int>(matches.size()), static_cast<int>(kept.size()),
          EstimateRigidTransformRansac(kept, RansacConfig{})};
}

// The defaults give ~0.3 degrees median and under 1 degree on the demo preset
// (tools/frontend_eval.cc); a wrong frame convention or broken lifting gives tens of degrees.
TEST_F(FrontendPipelineTest, CoarsePoseMatchesTheGroundTruth) {
  const io::PoseMap truth = io::ReadPoseDirectory(Sequence() / io::kPoseDir);
  for (const bool masks : {true, false}) {
    SequenceReaderConfig config;
    config.use_masks = masks;  // false: the target is segmented from the depth
    const SequenceReader reader(Sequence(), config);
    for (int i = 0; i + 5 < reader.NumFrames(); i += 3) {
      const CoarsePose pose = Estimate(reader, i, i + 5);
      ASSERT_TRUE(pose.ransac.success) << i;
      const SE3 T_j_i = truth.at(i + 5) * truth.at(i).Inverse();
      EXPECT_GT(pose.matches, 50) << i;
      EXPECT_GT(pose.ransac.inliers.size(), 0.5 * pose.matches) << i;
      EXPECT_LT(
          RotationGeodesicDistance(pose.ransac.T_j_i.rotation(), T_j_i.rotation()) * 180.0 / M_PI,
          1.5)
          << i << (masks ? " given masks" : " derived masks");
      EXPECT_LT((pose.ransac.T_j_i.translation() - T_j_i.translation()).norm(), 0.2) << i;
    }
  }
}

TEST_F(FrontendPipelineTest, DerivedMaskCoversTheGivenOne) {
  const SequenceReader with_masks(Sequence());
  SequenceReaderConfig no_masks_config;
  no_masks_config.use_masks = false;
  const SequenceReader without_masks(Sequence(), no_masks_config);
  const PreprocessedFrame given = Preprocess(with_masks.Read(0), {});
  const PreprocessedFrame derived = Preprocess(without_masks.Read(0), {});
  const int both = cv::countNonZero(given.mask & derived.mask);
  EXPECT_GT(both, 0.97 * cv::countNonZero(given.mask));
  EXPECT_LT(cv::countNonZero(derived.mask), 1.05 * cv::countNonZero(given.mask));
  EXPECT_LT((given.centroid_cam - derived.centroid_cam).norm(), 0.05);
}

}  // namespace
}  // namespace ncslam
