#include "ncslam/frontends/preprocess.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ncslam {
namespace {

// PreprocessStats::far_depth and far_depth_noise: the input depth's noise over the kept pixels
// at or beyond the 75th percentile of the kept depths.
void FarDepthNoise(const cv::Mat& input, const cv::Mat& kept, const DepthDenoiseConfig& config,
                   PreprocessStats& stats) {
  std::vector<float> z;
  for (int v = 0; v < kept.rows; ++v) {
    const float* row = kept.ptr<float>(v);
    for (int u = 0; u < kept.cols; ++u) {
      if (row[u] > 0.0f) z.push_back(row[u]);
    }
  }
  if (z.empty()) return;
  auto quartile = z.begin() + (3 * z.size()) / 4;
  std::nth_element(z.begin(), quartile, z.end());
  stats.far_depth = *quartile;
  if (!config.estimate_noise) return;
  cv::Mat far = cv::Mat::zeros(input.size(), CV_32FC1);
  input.copyTo(far, kept > 0.0f);
  const std::optional<double> sigma =
      EstimateDepthNoise(far, std::max(1, config.min_noise_samples / 4), 2, *quartile);
  stats.far_depth_noise = sigma.value_or(0.0);
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void CheckFrame(const RgbdFrame& frame) {
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1) {
    throw std::invalid_argument("Preprocess: frame depth must be a non-empty CV_32FC1 image");
  }
  if (!frame.rgb.empty() && frame.rgb.size() != frame.depth.size()) {
    throw std::invalid_argument("Preprocess: colour and depth images differ in size");
  }
  if (!frame.mask.empty() &&
      (frame.mask.type() != CV_8UC1 || frame.mask.size() != frame.depth.size())) {
    throw std::invalid_argument("Preprocess: mask must be CV_8UC1 of the depth image's size");
  }
}

// Sets to 255 the zero pixels of `mask` that are not connected (4-neighbours) to the border
// of its bounding box: the holes enclosed by the region.
void FillEnclosedHoles(cv::Mat& mask) {
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return;
  // The box with a 1-pixel frame of background, flooded from its corner.
  cv::Mat background(box.height + 2, box.width + 2, CV_8UC1, cv::Scalar(0));
  cv::Mat inner = background(cv::Rect(1, 1, box.width, box.height));
  inner.setTo(255, mask(box) == 0);
  background.row(0).setTo(255);
  background.row(background.rows - 1).setTo(255);
  background.col(0).setTo(255);
  background.col(background.cols - 1).setTo(255);
  cv::floodFill(background, cv::Point(0, 0), cv::Scalar(0), nullptr, cv::Scalar(), cv::Scalar(), 4);
  mask(box).setTo(255, inner);  // what the flood did not reach is enclosed
}

}  // namespace

PreprocessedFrame Preprocess(const RgbdFrame& frame, const PreprocessConfig& config) {
  CheckFrame(frame);
  if (!(config.min_depth >= 0.0) || !(config.max_depth > config.min_depth) ||
      config.mask_close_pixels < 0) {
    throw std::invalid_argument(
        "Preprocess: need 0 <= min_depth < max_depth and mask_close_pixels >= 0");
  }
  const auto start = std::chrono::steady_clock::now();
  PreprocessedFrame out;
  out.index = frame.index;
  PreprocessStats& stats = out.stats;

  // 1. Range gate (and the given mask).
  cv::Mat depth = frame.depth.clone();
  const float min_depth = static_cast<float>(config.min_depth);
  const float max_depth = static_cast<float>(config.max_depth);
  for (int v = 0; v < depth.rows; ++v) {
    float* row = depth.ptr<float>(v);
    const uchar* mask_row = frame.mask.empty() ? nullptr : frame.mask.ptr<uchar>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float z = row[u];
      if (!(z > 0.0f)) {
        row[u] = 0.0f;  // also NaN
        continue;
      }
      ++stats.input_valid;
      if (!std::isfinite(z) || z < min_depth || z > max_depth ||
          (mask_row != nullptr && mask_row[u] == 0)) {
        row[u] = 0.0f;
        ++stats.removed_range;
      }
    }
  }

  // 2. Denoising.
  auto t = std::chrono::steady_clock::now();
  const cv::Mat input = depth;
  depth = DenoiseDepth(depth, config.denoise, &stats.depth_noise);
  stats.ms_denoise = MsSince(t);

  // 3., 4. Flying pixels and isolated outliers.
  t = std::chrono::steady_clock::now();
  stats.removed_flying = RemoveFlyingPixels(depth, config.flying_pixels);
  const DepthOutlierStats outlier_stats = RemoveDepthOutliers(depth, config.outliers);
  stats.removed_small = outlier_stats.removed_small;
  stats.removed_far = outlier_stats.removed_far;
  stats.median_depth = outlier_stats.median_depth;
  FarDepthNoise(input, depth, config.denoise, stats);
  stats.ms_outliers = MsSince(t);

  // 5. Cloud and normals.
  t = std::chrono::steady_clock::now();
  out.points = BackProjectDepth(depth, frame.K);
  out.normals = ComputeNormals(depth, out.points, config.normals);
  stats.ms_normals = MsSince(t);

  // 6. Target mask: the closed valid region, within the given mask.
  cv::Mat valid = depth > 0.0f;
  if (config.mask_close_pixels > 0) {
    const int side = 2 * config.mask_close_pixels + 1;
    cv::morphologyEx(valid, out.mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side)));
  } else {
    out.mask = valid;
  }
  if (config.fill_holes) FillEnclosedHoles(out.mask);
  if (!frame.mask.empty()) out.mask &= frame.mask;

  // 7. Centroid.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < depth.rows; ++v) {
    const float* z_row = depth.ptr<float>(v);
    const cv::Vec3f* p_row = out.points.ptr<cv::Vec3f>(v);
    const cv::Vec3f* n_row = out.normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (!(z_row[u] > 0.0f)) continue;
      ++stats.valid;
      if (n_row[u][2] != 0.0f || n_row[u][0] != 0.0f || n_row[u][1] != 0.0f) ++stats.with_normal;
      sum += Eigen::Vector3d(p_row[u][0], p_row[u][1], p_row[u][2]);
    }
  }
  out.num_points = stats.valid;
  if (stats.valid > 0) out.centroid_cam = sum / stats.valid;
  out.depth = depth;
  stats.ms_total = MsSince(start);
  return out;
}

OrientedCloud ExtractCloud(const PreprocessedFrame& frame, int stride) {
  if (stride < 1) throw std::invalid_argument("ExtractCloud: stride must be >= 1");
  OrientedCloud cloud;
  for (int v = 0; v < frame.depth.rows; v += stride) {
    const cv::Vec3f* p_row = frame.points.ptr<cv::Vec3f>(v);
    const cv::Vec3f* n_row = frame.normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < frame.depth.cols; u += stride) {
      const cv::Vec3f& n = n_row[u];
      if (!HasNormal(n)) continue;
      cloud.p_cam.emplace_back(p_row[u][0], p_row[u][1], p_row[u][2]);
      cloud.n_cam.emplace_back(n[0], n[1], n[2]);
    }
  }
  return cloud;
}

}  // namespace ncslam
