// Chamfer distance between an estimated and a reference (ground-truth) surface, paper eq. 20:
//   CD = 1/2 ( mean_{a in A} min_{b in B} ||a - b||  +  mean_{b in B} min_{a in A} ||a - b|| )
// with A, B area-uniform samples of the two meshes (surface_sampling.h; a point cloud is used
// as it is) and exact nearest neighbours from a KD-tree. Both meshes must be in the same frame
// (bring the estimate over with the pose alignment first). Also reported relative to the
// reference's bounding-box diagonal.
//
// Sampling floor: two independent samplings of the same surface at spacing s are on average
// about s/2 apart, so CD has a floor near s/2 for meshes that are equal but differently
// triangulated; identical meshes sampled with the same seed give exactly 0 (docs/METRICS.md).
//
// Observed part: with ChamferOptions::mark_observed (observed_surface.h), the reference samples
// it flags are the part of the truth the input data measured; the completeness over only those
// (and the chamfer distance with it) separates what the reconstruction lost from what no sensor
// saw.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "ncslam/eval/surface_sampling.h"
#include "ncslam/io/mesh.h"

namespace ncslam::eval {

struct ChamferOptions {
  SurfaceSamplingOptions sampling;  // the same options (and seed) for both meshes
  int num_threads = 0;              // 0: all cores
  // Optional: given the reference's samples (object frame) and their unit normals (one row per
  // sample; 0 rows when the reference is a point cloud), one flag per sample, non-zero where the
  // input data measured the surface.
  std::function<std::vector<std::uint8_t>(const io::PointMatrix& reference_points,
                                          const io::PointMatrix& reference_normals)>
      mark_observed;
};

// The chamfer distance over the observed part of the reference (see above).
struct ObservedChamfer {
  double fraction = 0.0;                    // of the reference's samples that were observed
  double mean_reference_to_estimate = 0.0;  // metres, over the observed samples only
  double chamfer = 0.0;   // metres: 1/2 (mean_estimate_to_reference + the observed mean)
  double relative = 0.0;  // chamfer / reference_diagonal
  // Eq. 20 over the whole reference for a model that is exactly the observed part and nothing
  // else (the observed samples themselves: 1/2 the mean distance from every reference sample to
  // the nearest observed one): what reconstructing only what was measured can score at best.
  double floor = 0.0;           // metres
  double floor_relative = 0.0;  // floor / reference_diagonal
};

struct ChamferResult {
  double chamfer = 0.0;                     // metres, eq. 20
  double relative = 0.0;                    // chamfer / reference_diagonal
  double mean_estimate_to_reference = 0.0;  // metres
  double mean_reference_to_estimate = 0.0;  // metres
  double reference_diagonal = 0.0;          // bounding-box diagonal of the reference mesh, metres
  // With mark_observed and at least one observed sample.
  std::optional<ObservedChamfer> observed;
  SurfaceSamples estimate_samples;  // how each mesh was sampled (points dropped: 0 rows)
  SurfaceSamples reference_samples;
};

// Throws std::invalid_argument when a mesh is empty or has zero area (see SampleSurface), or
// the reference's bounding box has zero size.
ChamferResult ComputeChamfer(const io::Mesh& estimate, const io::Mesh& reference,
                             const ChamferOptions& options);

}  // namespace ncslam::eval
