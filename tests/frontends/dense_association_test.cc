#include "ncslam/frontends/dense_association.h"

#include <gtest/gtest.h>

#include "ncslam/frontends/keyframe_graph.h"
#include "ncslam/frontends/preprocess.h"
#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

// Three spheres (together they fix all six degrees of freedom), moved by T in the camera frame.
cv::Mat SpheresDepth(const SE3& T) {
  const std::vector<Eigen::Vector3d> centres{{-0.6, 0.0, 3.0}, {0.6, 0.1, 3.2}, {0.0, -0.5, 2.9}};
  cv::Mat depth;
  for (const Eigen::Vector3d& c : centres) {
    const cv::Mat one = test::SphereDepth(T * c, 0.35);
    if (depth.empty()) {
      depth = one.clone();
      continue;
    }
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const float z = one.at<float>(v, u);
        float& d = depth.at<float>(v, u);
        if (z > 0.0f && (d == 0.0f || z < d)) d = z;
      }
    }
  }
  return depth;
}

PreprocessedFrame Frame(const SE3& T) { return Preprocess(test::MakeFrame(SpheresDepth(T)), {}); }

const DenseGates kGates{0.1, 0.05};

TEST(DenseAssociation, SameViewAssociatesEveryPointWithItself) {
  const PreprocessedFrame pre = Frame(SE3());
  const OrientedCloud cloud = ExtractCloud(pre, 6);
  ASSERT_GT(cloud.p_cam.size(), 300u);
  const std::vector<PointMatch> matches =
      AssociateProjective(cloud.p_cam, cloud.n_cam, SE3(), pre, test::TestK(), kGates, {});
  // Points at the very rim may lose their normal to the grazing-angle test; all others match.
  EXPECT_GT(matches.size(), 0.95 * cloud.p_cam.size());
  for (const PointMatch& m : matches) {
    EXPECT_LT((m.p_i - m.p_j).norm(), 1e-4);
    EXPECT_GT(m.n_i.dot(m.n_j), 0.999);
  }
}

TEST(DenseAssociation, GatesRejectFarPointsAndOpposedNormals) {
  const PreprocessedFrame pre = Frame(SE3());
  const OrientedCloud cloud = ExtractCloud(pre, 6);
  const Eigen::Matrix3d K = test::TestK();
  // 20 cm towards the camera: beyond a 10 cm distance gate, inside a 1 m one.
  const SE3 shift(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -0.2));
  EXPECT_TRUE(AssociateProjective(cloud.p_cam, cloud.n_cam, shift, pre, K, kGates, {}).empty());
  EXPECT_GT(AssociateProjective(cloud.p_cam, cloud.n_cam, shift, pre, K, {1.0, 1.0}, {}).size(),
            300u);
  // Normals of the other side of the surface (the back of a thin panel): none.
  std::vector<Eigen::Vector3d> flipped;
  for (const Eigen::Vector3d& n : cloud.n_cam) flipped.push_back(-n);
  EXPECT_TRUE(AssociateProjective(cloud.p_cam, flipped, SE3(), pre, K, kGates, {}).empty());
}

// ICP rounds in the keyframe graph: association under the estimate, point-to-plane solve of the
// current frame's window, repeat; from 2 degrees and 4 cm off, the relative pose of the two
// views is recovered.
TEST(DenseAssociation, IcpRoundsRecoverTheRelativePose) {
  const SE3 motion(SO3Exp(Eigen::Vector3d(0.02, -0.03, 0.04)), Eigen::Vector3d(0.05, -0.03, 0.1));
  const PreprocessedFrame ref = Frame(SE3()), cur = Frame(motion);
  const OrientedCloud cloud = ExtractCloud(ref, 4);
  GraphConfig config;
  config.huber_width = 0.005;
  KeyframeGraph graph(config);
  graph.AddFrame(0, SE3());
  graph.SetFixed(0, true);
  graph.AddFrame(1, motion * SE3(SO3Exp(Eigen::Vector3d(0.02, 0.02, -0.02)),
                                 Eigen::Vector3d(0.03, 0.02, -0.02)));
  for (int round = 0; round < 10; ++round) {
    const std::vector<PointMatch> plane =
        AssociateProjective(cloud.p_cam, cloud.n_cam, graph.Pose(1) * graph.Pose(0).Inverse(), cur,
                            test::TestK(), {0.2, 0.1}, {});
    ASSERT_GT(plane.size(), 100u);
    graph.RemoveEdges(1);
    graph.AddEdge(0, 1, {}, plane);
    const SolveReport solved = graph.Solve({1});
    ASSERT_TRUE(solved.usable) << solved.message;
  }
  const SE3 T = graph.Pose(1);
  EXPECT_LT(RotationGeodesicDistance(T.rotation(), motion.rotation()) * 180 / M_PI, 0.1);
  EXPECT_LT((T.translation() - motion.translation()).norm(), 0.003);
}

TEST(DenseAssociation, RejectsBadInputAndHandlesEmptyFrames) {
  const PreprocessedFrame pre = Frame(SE3());
  const Eigen::Matrix3d K = test::TestK();
  const std::vector<Eigen::Vector3d> p{{0, 0, 3}}, n{{0, 0, -1}};
  EXPECT_THROW(AssociateProjective(p, {}, SE3(), pre, K, kGates, {}), std::invalid_argument);
  EXPECT_THROW(AssociateProjective(p, n, SE3(), pre, K, {0.0, 0.1}, {}), std::invalid_argument);
  DenseConfig bad;
  bad.search_radius = -1;
  EXPECT_THROW(AssociateProjective(p, n, SE3(), pre, K, kGates, bad), std::invalid_argument);
  const PreprocessedFrame empty =
      Preprocess(test::MakeFrame(cv::Mat(test::kHeight, test::kWidth, CV_32FC1, 0.0f)), {});
  EXPECT_TRUE(AssociateProjective(p, n, SE3(), empty, K, kGates, {}).empty());
  // A point behind the camera or outside the image: no association, no crash.
  const std::vector<Eigen::Vector3d> away{{0, 0, -3}, {100, 0, 3}};
  EXPECT_TRUE(AssociateProjective(away, {n[0], n[0]}, SE3(), pre, K, kGates, {}).empty());
}

}  // namespace
}  // namespace ncslam
