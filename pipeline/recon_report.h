// The reconstruction's section of run.yaml: the voxel size, the model written, and per round
// the keyframes, sizes (vertices, residuals, memory) and timings per stage.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "ncslam/recon/reconstructor.h"

namespace ncslam {

void WriteReconYaml(std::ostream& out, const std::optional<recon::ReconSummary>& summary,
                    int model_vertices, int model_triangles, const std::string& note);

}  // namespace ncslam
