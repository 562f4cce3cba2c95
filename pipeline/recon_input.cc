#include "ncslam/pipeline/recon_input.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/recon/reconstruction_round.h"

namespace ncslam {

int ChooseImageStride(const cv::Mat& target_depth, const Eigen::Matrix3d& K,
                      const recon::ReconConfig& config) {
  if (config.image_stride > 0) return config.image_stride;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  std::vector<float> depths;
  for (int v = 0; v < target_depth.rows; v += 4) {
    for (int u = 0; u < target_depth.cols; u += 4) {
      const float d = target_depth.at<float>(v, u);
      if (!(d > 0.0f)) continue;
      const Eigen::Vector3d p = BackProject(K, u, v, d);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      depths.push_back(d);
    }
  }
  if (depths.empty()) return 1;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double footprint = depths[depths.size() / 2] / K(0, 0);  // metres per pixel
  const double h = recon::ChooseVoxelSize((hi - lo).norm(), config);
  return std::max(1, static_cast<int>(std::floor(0.5 * h / footprint)));
}

std::shared_ptr<recon::KeyframeImage> MakeKeyframeImage(const RgbdFrame& frame,
                                                        const cv::Mat& target_depth,
                                                        const cv::Mat& target_normals, int stride) {
  const bool has_normals = !target_normals.empty();
  if (target_depth.type() != CV_32FC1 || target_depth.size() != frame.rgb.size() ||
      frame.rgb.type() != CV_8UC3 ||
      (has_normals &&
       (target_normals.type() != CV_32FC3 || target_normals.size() != frame.rgb.size()))) {
    throw std::invalid_argument("MakeKeyframeImage: frame " + std::to_string(frame.index) +
                                " needs a CV_32FC1 depth of the colour image's size");
  }
  stride = std::max(stride, 1);
  auto image = std::make_shared<recon::KeyframeImage>();
  image->frame = frame.index;
  // The target's bounding box, one kept pixel of margin (the depth normals use neighbours).
  int u0 = target_depth.cols, v0 = target_depth.rows, u1 = -1, v1 = -1;
  for (int v = 0; v < target_depth.rows; ++v) {
    const float* row = target_depth.ptr<float>(v);
    for (int u = 0; u < target_depth.cols; ++u) {
      if (!(row[u] > 0.0f)) continue;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
  }
  if (u1 < 0) return image;
  u0 = std::max(0, u0 - stride), v0 = std::max(0, v0 - stride);
  u1 = std::min(target_depth.cols - 1, u1 + stride),
  v1 = std::min(target_depth.rows - 1, v1 + stride);
  image->width = (u1 - u0) / stride + 1;
  image->height = (v1 - v0) / stride + 1;
  // Kept pixel (i, j) is pixel (u0 + s i, v0 + s j): fx' = fx / s, cx' = (cx - u0) / s.
  image->K = frame.K;
  image->K(0, 0) /= stride, image->K(1, 1) /= stride;
  image->K(0, 1) /= stride;
  image->K(0, 2) = (frame.K(0, 2) - u0) / stride;
  image->K(1, 2) = (frame.K(1, 2) - v0) / stride;
  const size_t n = static_cast<size_t>(image->width) * image->height;
  image->depth.resize(n);
  image->rgb.resize(n);
  if (has_normals) image->normals.resize(n);
  for (int j = 0; j < image->height; ++j) {
    for (int i = 0; i < image->width; ++i) {
      const int u = u0 + stride * i, v = v0 + stride * j;
      const size_t k = static_cast<size_t>(j) * image->width + i;
      const float d = target_depth.at<float>(v, u);
      image->depth[k] = d > 0.0f && std::isfinite(d) ? d : 0.0f;
      const cv::Vec3b bgr = frame.rgb.at<cv::Vec3b>(v, u);
      image->rgb[k] = recon::PackedColour(bgr[2], bgr[1], bgr[0]);
      if (has_normals) {
        const cv::Vec3f n = target_normals.at<cv::Vec3f>(v, u);
        image->normals[k] = recon::KeyframeImage::PackNormal(Eigen::Vector3f(n[0], n[1], n[2]));
      }
    }
  }
  return image;
}

}  // namespace ncslam
