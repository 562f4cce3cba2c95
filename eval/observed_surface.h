// Which part of the true surface the sequence's depth measured: the part a reconstruction from
// that sequence could have built. A true surface sample p (object frame) counts as observed in
// a view when it projects, in front of the camera, onto a pixel with a depth measurement (inside
// the target's mask when the view has one) that agrees with p's depth:
//   p_cam = T_cam_obj p,  (u, v) = round(K p_cam / z),  |depth(u, v) - z| <= max(a, r z)
// with a = ObservedSurfaceOptions::tolerance and r = relative_tolerance (the sensors' noise grows
// with range). With the samples' normals, the view must also face the surface: |n . ray| >=
// min_incidence_cos (a panel seen edge-on returns depth along a line of pixels onto which all
// of its faces project; they are not measured). A point hidden behind the measured surface by
// more than the tolerance, outside every image, or on a pixel without a return (holes, lidar
// rows) is not observed. Used for the observed part of the chamfer distance's completeness
// (chamfer.h, docs/METRICS.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/mesh.h"

namespace ncslam::eval {

// One frame's measurement, as the sequence holds it.
struct DepthView {
  SE3 T_cam_obj;  // the true pose of the target in the camera
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  int width = 0;
  int height = 0;
  std::vector<float> depth;        // metres, row-major, width x height; 0 or non-finite: none
  std::vector<std::uint8_t> mask;  // empty, or width x height: non-zero where the target is
};

struct ObservedSurfaceOptions {
  // The depth agreement: 1 cm, or 1% of the depth where that is more (the sensors' noise grows
  // with range: stereo about 2 cm at 5 m, lidar 2 cm; a target's far side is further behind).
  double tolerance = 0.01;           // metres
  double relative_tolerance = 0.01;  // of the depth
  // With normals: views within acos(0.2) = 78 degrees of the surface's normal, either side (a
  // pixel's footprint is then at most 5 times as long as it is wide).
  double min_incidence_cos = 0.2;
  int num_threads = 0;  // 0: all cores
};

// Sets observed[i] = 1 for every row i of points_obj that `view` measured (see above); leaves
// the others as they are, so that calling it once per view marks what any view measured.
// `normals_obj`: empty (no incidence test) or one unit normal per point. Throws
// std::invalid_argument when observed.size() or normals_obj's rows differ from the number of
// points, or the view's images do not match width x height.
void MarkObservedPoints(const io::PointMatrix& points_obj, const io::PointMatrix& normals_obj,
                        const DepthView& view, const ObservedSurfaceOptions& options,
                        std::vector<std::uint8_t>& observed);

}  // namespace ncslam::eval
