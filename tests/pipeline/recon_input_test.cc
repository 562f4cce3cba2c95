#include "ncslam/pipeline/recon_input.h"

#include <gtest/gtest.h>

#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/frontends/tracker.h"
#include "ncslam/recon/tsdf_fusion.h"
#include "ncslam/sim/generate_sequence.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {

// The first frame of the demo preset as the reconstruction keeps it: only target pixels, the
// intrinsics mapped to the crop and stride (a kept pixel back-projects to the point of the
// original pixel), and enough of it to fuse.
TEST(ReconInput, KeyframeImageKeepsTheTargetWithMatchingIntrinsics) {
  test::TempDir dir;
  sim::GenerateOptions generate;
  generate.preset = "demo";
  generate.frames = 2;
  generate.out = dir.path() / "seq";
  sim::GenerateSequence(generate);
  const SequenceReader reader(generate.out);
  const RgbdFrame frame = reader.Read(0);
  TrackerConfig config;
  Tracker tracker(config);
  const FrameResult result = tracker.Track(frame);
  ASSERT_TRUE(result.keyframe);
  const cv::Mat& depth = tracker.last_target_depth();

  for (int stride : {1, 3}) {
    const auto image = MakeKeyframeImage(frame, depth, tracker.last_target_normals(), stride);
    ASSERT_GT(image->width, 0);
    EXPECT_LE(image->width, (frame.width() + stride - 1) / stride);
    EXPECT_NO_THROW(recon::ValidateKeyframeImage(*image));
    int checked = 0;
    for (int j = 0; j < image->height; ++j) {
      for (int i = 0; i < image->width; ++i) {
        const float d = image->Depth(i, j);
        if (d <= 0.0f || checked > 200) continue;
        // Find the original pixel with the same depth on the same ray.
        const Eigen::Vector3d p = image->BackProject(i, j, d);
        const Eigen::Vector3d uv = frame.K * p / p.z();
        const int u = static_cast<int>(std::lround(uv.x())),
                  v = static_cast<int>(std::lround(uv.y()));
        ASSERT_NEAR(uv.x(), u, 1e-6);
        ASSERT_NEAR(uv.y(), v, 1e-6);
        EXPECT_EQ(depth.at<float>(v, u), d);
        ++checked;
      }
    }
    EXPECT_GT(checked, 100);
    recon::VoxelField field(0.02, 0.05);
    const recon::FusionStats stats = recon::FuseKeyframe(*image, result.T_cam_srf, field);
    EXPECT_GT(stats.updated, 1000) << "stride " << stride;
  }
  EXPECT_GE(ChooseImageStride(depth, frame.K, config.recon), 1);
  config.recon.image_stride = 4;
  EXPECT_EQ(ChooseImageStride(depth, frame.K, config.recon), 4);
  EXPECT_THROW(MakeKeyframeImage(frame, cv::Mat(3, 3, CV_32FC1), cv::Mat(), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
