// One file holds a trained TRFE-Net: its options record and its parameters and buffers
// (torch::serialize archive). Heavy header (Torch): frontends/trfe sources only.
#pragma once

#include <filesystem>

#include "frontends/trfe/trfe_net.h"

namespace ncslam::trfe {

// Throws std::runtime_error naming the file when it cannot be written.
void SaveTrfeWeights(TrfeNet& net, const std::filesystem::path& path);

// Throws std::runtime_error naming the file when it is missing, not a TRFE weights file, or
// does not match the architecture it describes. The network is returned in eval mode.
TrfeNet LoadTrfeWeights(const std::filesystem::path& path);

}  // namespace ncslam::trfe
