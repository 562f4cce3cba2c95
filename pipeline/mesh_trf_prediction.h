// TRFE on the reconstruction's model: area-uniform samples of its mesh with their triangles'
// normals (as the network's training clouds are surface samples), without the keyframe clouds'
// uneven density, stereo holes and lidar rows. One more prediction for the TRF fusion
// (trfe.predict_on_model, docs/TRFE.md).
#pragma once

#include "ncslam/frontends/trf_estimation.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/io/mesh.h"

namespace ncslam {

// Samples kept for the network (it resamples to its own size).
inline constexpr int kMeshTrfSamples = 8192;

// The prediction on `mesh_srf` (the model in the SRF), with the context of `latest` (coverage,
// keyframes) and its origin: the origin keeps its own source. Throws std::invalid_argument for a
// mesh without area.
TrfPrediction PredictOnMesh(const io::Mesh& mesh_srf, const trfe::TrfePredictor& predictor,
                            const TrfPrediction& latest, int frame_index);

}  // namespace ncslam
