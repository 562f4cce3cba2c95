// TSDF fusion of keyframes into the field (the initialisation of the reconstruction, before its
// rounds refine it), in the manner of KinectFusion on a sparse grid:
//
// 1. allocation: the cells along each target pixel's ray within +-truncation of its depth get
//    their 8 corners (a narrow band around the observed surface, nothing else);
// 2. update: every vertex of the field is projected into the keyframe; with z its depth along
//    the optical axis and p, n the point and normal (from the depth image) at its pixel, the
//    distance to that tangent plane s = min(n . (x - p), truncation) joins the vertex's mean,
//    weighted by the squared incidence cosine (the total capped at max_weight), unless
//    s < -truncation (behind the surface: occluded, no information); from one voxel behind the
//    surface the weight falls linearly to 0 at -truncation (a vertex just behind one face can be
//    outside another, at edges and corners). The pixel's colour joins the vertex's albedo when
//    |s| < truncation / 2.
//
// Pixels without depth (no measurement, or not the target) say nothing about the vertices that
// project onto them. The projective distance is larger than the Euclidean one on slanted
// surfaces; the zero level is right, which is what the mesh and the surface factors use.
#pragma once

#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/recon/keyframe_image.h"
#include "ncslam/recon/voxel_field.h"

namespace ncslam::recon {

struct FusionOptions {
  double max_weight = 64.0;        // cap on a vertex's weight: later keyframes still move it
  double min_incidence_cos = 0.2;  // grazing pixels (beyond 78 degrees) are not fused
};

struct FusionStats {
  int pixels = 0;     // target pixels used for allocation
  int allocated = 0;  // vertices added
  int updated = 0;    // vertices that took a distance from this keyframe
};

// Per pixel, the unit surface normal (camera frame, towards the camera): the image's own normals
// when it has them, else from the depth image's central differences (zero where a neighbour
// has no depth: edges).
std::vector<Eigen::Vector3f> DepthNormals(const KeyframeImage& image);

// Fuses one keyframe seen at T_cam_obj (p_cam = T_cam_obj * p_obj). Throws
// std::invalid_argument for an invalid image (ValidateKeyframeImage).
FusionStats FuseKeyframe(const KeyframeImage& image, const SE3& T_cam_obj, VoxelField& field,
                         const FusionOptions& options = {});

}  // namespace ncslam::recon
