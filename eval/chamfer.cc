#include "ncslam/eval/chamfer.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "ncslam/eval/nearest_neighbour_index.h"

namespace ncslam::eval {

ChamferResult ComputeChamfer(const io::Mesh& estimate, const io::Mesh& reference,
                             const ChamferOptions& options) {
  if (estimate.NumVertices() == 0 || reference.NumVertices() == 0) {
    throw std::invalid_argument("chamfer: a mesh has no vertices");
  }
  ChamferResult result;
  result.reference_diagonal = io::BoundingBoxDiagonal(reference);
  if (!(result.reference_diagonal > 0.0)) {
    throw std::invalid_argument("chamfer: the reference mesh has a zero-size bounding box");
  }
  result.estimate_samples = SampleSurface(estimate, options.sampling);
  SurfaceSamplingOptions reference_sampling = options.sampling;
  reference_sampling.normals = static_cast<bool>(options.mark_observed);
  result.reference_samples = SampleSurface(reference, reference_sampling);
  const NearestNeighbourIndex estimate_index(std::move(result.estimate_samples.points));
  const NearestNeighbourIndex reference_index(std::move(result.reference_samples.points));
  result.estimate_samples.points.resize(0, 3);
  result.reference_samples.points.resize(0, 3);

  result.mean_estimate_to_reference =
      reference_index.MeanDistance(estimate_index.points(), options.num_threads);
  result.mean_reference_to_estimate =
      estimate_index.MeanDistance(reference_index.points(), options.num_threads);
  result.chamfer = 0.5 * (result.mean_estimate_to_reference + result.mean_reference_to_estimate);
  result.relative = result.chamfer / result.reference_diagonal;
  if (options.mark_observed) {
    const std::vector<std::uint8_t> flags =
        options.mark_observed(reference_index.points(), result.reference_samples.normals);
    result.reference_samples.normals.resize(0, 3);
    if (flags.size() != static_cast<size_t>(reference_index.points().rows())) {
      throw std::invalid_argument("chamfer: mark_observed must give one flag per sample");
    }
    const auto observed = std::count_if(flags.begin(), flags.end(), [](auto f) { return f != 0; });
    if (observed > 0) {
      ObservedChamfer part;
      part.fraction = static_cast<double>(observed) / static_cast<double>(flags.size());
      part.mean_reference_to_estimate =
          estimate_index.MeanDistance(reference_index.points(), options.num_threads, &flags);
      part.chamfer = 0.5 * (result.mean_estimate_to_reference + part.mean_reference_to_estimate);
      part.relative = part.chamfer / result.reference_diagonal;
      io::PointMatrix observed_points(observed, 3);
      for (Eigen::Index i = 0, row = 0; i < reference_index.points().rows(); ++i) {
        if (flags[static_cast<size_t>(i)] != 0) {
          observed_points.row(row++) = reference_index.points().row(i);
        }
      }
      const NearestNeighbourIndex observed_index(std::move(observed_points));
      part.floor = 0.5 * observed_index.MeanDistance(reference_index.points(), options.num_threads);
      part.floor_relative = part.floor / result.reference_diagonal;
      result.observed = part;
    }
  }
  return result;
}

}  // namespace ncslam::eval
