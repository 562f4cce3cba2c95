#include "ncslam/pipeline/mesh_trf_prediction.h"

#include <cmath>
#include <stdexcept>

#include "ncslam/eval/surface_sampling.h"

namespace ncslam {

TrfPrediction PredictOnMesh(const io::Mesh& mesh_srf, const trfe::TrfePredictor& predictor,
                            const TrfPrediction& latest, int frame_index) {
  const double area = mesh_srf.IsPointCloud() ? 0.0 : io::SurfaceArea(mesh_srf);
  if (!(area > 0.0) || !std::isfinite(area)) {
    throw std::invalid_argument("the model mesh has no surface area");
  }
  eval::SurfaceSamplingOptions options;
  options.spacing = std::sqrt(area / kMeshTrfSamples);
  options.max_samples = kMeshTrfSamples;
  options.normals = true;
  const eval::SurfaceSamples samples = eval::SampleSurface(mesh_srf, options);
  trfe::CloudMatrix6f cloud(samples.points.rows(), 6);
  cloud.leftCols<3>() = samples.points.cast<float>();
  cloud.rightCols<3>() = samples.normals.cast<float>();
  TrfPrediction record;
  record.frame_index = frame_index;
  record.trigger = "model mesh";
  record.coverage = latest.coverage;
  record.keyframes = latest.keyframes;
  record.cloud_points = static_cast<int>(cloud.rows());
  record.prediction = predictor.Predict(cloud);
  record.origin = latest.origin;
  record.cloud = std::move(cloud);
  return record;
}

}  // namespace ncslam
