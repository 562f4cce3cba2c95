// Helpers for the frontend tests: a pinhole camera, depth images of planes, spheres and depth
// steps rendered exactly, textured colour images, and a sequence directory written to disk.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "ncslam/frontends/rgbd_frame.h"
#include "ncslam/io/camera_io.h"
#include "tests/file_test_util.h"

namespace ncslam::test {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

inline Eigen::Matrix3d TestK() {
  Eigen::Matrix3d K;
  K << 600.0, 0.0, 319.5, 0.0, 600.0, 239.5, 0.0, 0.0, 1.0;
  return K;
}

// The ray through pixel (u, v), scaled to z = 1.
inline Eigen::Vector3d Ray(const Eigen::Matrix3d& K, double u, double v) {
  return BackProject(K, u, v, 1.0);
}

// Depth of the plane n . x = d (n unit, d > 0 in front of the camera); 0 where the ray misses.
inline cv::Mat PlaneDepth(const Eigen::Vector3d& n, double d, const Eigen::Matrix3d& K = TestK()) {
  cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double denominator = n.dot(Ray(K, u, v));
      const double z = std::abs(denominator) > 1e-9 ? d / denominator : -1.0;
      if (z > 0.0) depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return depth;
}

// Depth of the front of a sphere (centre c, radius r); 0 where the ray misses.
inline cv::Mat SphereDepth(const Eigen::Vector3d& c, double r, const Eigen::Matrix3d& K = TestK()) {
  cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Eigen::Vector3d ray = Ray(K, u, v);
      // |t ray - c|^2 = r^2: a t^2 - 2 b t + (|c|^2 - r^2) = 0.
      const double a = ray.squaredNorm(), b = ray.dot(c), q = c.squaredNorm() - r * r;
      const double disc = b * b - a * q;
      if (disc < 0.0) continue;
      depth.at<float>(v, u) = static_cast<float>((b - std::sqrt(disc)) / a);
    }
  }
  return depth;
}

// Adds N(0, sigma) to the valid pixels.
inline void AddNoise(cv::Mat& depth, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      float& z = depth.at<float>(v, u);
      if (z > 0.0f) z += noise(rng);
    }
  }
}

// A random blocky texture with blurred edges (corners and blobs for every detector).
inline cv::Mat TexturedImage(unsigned seed, int block = 12) {
  cv::Mat small(kHeight / block + 1, kWidth / block + 1, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(small, cv::RNG::UNIFORM, 0, 256);
  cv::Mat image;
  cv::resize(small, image, cv::Size(), block, block, cv::INTER_NEAREST);
  image = image(cv::Rect(0, 0, kWidth, kHeight)).clone();
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

inline RgbdFrame MakeFrame(const cv::Mat& depth, const cv::Mat& rgb = cv::Mat(),
                           const cv::Mat& mask = cv::Mat()) {
  RgbdFrame frame;
  frame.index = 0;
  frame.depth = depth;
  frame.rgb = rgb.empty() ? cv::Mat(depth.size(), CV_8UC3, cv::Scalar::all(128)) : rgb;
  frame.mask = mask;
  frame.K = TestK();
  return frame;
}

inline double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

inline Eigen::Vector3d At(const cv::Mat& image3f, int v, int u) {
  const cv::Vec3f& x = image3f.at<cv::Vec3f>(v, u);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

// Writes a minimal sequence directory: cam_K.txt, meta.yaml (depth_scale 0.001) and, for each
// frame, rgb/ and depth/ PNGs (and masks/ when `masks`) of a plane at 2 m.
inline void WriteTestSequence(const std::filesystem::path& dir, int frames, bool masks) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  if (masks) fs::create_directories(dir / "masks");
  io::WriteCameraIntrinsics(dir / "cam_K.txt", TestK());
  WriteFile(dir / "meta.yaml", "depth_scale: 0.001\nfps: 30\n");
  for (int k = 0; k < frames; ++k) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", k);
    cv::imwrite((dir / "rgb" / name).string(), TexturedImage(k));
    cv::imwrite((dir / "depth" / name).string(),
                cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(2000 + k)));
    if (masks) {
      cv::Mat mask(kHeight, kWidth, CV_8UC1, cv::Scalar(0));
      mask(cv::Rect(100, 100, 200, 150)).setTo(1);
      cv::imwrite((dir / "masks" / name).string(), mask);
    }
  }
}

}  // namespace ncslam::test
