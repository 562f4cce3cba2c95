#include "ncslam/frontends/opencv_odometry.h"

#include <gtest/gtest.h>

#include <functional>
#include <opencv2/rgbd/depth.hpp>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

const Eigen::Vector3d kHalfSize(1.5, 1.0, 0.75);  // a 3 x 2 x 1.5 m box
const Eigen::Vector3d kCentre(0.3, -0.2, 8.0);    // in camera A, metres
constexpr double kWallZ = 14.0;                   // the static wall behind the box, metres

// Grey levels that vary smoothly over the surface (periods of 0.27-0.61 m, 20-45 pixels at
// 8 m), so that the photometric methods have gradients everywhere.
double Albedo(double a, double b, double c) {
  const double s = std::sin(2 * M_PI * a / 0.41) * std::sin(2 * M_PI * b / 0.33) +
                   0.8 * std::sin(2 * M_PI * (c + 0.5 * a) / 0.27) +
                   0.5 * std::sin(2 * M_PI * (b - c) / 0.61);
  return std::clamp(128.0 + 45.0 * s, 0.0, 255.0);
}

// The box seen at T_cam_obj, ray cast exactly: depth is the z of the first hit, the colour an
// albedo fixed to the box (no shading: the brightness constancy of the photometric methods
// holds), the mask the box's pixels. With `wall`, a static textured plane at kWallZ fills the
// rest of the view (depth and colour, not in the mask).
RgbdFrame RenderBox(const SE3& T_cam_obj, bool wall = false) {
  const Eigen::Matrix3d K = test::TestK();
  RgbdFrame frame = test::MakeFrame(cv::Mat(test::kHeight, test::kWidth, CV_32FC1, 0.0f));
  frame.rgb.setTo(cv::Scalar::all(0));
  frame.mask = cv::Mat(frame.depth.size(), CV_8UC1, cv::Scalar(0));
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  const Eigen::Matrix3d R = T_obj_cam.RotationMatrix();
  const Eigen::Vector3d o = T_obj_cam.translation();
  for (int v = 0; v < test::kHeight; ++v) {
    for (int u = 0; u < test::kWidth; ++u) {
      const Eigen::Vector3d ray = test::Ray(K, u, v);  // z = 1: t along it is the depth
      const Eigen::Vector3d d = R * ray;
      double t_in = 0.0, t_out = 1e9;  // slab test in the box's frame
      for (int i = 0; i < 3; ++i) {
        double a = (-kHalfSize[i] - o[i]) / d[i], b = (kHalfSize[i] - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        t_in = std::max(t_in, a);
        t_out = std::min(t_out, b);
      }
      uchar grey = 0;
      if (t_in < t_out && t_in > 0.0) {
        const Eigen::Vector3d p = o + t_in * d;
        frame.depth.at<float>(v, u) = static_cast<float>(t_in);
        frame.mask.at<uchar>(v, u) = 255;
        grey = static_cast<uchar>(Albedo(p.x(), p.y(), p.z()));
      } else if (wall) {
        frame.depth.at<float>(v, u) = static_cast<float>(kWallZ);
        grey = static_cast<uchar>(Albedo(kWallZ * ray.x(), kWallZ * ray.y(), 0.0));
      }
      frame.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
    }
  }
  return frame;
}

// Frame A: the box turned so that three faces show. The motion D from camera A to camera B
// (T_cam_obj(B) = D * T_cam_obj(A)): 2 degrees about the box's centre and 0.12 m, about what
// a tumbling target does between frames at 8 m.
SE3 PoseA() {
  return SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0.3).normalized())),
             kCentre);
}
SE3 Motion(double degrees = 2.0) {
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d(0.2, 1.0, 0.4).normalized()));
  return SE3(q, kCentre - q * kCentre + Eigen::Vector3d(0.08, -0.04, 0.08));
}

double RotationErrorDeg(const SE3& a, const SE3& b) {
  return RotationGeodesicDistance(a.rotation(), b.rotation()) * 180.0 / M_PI;
}

// Mean of the box's points in the camera: the SRF's origin.
Eigen::Vector3d Centroid(const RgbdFrame& frame) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int v = 0; v < frame.depth.rows; ++v) {
    for (int u = 0; u < frame.depth.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      if (z > 0.0f && frame.mask.at<uchar>(v, u) != 0) {
        sum += BackProject(frame.K, u, v, z);
        ++n;
      }
    }
  }
  return sum / n;
}

class PeerMotionTest : public ::testing::TestWithParam<PeerMethod> {};

// Two exact frames 2 degrees and 0.2 m apart (camera frame: the turn about the box's centre moves
// the camera origin too). Measured errors: RgbdICP and ICP 0.001 degrees and 0.1 mm (the depth is
// exact; what is left is convergence), the photometric RgbdOdometry 0.08 degrees and 3 mm (it
// compares 8-bit grey levels at the nearest pixel; over 0.5-3 degree motions it errs by up to
// 0.4 degrees and 13 mm). The tolerances are above those and far below what a wrong convention
// gives: identity errs by 2 degrees and 0.2 m, the inverse by 4 degrees, and composing in the
// wrong order (T * Rt) puts the SRF 0.28 m off.
TEST_P(PeerMotionTest, RecoversAKnownMotion) {
  const bool photometric = GetParam() == PeerMethod::kRgbd;
  const double max_rotation_deg = photometric ? 0.3 : 0.02;
  const double max_translation_m = photometric ? 0.02 : 0.005;
  const RgbdFrame a = RenderBox(PoseA());
  const SE3 D = Motion();
  const RgbdFrame b = RenderBox(D * PoseA());
  PeerOdometry peer(DefaultPeerOdometryConfig(GetParam()));
  const PeerResult ra = peer.Track(a);
  ASSERT_TRUE(ra.ok) << ra.note;
  const PeerResult rb = peer.Track(b);
  ASSERT_TRUE(rb.ok) << rb.note;
  EXPECT_TRUE(rb.has_pose);
  EXPECT_GT(rb.seconds, 0.0);
  const SE3 T_truth = D * ra.T_cam_srf;
  EXPECT_LT(RotationErrorDeg(rb.T_cam_srf, T_truth), max_rotation_deg);
  EXPECT_LT((rb.T_cam_srf.translation() - T_truth.translation()).norm(), max_translation_m);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, PeerMotionTest,
                         ::testing::Values(PeerMethod::kRgbdIcp, PeerMethod::kRgbd,
                                           PeerMethod::kIcp),
                         [](const ::testing::TestParamInfo<PeerMethod>& info) {
                           std::string name = PeerMethodName(info.param).substr(7);
                           return name;
                         });

// OpenCV's own convention, on which Track relies: compute(src, dst) gives Rt with
// p_dst = Rt * p_src, i.e. T_{dst <- src}, not its inverse.
TEST(PeerOdometry, OpenCvRtMapsSourcePointsToDestination) {
  const RgbdFrame a = RenderBox(PoseA());
  const SE3 D = Motion();
  const RgbdFrame b = RenderBox(D * PoseA());
  cv::Mat K(3, 3, CV_64FC1), gray_a, gray_b, Rt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = a.K(r, c);
  }
  cv::cvtColor(a.rgb, gray_a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.rgb, gray_b, cv::COLOR_BGR2GRAY);
  // OpenCV's limits are 0.15 m and 15 degrees per frame: the motion's 0.2 m would fail.
  const auto odometry = cv::rgbd::RgbdICPOdometry::create(K, 0.1f, 100.0f, 0.04f);
  odometry->setMaxTranslation(1.0);
  ASSERT_TRUE(odometry->compute(gray_a, a.depth, a.mask, gray_b, b.depth, b.mask, Rt));
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = Rt.at<double>(r, c);
  }
  const SE3 estimate = SE3::FromMatrix(T);
  EXPECT_LT(RotationErrorDeg(estimate, D), 0.02);
  EXPECT_LT((estimate.translation() - D.translation()).norm(), 0.005);
  EXPECT_GT((estimate.translation() - D.Inverse().translation()).norm(), 0.1);
}

// The SRF is frame 0's: identity rotation, origin at the centroid of its target points; later
// poses chain the frame-to-frame motions (camera C = D twice from A).
TEST(PeerOdometry, PosesAreInTheSrfOfTheFirstFrame) {
  const SE3 D = Motion();
  const RgbdFrame a = RenderBox(PoseA());
  PeerOdometry peer(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  const PeerResult ra = peer.Track(a);
  ASSERT_TRUE(ra.ok);
  EXPECT_TRUE(ra.T_cam_srf.rotation().isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_LT((ra.T_cam_srf.translation() - Centroid(a)).norm(), 1e-6);
  peer.Track(RenderBox(D * PoseA()));
  const PeerResult rc = peer.Track(RenderBox(D * D * PoseA()));
  ASSERT_TRUE(rc.ok) << rc.note;
  const SE3 T_truth = D * D * ra.T_cam_srf;
  EXPECT_LT(RotationErrorDeg(rc.T_cam_srf, T_truth), 0.04);
  EXPECT_LT((rc.T_cam_srf.translation() - T_truth.translation()).norm(), 0.01);
}

// A frame without depth is lost and keeps the last pose; the next frame is matched to the last
// frame with depth (A), so it is tracked with A's accuracy.
TEST(PeerOdometry, AFrameWithoutDepthIsLostAndTheNextTracksAgain) {
  const SE3 D = Motion();
  PeerOdometry peer(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  const PeerResult ra = peer.Track(RenderBox(PoseA()));
  RgbdFrame empty = RenderBox(PoseA());
  empty.depth.setTo(0.0f);
  const PeerResult lost = peer.Track(empty);
  EXPECT_FALSE(lost.ok);
  EXPECT_TRUE(lost.has_pose);
  EXPECT_NE(lost.note.find("no valid depth"), std::string::npos) << lost.note;
  EXPECT_TRUE(lost.T_cam_srf.Matrix().isApprox(ra.T_cam_srf.Matrix()));
  const PeerResult rb = peer.Track(RenderBox(D * PoseA()));
  ASSERT_TRUE(rb.ok) << rb.note;
  const SE3 T_truth = D * ra.T_cam_srf;
  EXPECT_LT(RotationErrorDeg(rb.T_cam_srf, T_truth), 0.02);
  EXPECT_LT((rb.T_cam_srf.translation() - T_truth.translation()).norm(), 0.005);
}

// Before any frame with depth there is no SRF; the first frame with depth defines it.
TEST(PeerOdometry, WaitsForTheFirstFrameWithDepth) {
  PeerOdometry peer(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  RgbdFrame empty = RenderBox(PoseA());
  empty.depth.setTo(0.0f);
  const PeerResult r0 = peer.Track(empty);
  EXPECT_FALSE(r0.ok);
  EXPECT_FALSE(r0.has_pose);
  const RgbdFrame a = RenderBox(PoseA());
  const PeerResult r1 = peer.Track(a);
  EXPECT_TRUE(r1.ok);
  EXPECT_TRUE(r1.has_pose);
  EXPECT_LT((r1.T_cam_srf.translation() - Centroid(a)).norm(), 1e-6);
}

// A motion beyond the limits fails compute(): the frame is lost with the limit in its note and
// the pose held; it still becomes the reference (it has depth), so the same view again is
// matched to it with no motion.
TEST(PeerOdometry, AMotionBeyondTheLimitsIsLostAndTheLostFrameIsTheReference) {
  PeerOdometryConfig config = DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp);
  config.max_rotation_deg = 1.0;
  PeerOdometry peer(config);
  const PeerResult ra = peer.Track(RenderBox(PoseA()));
  const RgbdFrame b = RenderBox(Motion(2.0) * PoseA());
  const PeerResult rb = peer.Track(b);
  EXPECT_FALSE(rb.ok);
  EXPECT_NE(rb.note.find("max_rotation_deg"), std::string::npos) << rb.note;
  EXPECT_TRUE(rb.T_cam_srf.Matrix().isApprox(ra.T_cam_srf.Matrix()));
  const PeerResult again = peer.Track(b);
  ASSERT_TRUE(again.ok) << again.note;
  EXPECT_LT(RotationErrorDeg(again.T_cam_srf, ra.T_cam_srf), 0.01);
  EXPECT_LT((again.T_cam_srf.translation() - ra.T_cam_srf.translation()).norm(), 0.002);
}

// Malformed frames are lost, never thrown.
TEST(PeerOdometry, AMalformedFrameIsLostNotThrown) {
  PeerOdometry peer(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  const PeerResult ra = peer.Track(RenderBox(PoseA()));
  RgbdFrame bad = RenderBox(PoseA());
  bad.depth.convertTo(bad.depth, CV_16UC1, 1000.0);
  PeerResult r;
  EXPECT_NO_THROW(r = peer.Track(bad));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.note.find("depth"), std::string::npos) << r.note;
  RgbdFrame small = RenderBox(PoseA());
  cv::resize(small.rgb, small.rgb, cv::Size(320, 240));
  EXPECT_NO_THROW(r = peer.Track(small));
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.T_cam_srf.Matrix().isApprox(ra.T_cam_srf.Matrix()));
}

// The scene is the target: a static wall behind the moving box, outside the mask, does not hold
// the estimate back. (Without the mask the wall, most of the pixels, does: checked so that the
// test can fail.)
TEST(PeerOdometry, TheTargetMaskSelectsTheTarget) {
  const SE3 D = Motion();
  const RgbdFrame a = RenderBox(PoseA(), true);
  const RgbdFrame b = RenderBox(D * PoseA(), true);
  PeerOdometry masked(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  const PeerResult ra = masked.Track(a);
  const PeerResult rb = masked.Track(b);
  ASSERT_TRUE(rb.ok) << rb.note;
  EXPECT_LT(RotationErrorDeg(rb.T_cam_srf, D * ra.T_cam_srf), 0.05);

  RgbdFrame a_all = a, b_all = b;
  a_all.mask = cv::Mat();
  b_all.mask = cv::Mat();
  PeerOdometry unmasked(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp));
  const PeerResult ua = unmasked.Track(a_all);
  const PeerResult ub = unmasked.Track(b_all);
  ASSERT_TRUE(ub.ok) << ub.note;
  EXPECT_GT(RotationErrorDeg(ub.T_cam_srf, D * ua.T_cam_srf), 1.0);  // measured 2.0: held still
}

TEST(PeerOdometry, MethodNamesRoundTrip) {
  for (PeerMethod m : {PeerMethod::kRgbdIcp, PeerMethod::kRgbd, PeerMethod::kIcp}) {
    EXPECT_EQ(ParsePeerMethod(PeerMethodName(m)), m);
    EXPECT_EQ(DefaultPeerOdometryConfig(m).method, m);
  }
  EXPECT_EQ(PeerMethodName(PeerMethod::kRgbdIcp), "opencv-rgbdicp");
  EXPECT_EQ(PeerMethodName(PeerMethod::kRgbd), "opencv-rgbd");
  EXPECT_FALSE(ParsePeerMethod("rgbdicp").has_value());
  EXPECT_FALSE(ParsePeerMethod("").has_value());
}

// Every invalid parameter is an std::invalid_argument that names it.
TEST(PeerOdometry, InvalidConfigsNameTheParameter) {
  EXPECT_NO_THROW(PeerOdometry(DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp)));
  const std::vector<std::pair<std::string, std::function<void(PeerOdometryConfig&)>>> cases = {
      {"min_depth_m", [](PeerOdometryConfig& c) { c.min_depth_m = -1.0; }},
      {"min_depth_m", [](PeerOdometryConfig& c) { c.min_depth_m = std::nan(""); }},
      {"max_depth_m", [](PeerOdometryConfig& c) { c.max_depth_m = 0.05; }},
      {"max_depth_m", [](PeerOdometryConfig& c) { c.max_depth_m = 1e9; }},
      {"max_depth_diff_ratio", [](PeerOdometryConfig& c) { c.max_depth_diff_ratio = 0.0; }},
      {"max_translation_ratio", [](PeerOdometryConfig& c) { c.max_translation_ratio = -0.1; }},
      {"max_rotation_deg", [](PeerOdometryConfig& c) { c.max_rotation_deg = 0.0; }},
      {"max_rotation_deg", [](PeerOdometryConfig& c) { c.max_rotation_deg = 200.0; }},
      {"max_points_part", [](PeerOdometryConfig& c) { c.max_points_part = 1.5; }},
      {"iterations", [](PeerOdometryConfig& c) { c.iterations.clear(); }},
      {"iterations",
       [](PeerOdometryConfig& c) {
         c.iterations = {7, -1, 7, 10};
       }},
      {"iterations",
       [](PeerOdometryConfig& c) {
         c.iterations = {0, 0, 0, 0};
       }},
      {"min_gradient_magnitudes", [](PeerOdometryConfig& c) { c.min_gradient_magnitudes = {10}; }},
      {"min_gradient_magnitudes",
       [](PeerOdometryConfig& c) {
         c.min_gradient_magnitudes = {10, 10, -1, 10};
       }},
  };
  for (const auto& [name, mutate] : cases) {
    PeerOdometryConfig config = DefaultPeerOdometryConfig(PeerMethod::kRgbdIcp);
    mutate(config);
    try {
      PeerOdometry peer(config);
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ncslam
