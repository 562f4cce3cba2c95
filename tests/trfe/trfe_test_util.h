// Helpers for the TRFE-Net tests: a network small enough to run in milliseconds, seeded random
// rotations, and anisotropic clouds whose principal axes and skewness signs are known.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "ncslam/frontends/trfe/pca_frame.h"
#include "ncslam/frontends/trfe/trfe_net.h"

namespace ncslam::test {

// Every width and count small; 2 attention layers. Needs clouds of >= 64 points.
inline trfe::TrfeNetOptions SmallNetOptions() {
  trfe::TrfeNetOptions o;
  o.embed_dim = 8;
  o.group1_dim = 16;
  o.group2_dim = 16;
  o.group1_centres = 64;
  o.group2_centres = 32;
  o.neighbours = 4;
  o.attention_layers = 2;
  o.fused_dim = 16;
  o.head_hidden = 16;
  return o;
}

inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

inline Eigen::Matrix3d AngleAxis(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Points in a local frame L with standard deviations `sigma` along its axes and a positive
// third moment along local x and y (centred exponential draws; Gaussian along z), rotated into
// the cloud frame by R_cloud_L. Normals are random unit vectors. The principal axes of the
// result are R_cloud_L's columns (largest sigma first), each pointing to its positive skew.
inline trfe::CloudMatrix6f SkewedCloud(int rows, const Eigen::Vector3d& sigma,
                                       const Eigen::Matrix3d& R_cloud_L, std::mt19937& rng) {
  std::exponential_distribution<double> e(1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  trfe::CloudMatrix6f cloud(rows, 6);
  for (int i = 0; i < rows; ++i) {
    const Eigen::Vector3d p_L(sigma.x() * (e(rng) - 1.0), sigma.y() * (e(rng) - 1.0),
                              sigma.z() * n(rng));
    const Eigen::Vector3d n_L = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    cloud.block<1, 3>(i, 0) = (R_cloud_L * p_L).transpose().cast<float>();
    cloud.block<1, 3>(i, 3) = (R_cloud_L * n_L).transpose().cast<float>();
  }
  return cloud;
}

// The angle (radians) between two directions.
inline double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// A fresh folder for the running test, removed with the object.
class ScopedTempDir {
 public:
  ScopedTempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests: "Suite/Name/0"
    path_ = std::filesystem::temp_directory_path() /
            ("ncslam_trfe_test_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScopedTempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void ExpectProperRotation(const Eigen::Matrix3d& R, double tolerance = 1e-5) {
  EXPECT_TRUE((R.transpose() * R).isIdentity(tolerance)) << R;
  EXPECT_NEAR(R.determinant(), 1.0, tolerance) << R;
}

}  // namespace ncslam::test
