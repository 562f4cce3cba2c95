#include "ncslam/frontends/opencv_odometry.h"

#include <fmt/format.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/depth.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace ncslam {
namespace {

namespace rgbd = cv::rgbd;

// The pixels OpenCV may use: the target's valid depth, and what the gates and the SRF need.
struct TargetDepth {
  cv::Mat depth;  // CV_32FC1, 0 where invalid (non-finite, out of range, outside the mask)
  cv::Mat mask;   // CV_8UC1, 255 where depth is valid
  int count = 0;
  double median = 0.0;  // metres
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

TargetDepth ValidTargetDepth(const RgbdFrame& frame, const PeerOdometryConfig& config) {
  TargetDepth out;
  out.depth = cv::Mat(frame.depth.size(), CV_32FC1, cv::Scalar(0.0f));
  out.mask = cv::Mat(frame.depth.size(), CV_8UC1, cv::Scalar(0));
  std::vector<float> depths;
  depths.reserve(frame.depth.total() / 4);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < frame.depth.rows; ++v) {
    const float* z = frame.depth.ptr<float>(v);
    const uchar* m = frame.mask.empty() ? nullptr : frame.mask.ptr<uchar>(v);
    float* d = out.depth.ptr<float>(v);
    uchar* valid = out.mask.ptr<uchar>(v);
    for (int u = 0; u < frame.depth.cols; ++u) {
      if (!std::isfinite(z[u]) || !(z[u] >= config.min_depth_m && z[u] <= config.max_depth_m) ||
          (m != nullptr && m[u] == 0)) {
        continue;
      }
      d[u] = z[u];
      valid[u] = 255;
      depths.push_back(z[u]);
      sum += BackProject(frame.K, u, v, z[u]);
    }
  }
  out.count = static_cast<int>(depths.size());
  if (out.count == 0) return out;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  out.median = depths[depths.size() / 2];
  out.centroid = sum / out.count;
  return out;
}

// Why OpenCV cannot take the frame, or "".
std::string CheckFrame(const RgbdFrame& frame) {
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1) return "depth is not CV_32FC1";
  if (frame.rgb.empty() || (frame.rgb.type() != CV_8UC3 && frame.rgb.type() != CV_8UC1)) {
    return "rgb is not CV_8UC3 (or CV_8UC1)";
  }
  if (frame.rgb.size() != frame.depth.size()) return "rgb and depth differ in size";
  if (!frame.mask.empty() &&
      (frame.mask.type() != CV_8UC1 || frame.mask.size() != frame.depth.size())) {
    return "mask is not CV_8UC1 of the depth's size";
  }
  if (!frame.K.allFinite() || !(frame.K(0, 0) > 0.0) || !(frame.K(1, 1) > 0.0)) {
    return "invalid intrinsics K";
  }
  return "";
}

cv::Mat CameraMatrix(const Eigen::Matrix3d& K) {
  cv::Mat out(3, 3, CV_64FC1);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = K(r, c);
  }
  return out;
}

void CheckRange(const char* name, double value, double min, double max, bool min_open) {
  const bool above = min_open ? value > min : value >= min;
  if (!(above && value <= max)) {  // false for NaN
    throw std::invalid_argument(
        fmt::format("PeerOdometryConfig: {} must be in {}{:g}, {:g}] (got {:g})", name,
                    min_open ? "(" : "[", min, max, value));
  }
}

}  // namespace

std::string PeerMethodName(PeerMethod method) {
  switch (method) {
    case PeerMethod::kRgbdIcp:
      return "opencv-rgbdicp";
    case PeerMethod::kRgbd:
      return "opencv-rgbd";
    case PeerMethod::kIcp:
      return "opencv-icp";
  }
  return "unknown";
}

std::optional<PeerMethod> ParsePeerMethod(const std::string& name) {
  for (PeerMethod m : {PeerMethod::kRgbdIcp, PeerMethod::kRgbd, PeerMethod::kIcp}) {
    if (name == PeerMethodName(m)) return m;
  }
  return std::nullopt;
}

PeerOdometryConfig DefaultPeerOdometryConfig(PeerMethod method) {
  PeerOdometryConfig config;
  config.method = method;
  if (method == PeerMethod::kRgbd) config.max_depth_diff_ratio = 0.02;
  return config;
}

void ValidatePeerOdometryConfig(const PeerOdometryConfig& c) {
  if (c.method != PeerMethod::kRgbdIcp && c.method != PeerMethod::kRgbd &&
      c.method != PeerMethod::kIcp) {
    throw std::invalid_argument("PeerOdometryConfig: method is not a PeerMethod");
  }
  CheckRange("min_depth_m", c.min_depth_m, 0.0, 1e5, false);
  CheckRange("max_depth_m", c.max_depth_m, c.min_depth_m, 1e5, true);
  CheckRange("max_depth_diff_ratio", c.max_depth_diff_ratio, 0.0, 10.0, true);
  CheckRange("max_translation_ratio", c.max_translation_ratio, 0.0, 100.0, true);
  CheckRange("max_rotation_deg", c.max_rotation_deg, 0.0, 180.0, true);
  CheckRange("max_points_part", c.max_points_part, 0.0, 1.0, true);
  // Each level halves the image: 8 levels bring 640x480 to 5x4 pixels.
  if (c.iterations.empty() || c.iterations.size() > 8) {
    throw std::invalid_argument(fmt::format(
        "PeerOdometryConfig: iterations must have 1 to 8 levels (got {})", c.iterations.size()));
  }
  int total = 0;
  for (int n : c.iterations) {
    CheckRange("iterations", n, 0, 1000, false);
    total += n;
  }
  if (total == 0) throw std::invalid_argument("PeerOdometryConfig: iterations are all 0");
  if (c.method != PeerMethod::kIcp && c.min_gradient_magnitudes.size() != c.iterations.size()) {
    throw std::invalid_argument(
        fmt::format("PeerOdometryConfig: min_gradient_magnitudes must have one entry per level of "
                    "iterations ({}, got {})",
                    c.iterations.size(), c.min_gradient_magnitudes.size()));
  }
  for (double g : c.min_gradient_magnitudes)
    CheckRange("min_gradient_magnitudes", g, 0.0, 1e4, false);
}

struct PeerOdometry::State {
  cv::Ptr<rgbd::Odometry> odometry;
  bool initialised = false;
  SE3 T_cam_srf;  // the last pose (of the reference, or held since)
  // The reference: the last frame with valid depth. Its cache (pyramids, normals) is kept: it
  // was built when the frame was compute()'s dst and serves again as src.
  cv::Ptr<rgbd::OdometryFrame> reference;
  double reference_median = 0.0;
  cv::Size reference_size;
  Eigen::Matrix3d reference_K = Eigen::Matrix3d::Identity();
};

PeerOdometry::PeerOdometry(const PeerOdometryConfig& config)
    : config_(config), state_(std::make_unique<State>()) {
  ValidatePeerOdometryConfig(config_);
  const std::vector<float> gradients(config_.min_gradient_magnitudes.begin(),
                                     config_.min_gradient_magnitudes.end());
  const auto min_depth = static_cast<float>(config_.min_depth_m);
  const auto max_depth = static_cast<float>(config_.max_depth_m);
  const auto part = static_cast<float>(config_.max_points_part);
  // The depth gate and the translation limit are set per frame (relative to the target depth).
  switch (config_.method) {
    case PeerMethod::kRgbdIcp: {
      auto o = rgbd::RgbdICPOdometry::create(cv::Mat(), min_depth, max_depth, 1.0f, part,
                                             config_.iterations, gradients);
      o->setMaxRotation(config_.max_rotation_deg);
      state_->odometry = o;
      break;
    }
    case PeerMethod::kRgbd: {
      auto o = rgbd::RgbdOdometry::create(cv::Mat(), min_depth, max_depth, 1.0f, config_.iterations,
                                          gradients, part);
      o->setMaxRotation(config_.max_rotation_deg);
      state_->odometry = o;
      break;
    }
    case PeerMethod::kIcp: {
      auto o = rgbd::ICPOdometry::create(cv::Mat(), min_depth, max_depth, 1.0f, part,
                                         config_.iterations);
      o->setMaxRotation(config_.max_rotation_deg);
      state_->odometry = o;
      break;
    }
  }
}

PeerOdometry::~PeerOdometry() = default;

namespace {

// Sets the gates that scale with the target depth; OpenCV has them per class, not in Odometry.
template <class Odometry>
bool SetGates(rgbd::Odometry& odometry, double max_depth_diff, double max_translation) {
  auto* o = dynamic_cast<Odometry*>(&odometry);
  if (o == nullptr) return false;
  o->setMaxDepthDiff(max_depth_diff);
  o->setMaxTranslation(max_translation);
  return true;
}

void SetGates(rgbd::Odometry& odometry, double max_depth_diff, double max_translation) {
  SetGates<rgbd::RgbdICPOdometry>(odometry, max_depth_diff, max_translation) ||
      SetGates<rgbd::RgbdOdometry>(odometry, max_depth_diff, max_translation) ||
      SetGates<rgbd::ICPOdometry>(odometry, max_depth_diff, max_translation);
}

}  // namespace

PeerResult PeerOdometry::Track(const RgbdFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  State& s = *state_;
  PeerResult result;
  result.frame_index = frame.index;
  const auto finish = [&](bool ok, std::string note) {
    result.ok = ok;
    result.has_pose = s.initialised;
    result.T_cam_srf = s.T_cam_srf;
    result.note = std::move(note);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };

  const std::string malformed = CheckFrame(frame);
  if (!malformed.empty()) return finish(false, "malformed frame: " + malformed);
  const TargetDepth target = ValidTargetDepth(frame, config_);
  if (target.count == 0) {
    return finish(false,
                  frame.mask.empty() ? "no valid depth" : "no valid depth in the target mask");
  }

  cv::Mat image;  // OpenCV's photometric term takes 8-bit grey; ICP alone takes none
  if (config_.method != PeerMethod::kIcp) {
    if (frame.rgb.channels() == 3) {
      cv::cvtColor(frame.rgb, image, cv::COLOR_BGR2GRAY);
    } else {
      image = frame.rgb;
    }
  }
  cv::Ptr<rgbd::OdometryFrame> current =
      rgbd::OdometryFrame::create(image, target.depth, target.mask, cv::Mat(), frame.index);
  const auto make_reference = [&] {
    s.reference = current;
    s.reference_median = target.median;
    s.reference_size = frame.depth.size();
    s.reference_K = frame.K;
  };

  if (!s.initialised) {
    s.initialised = true;
    s.T_cam_srf = SE3(Eigen::Quaterniond::Identity(), target.centroid);
    s.odometry->setCameraMatrix(CameraMatrix(frame.K));
    make_reference();
    return finish(true, "defines the SRF");
  }
  if (frame.depth.size() != s.reference_size || !frame.K.isApprox(s.reference_K, 1e-12)) {
    s.odometry->setCameraMatrix(CameraMatrix(frame.K));
    make_reference();
    return finish(false, "image size or intrinsics differ from the reference frame's");
  }

  const double max_translation = config_.max_translation_ratio * s.reference_median;
  SetGates(*s.odometry, config_.max_depth_diff_ratio * s.reference_median, max_translation);
  cv::Mat Rt;
  bool ok = false;
  std::string why;
  try {
    ok = s.odometry->compute(s.reference, current, Rt);
  } catch (const cv::Exception& e) {
    why = std::string("OpenCV error: ") + e.what();
  }
  SE3 T_cur_ref;
  if (ok) {
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T(r, c) = Rt.at<double>(r, c);
    }
    try {
      T_cur_ref = SE3::FromMatrix(T);
    } catch (const std::invalid_argument&) {
      ok = false;
      why = "OpenCV's Rt is not a rigid transform";
    }
  } else if (why.empty() && Rt.rows == 4 && Rt.cols == 4 && Rt.type() == CV_64FC1) {
    // compute() writes its estimate also when it rejects it: the identity means that no level
    // had enough correspondences, anything else that the motion broke a limit.
    const cv::Mat rotation = Rt(cv::Rect(0, 0, 3, 3)).clone();
    cv::Mat rvec;
    cv::Rodrigues(rotation, rvec);
    const double angle = cv::norm(rvec) * 180.0 / M_PI;
    const double shift = cv::norm(Rt(cv::Rect(3, 0, 1, 3)));
    if (cv::norm(Rt, cv::Mat::eye(4, 4, CV_64FC1), cv::NORM_INF) == 0.0) {
      why = "too few correspondences";
    } else {
      why = fmt::format(
          "motion beyond the limits: {:.3g} m, {:.3g} deg (max_translation_ratio x target depth "
          "= {:.3g} m, max_rotation_deg = {:.3g})",
          shift, angle, max_translation, config_.max_rotation_deg);
    }
  }
  make_reference();
  if (!ok) return finish(false, "compute() failed: " + (why.empty() ? "unknown" : why));
  s.T_cam_srf = T_cur_ref * s.T_cam_srf;
  return finish(true, "");
}

}  // namespace ncslam
