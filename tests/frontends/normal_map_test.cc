#include "ncslam/frontends/normal_map.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

using test::AngleDeg;
using test::At;

TEST(NormalMapTest, BackProjectionInvertsTheProjection) {
  const cv::Mat depth = test::SphereDepth(Eigen::Vector3d(0.2, -0.1, 3.0), 1.0);
  const cv::Mat points = BackProjectDepth(depth, test::TestK());
  const Eigen::Matrix3d K = test::TestK();
  for (int v = 0; v < test::kHeight; v += 37) {
    for (int u = 0; u < test::kWidth; u += 41) {
      const Eigen::Vector3d p = At(points, v, u);
      if (depth.at<float>(v, u) == 0.0f) {
        EXPECT_EQ(p, Eigen::Vector3d::Zero());
        continue;
      }
      EXPECT_NEAR(p.z(), depth.at<float>(v, u), 1e-6);
      const Eigen::Vector3d uv = K * p / p.z();
      EXPECT_NEAR(uv.x(), u, 1e-4);
      EXPECT_NEAR(uv.y(), v, 1e-4);
    }
  }
}

TEST(NormalMapTest, PlaneNormalsAreExactAndFaceTheCamera) {
  const Eigen::Vector3d n_plane = Eigen::Vector3d(0.4, -0.3, 1.0).normalized();  // away
  const cv::Mat depth = test::PlaneDepth(n_plane, 5.0);
  const cv::Mat normals = ComputeNormals(depth, BackProjectDepth(depth, test::TestK()), {});
  // Everywhere, the image border included (one-sided differences there).
  for (int v = 0; v < test::kHeight; ++v) {
    for (int u = 0; u < test::kWidth; ++u) {
      const Eigen::Vector3d n = At(normals, v, u);
      ASSERT_NEAR(n.norm(), 1.0, 1e-5);
      ASSERT_LT(AngleDeg(n, -n_plane), 0.05) << u << "," << v;
    }
  }
}

TEST(NormalMapTest, SphereNormalsWithin1Degree) {
  const Eigen::Vector3d c(0.1, 0.05, 2.0);
  const double r = 0.6;
  const cv::Mat depth = test::SphereDepth(c, r);
  const cv::Mat points = BackProjectDepth(depth, test::TestK());
  const cv::Mat normals = ComputeNormals(depth, points, {});
  int valid = 0, inside = 0;
  double worst = 0.0;
  for (int v = 0; v < test::kHeight; ++v) {
    for (int u = 0; u < test::kWidth; ++u) {
      const Eigen::Vector3d p = At(points, v, u);
      if (p.z() == 0.0) continue;
      const Eigen::Vector3d n_true = (p - c).normalized();
      // Away from the silhouette (where the ray grazes the sphere).
      if (-n_true.dot(p.normalized()) < 0.5) continue;
      ++inside;
      const Eigen::Vector3d n = At(normals, v, u);
      ASSERT_NE(n, Eigen::Vector3d::Zero()) << u << "," << v;
      ++valid;
      worst = std::max(worst, AngleDeg(n, n_true));
    }
  }
  EXPECT_GT(inside, 50000);
  EXPECT_EQ(valid, inside);
  EXPECT_LT(worst, 1.0);
}

TEST(NormalMapTest, SparseRowsStillGiveNormals) {
  const Eigen::Vector3d n_plane = Eigen::Vector3d(-0.2, 0.5, 1.0).normalized();
  cv::Mat depth = test::PlaneDepth(n_plane, 20.0);
  for (int v = 1; v < test::kHeight; v += 2) depth.row(v).setTo(0.0f);
  const cv::Mat normals = ComputeNormals(depth, BackProjectDepth(depth, test::TestK()), {});
  for (int v = 4; v < test::kHeight - 4; v += 2) {
    for (int u = 4; u < test::kWidth - 4; u += 5) {
      ASSERT_LT(AngleDeg(At(normals, v, u), -n_plane), 0.05) << u << "," << v;
    }
  }
}

TEST(NormalMapTest, NeighboursAcrossADepthEdgeAreNotUsed) {
  // Two fronto-parallel planes, 4 m and 5 m: every normal is (0, 0, -1), also at the edge,
  // where the side across it is left out (one-sided difference), not bent towards the other.
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(4.0f));
  depth(cv::Rect(320, 0, 320, test::kHeight)).setTo(5.0f);
  const cv::Mat normals = ComputeNormals(depth, BackProjectDepth(depth, test::TestK()), {});
  for (int v = 5; v < test::kHeight - 5; v += 10) {
    for (int u = 316; u < 324; ++u) {
      const Eigen::Vector3d n = At(normals, v, u);
      ASSERT_NEAR(n.norm(), 1.0, 1e-5) << u << "," << v;
      ASSERT_LT(AngleDeg(n, Eigen::Vector3d(0, 0, -1)), 1e-3) << u << "," << v;
    }
  }
  // An isolated pixel has no neighbours: no normal.
  cv::Mat lonely(20, 20, CV_32FC1, cv::Scalar(0.0f));
  lonely.at<float>(10, 10) = 3.0f;
  const cv::Mat none = ComputeNormals(lonely, BackProjectDepth(lonely, test::TestK()), {});
  EXPECT_EQ(At(none, 10, 10), Eigen::Vector3d::Zero());
}

TEST(NormalMapTest, NoisySphereNormalsImproveWithTheStep) {
  const Eigen::Vector3d c(0.0, 0.0, 6.0);
  cv::Mat depth = test::SphereDepth(c, 2.0);
  test::AddNoise(depth, 0.003, 5);
  const cv::Mat points = BackProjectDepth(depth, test::TestK());
  auto median_error = [&](int step) {
    NormalConfig config;
    config.step = step;
    const cv::Mat normals = ComputeNormals(depth, points, config);
    std::vector<double> errors;
    for (int v = 0; v < test::kHeight; v += 3) {
      for (int u = 0; u < test::kWidth; u += 3) {
        const Eigen::Vector3d n = At(normals, v, u);
        if (n == Eigen::Vector3d::Zero()) continue;
        errors.push_back(AngleDeg(n, (At(points, v, u) - c).normalized()));
      }
    }
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return errors[errors.size() / 2];
  };
  const double e1 = median_error(1), e3 = median_error(3);
  EXPECT_LT(e3, 0.5 * e1);
}

}  // namespace
}  // namespace ncslam
