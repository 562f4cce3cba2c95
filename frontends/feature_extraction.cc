#include "ncslam/frontends/feature_extraction.h"

#include <algorithm>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ncslam {
namespace {

cv::Ptr<cv::Feature2D> CreateDetector(const FeatureConfig& config) {
  switch (config.detector) {
    case FeatureDetector::kOrb:
      return cv::ORB::create(config.max_features, static_cast<float>(config.orb_scale_factor),
                             config.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                             config.orb_fast_threshold);
    case FeatureDetector::kAkaze:
      return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3,
                               static_cast<float>(config.akaze_threshold));
    case FeatureDetector::kSift:
      return cv::SIFT::create(config.max_features, 3, config.sift_contrast_threshold);
  }
  throw std::invalid_argument("ExtractFeatures: unknown detector");
}

}  // namespace

std::string FeatureDetectorName(FeatureDetector detector) {
  switch (detector) {
    case FeatureDetector::kOrb:
      return "orb";
    case FeatureDetector::kAkaze:
      return "akaze";
    case FeatureDetector::kSift:
      return "sift";
  }
  return "unknown";
}

FeatureDetector ParseFeatureDetector(const std::string& name) {
  for (FeatureDetector d :
       {FeatureDetector::kOrb, FeatureDetector::kAkaze, FeatureDetector::kSift}) {
    if (FeatureDetectorName(d) == name) return d;
  }
  throw std::invalid_argument("unknown feature detector '" + name +
                              "'; valid detectors: orb, akaze, sift");
}

FrameFeatures ExtractFeatures(const RgbdFrame& frame, const PreprocessedFrame& preprocessed,
                              const FeatureConfig& config) {
  if (config.max_features < 1 || config.mask_erosion_pixels < 0 || config.lift_search_radius < 0 ||
      config.roi_margin < 0) {
    throw std::invalid_argument(
        "ExtractFeatures: max_features must be >= 1; mask_erosion_pixels, lift_search_radius and "
        "roi_margin >= 0");
  }
  if (frame.rgb.type() != CV_8UC3 || preprocessed.mask.type() != CV_8UC1 ||
      frame.rgb.size() != preprocessed.mask.size() ||
      preprocessed.depth.size() != preprocessed.mask.size()) {
    throw std::invalid_argument(
        "ExtractFeatures: need a CV_8UC3 colour image and a preprocessed frame of its size");
  }
  FrameFeatures out;
  out.index = frame.index;
  cv::Mat mask = preprocessed.mask;
  if (config.mask_erosion_pixels > 0) {
    const int side = 2 * config.mask_erosion_pixels + 1;
    cv::erode(preprocessed.mask, mask,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side)));
  }
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return out;
  const cv::Rect image_rect(0, 0, mask.cols, mask.rows);
  const cv::Rect roi =
      cv::Rect(box.x - config.roi_margin, box.y - config.roi_margin,
               box.width + 2 * config.roi_margin, box.height + 2 * config.roi_margin) &
      image_rect;

  cv::Mat grey;
  cv::cvtColor(frame.rgb(roi), grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  const cv::Ptr<cv::Feature2D> detector = CreateDetector(config);
  detector->detectAndCompute(grey, mask(roi), keypoints, descriptors);
  // The strongest max_features (ORB and SIFT already stop there; AKAZE has no cap).
  std::vector<int> order(keypoints.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return keypoints[a].response > keypoints[b].response; });
  if (static_cast<int>(order.size()) > config.max_features) order.resize(config.max_features);
  out.detected = static_cast<int>(order.size());

  // Lift: the nearest pixel with a valid depth and normal within the search radius.
  const int r = config.lift_search_radius;
  std::vector<int> kept;
  for (const int k : order) {
    cv::KeyPoint& kp = keypoints[k];
    kp.pt += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    const int u0 = cvRound(kp.pt.x), v0 = cvRound(kp.pt.y);
    float best_d2 = 1e30f;
    int best_u = -1, best_v = -1;
    for (int v = std::max(0, v0 - r); v <= std::min(mask.rows - 1, v0 + r); ++v) {
      for (int u = std::max(0, u0 - r); u <= std::min(mask.cols - 1, u0 + r); ++u) {
        if (!(preprocessed.depth.at<float>(v, u) > 0.0f)) continue;
        if (!HasNormal(preprocessed.normals.at<cv::Vec3f>(v, u))) continue;
        const float d2 = (u - kp.pt.x) * (u - kp.pt.x) + (v - kp.pt.y) * (v - kp.pt.y);
        if (d2 < best_d2) {
          best_d2 = d2;
          best_u = u;
          best_v = v;
        }
      }
    }
    if (best_u < 0) continue;
    const double z = preprocessed.depth.at<float>(best_v, best_u);
    const cv::Vec3f& n = preprocessed.normals.at<cv::Vec3f>(best_v, best_u);
    const Eigen::Vector3d n_cam(n[0], n[1], n[2]);
    kept.push_back(k);
    out.keypoints.push_back(kp);
    // The keypoint's ray meets the surface on the tangent plane of the pixel that carries the
    // depth, not at that pixel's z: on a tilted surface seen through sparse lidar rows the two
    // differ by up to the depth gradient times the search radius, a bias that changes with the
    // viewpoint (centimetres at 40 m).
    const Eigen::Vector3d ray = BackProject(frame.K, kp.pt.x, kp.pt.y, 1.0);
    const Eigen::Vector3d p_nb = BackProject(frame.K, best_u, best_v, z);
    const double n_dot_ray = n_cam.dot(ray);
    const double t = n_dot_ray != 0.0 ? n_cam.dot(p_nb) / n_dot_ray : z;
    const bool plane_ok = std::abs(n_dot_ray) > config.min_plane_cos * ray.norm() &&
                          std::abs(t - z) <= config.max_plane_correction * z;
    out.p_cam.push_back(plane_ok ? Eigen::Vector3d(t * ray)
                                 : BackProject(frame.K, kp.pt.x, kp.pt.y, z));
    out.n_cam.push_back(n_cam);
  }
  out.descriptors = cv::Mat(static_cast<int>(kept.size()), descriptors.cols, descriptors.type());
  for (size_t row = 0; row < kept.size(); ++row) {
    descriptors.row(kept[row]).copyTo(out.descriptors.row(static_cast<int>(row)));
  }
  return out;
}

}  // namespace ncslam
