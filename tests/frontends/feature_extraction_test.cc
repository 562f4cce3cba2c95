#include "ncslam/frontends/feature_extraction.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

constexpr FeatureDetector kAllDetectors[] = {FeatureDetector::kOrb, FeatureDetector::kAkaze,
                                             FeatureDetector::kSift};

// A textured plane 3 m away, slightly tilted, with depth only inside `target`.
struct PlaneScene {
  Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.15, 1.0).normalized();  // away from the camera
  double d = 3.0;
  cv::Rect target = cv::Rect(100, 80, 440, 320);
  RgbdFrame frame;

  explicit PlaneScene(bool sparse_rows = false) {
    cv::Mat depth = test::PlaneDepth(n, d);
    cv::Mat outside(depth.size(), CV_8UC1, cv::Scalar(255));
    outside(target).setTo(0);
    depth.setTo(0.0f, outside);
    if (sparse_rows) {
      for (int v = 1; v < depth.rows; v += 2) depth.row(v).setTo(0.0f);
    }
    frame = test::MakeFrame(depth, test::TexturedImage(11));
  }
  // Where the ray through (u, v) meets the plane.
  Eigen::Vector3d Point(double u, double v) const {
    const Eigen::Vector3d ray = test::Ray(test::TestK(), u, v);
    return d / n.dot(ray) * ray;
  }
};

TEST(FeatureExtractionTest, LiftedPointsAndNormalsMatchTheDepth) {
  const PlaneScene scene;
  const PreprocessedFrame pre = Preprocess(scene.frame, {});
  for (const FeatureDetector detector : kAllDetectors) {
    FeatureConfig config;
    config.detector = detector;
    const FrameFeatures features = ExtractFeatures(scene.frame, pre, config);
    const std::string name = FeatureDetectorName(detector);
    EXPECT_GT(features.size(), 100) << name;
    EXPECT_LE(features.detected, config.max_features) << name;
    ASSERT_EQ(features.descriptors.rows, features.size()) << name;
    ASSERT_EQ(features.p_cam.size(), features.keypoints.size());
    ASSERT_EQ(features.n_cam.size(), features.keypoints.size());
    for (int k = 0; k < features.size(); ++k) {
      const cv::Point2f& pt = features.keypoints[k].pt;
      // Inside the target (detected inside it eroded by mask_erosion_pixels; keypoints of
      // coarse pyramid levels may move by a pixel or two when scaled back).
      ASSERT_GE(pt.x, scene.target.x) << name;
      ASSERT_LE(pt.x, scene.target.x + scene.target.width - 1) << name;
      ASSERT_GE(pt.y, scene.target.y) << name;
      ASSERT_LE(pt.y, scene.target.y + scene.target.height - 1) << name;
      // The depth at the nearest pixel, at the keypoint's sub-pixel ray: within 1 mm here.
      EXPECT_LT((features.p_cam[k] - scene.Point(pt.x, pt.y)).norm(), 1e-3) << name;
      // Normals: exact inside; within denoise radius + normal step of the target's border the
      // bilateral window is one-sided and bends the slanted plane's depth slightly.
      const cv::Rect inner(scene.target.x + 8, scene.target.y + 8, scene.target.width - 16,
                           scene.target.height - 16);
      EXPECT_LT(test::AngleDeg(features.n_cam[k], -scene.n), inner.contains(pt) ? 0.05 : 1.0)
          << name;
    }
  }
}

TEST(FeatureExtractionTest, KeypointsWithoutDepthAreDropped) {
  const PlaneScene sparse(/*sparse_rows=*/true);
  const PreprocessedFrame pre = Preprocess(sparse.frame, {});
  FeatureConfig config;
  const FrameFeatures searched = ExtractFeatures(sparse.frame, pre, config);
  EXPECT_EQ(searched.size(), searched.detected);  // every keypoint has a valid row within 1 px
  config.lift_search_radius = 0;
  const FrameFeatures exact = ExtractFeatures(sparse.frame, pre, config);
  EXPECT_EQ(exact.detected, searched.detected);
  EXPECT_LT(exact.size(), 0.75 * exact.detected);  // those on missing rows are dropped
  EXPECT_GT(exact.size(), 0.25 * exact.detected);
  for (int k = 0; k < exact.size(); ++k) {
    EXPECT_EQ(cvRound(exact.keypoints[k].pt.y) % 2, 0);
    EXPECT_LT(
        (exact.p_cam[k] - sparse.Point(exact.keypoints[k].pt.x, exact.keypoints[k].pt.y)).norm(),
        1e-3);
  }
}

TEST(FeatureExtractionTest, NoTargetNoFeatures) {
  const cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  const RgbdFrame frame = test::MakeFrame(depth, test::TexturedImage(3));
  const FrameFeatures features = ExtractFeatures(frame, Preprocess(frame, {}), {});
  EXPECT_EQ(features.size(), 0);
  EXPECT_EQ(features.descriptors.rows, 0);
}

TEST(FeatureExtractionTest, DetectorNames) {
  for (const FeatureDetector detector : kAllDetectors) {
    EXPECT_EQ(ParseFeatureDetector(FeatureDetectorName(detector)), detector);
  }
  EXPECT_TRUE(test::Contains(test::ErrorOf([] { ParseFeatureDetector("surf"); }),
                             "unknown feature detector 'surf'; valid detectors: orb, akaze, sift"));
}

}  // namespace
}  // namespace ncslam
