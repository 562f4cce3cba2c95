// Dense geometric association for the pose graph's point-to-plane term (an ICP step).
//
// Why: features alone under-estimate rotations that leave the target's silhouette and shading
// unchanged. Keypoints on shading gradients, specular highlights and occluding contours stay
// where the light and the camera are, and on a surface of revolution (Hubble's tube rolling
// about its axis) their 3D points stay on the surface, so neither the 3D filter nor RANSAC can
// tell them from keypoints fixed to the hardware; the graph then averages the two motions
// (measured on hubble_large_motion seed 3: median estimate / truth along the roll axis 0.84
// frame to frame and 0.94-0.64 at 2-20 degrees of baseline).
// Point-to-plane residuals against a keyframe's own surface are blind along such a symmetry
// and exact across it, so the parts that do break it (solar wings, antennas, the door) decide.
//
// How: projective association (as in KinectFusion), not a k-d tree, because the current frame is
// an organised cloud: each keyframe point p_ref (its sparse cloud, Keyframe::p_cam / n_cam) is
// moved into the current camera by the current estimate of T_cur_ref and projected; the
// nearest valid pixel within search_radius (lidar returns come on every n-th row) gives the
// surface point p_cur with normal n_cur. The pair is kept when the 3D distance is below
// distance_gate, the distance along n_cur below plane_gate, and the normals agree within
// max_normal_angle_deg (front and back of a thin panel, or a surface seen edge-on, do not).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"
#include "ncslam/frontends/preprocess.h"

namespace ncslam {

struct DenseConfig {
  bool enabled = true;                // the point-to-plane term in the pose graph
  int iterations = 3;                 // association + solve rounds per frame
  double distance_gate_factor = 1.5;  // gates, times the frame pair's RANSAC inlier threshold
  double plane_gate_factor = 0.5;     // (noise-adaptive: tracking.adaptive_thresholds)
  double max_normal_angle_deg = 35.0;
  int search_radius = 1;  // pixels around the projection
  int min_matches = 30;   // fewer associations with a keyframe: no dense edge to it
  // When the features fail (too few inliers, even against the whole pool), a frame is still
  // tracked from the prediction by the dense term alone if it gets this many associations.
  int min_tracking_matches = 150;
};

struct DenseGates {
  double distance = 0.0;  // metres
  double plane = 0.0;     // metres
};

// Associations (p_i = n_i: the keyframe's point and normal in its camera, p_j / n_j: the current
// frame's) between a keyframe cloud and the current frame's organised cloud under T_cur_ref.
// Throws std::invalid_argument for clouds of different sizes, a frame without its points /
// normals maps, non-positive gates or a negative search radius. An empty frame gives none.
std::vector<PointMatch> AssociateProjective(const std::vector<Eigen::Vector3d>& p_ref,
                                            const std::vector<Eigen::Vector3d>& n_ref,
                                            const SE3& T_cur_ref, const PreprocessedFrame& current,
                                            const Eigen::Matrix3d& K, const DenseGates& gates,
                                            const DenseConfig& config);

}  // namespace ncslam
