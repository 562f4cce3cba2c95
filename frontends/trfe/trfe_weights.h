// One file holds a trained TRFE-Net: its options record and its parameters and buffers
// (torch::serialize archive); or an ensemble of them (`ncslam trfe ensemble`): a member count
// and one such archive per member. Heavy header (Torch): frontends/trfe sources only.
#pragma once

#include <filesystem>
#include <vector>

#include "ncslam/frontends/trfe/trfe_net.h"

namespace ncslam::trfe {

// Writes a Torch archive whole or not at all: under a temporary name in the target's folder
// (created when missing), then renamed over it (io/atomic_file.h). The same archive gives the
// same bytes whatever the file's name. Throws what the archive or the write throws.
void SaveArchiveWhole(torch::serialize::OutputArchive& archive, const std::filesystem::path& path);

// Throws std::runtime_error naming the file when it cannot be written.
void SaveTrfeWeights(TrfeNet& net, const std::filesystem::path& path);

// Throws std::runtime_error naming the file when it is missing, not a TRFE weights file, or
// does not match the architecture it describes. The network is returned in eval mode.
TrfeNet LoadTrfeWeights(const std::filesystem::path& path);

// Writes several networks as one ensemble file. Throws std::invalid_argument for none,
// std::runtime_error naming the file when it cannot be written.
void SaveTrfeEnsemble(std::vector<TrfeNet>& nets, const std::filesystem::path& path);

// The networks of a weights file: one for a plain file, every member of an ensemble file.
// LoadTrfeWeights throws for an ensemble of more than one. Errors as LoadTrfeWeights, naming
// the member where one is bad.
std::vector<TrfeNet> LoadTrfeEnsemble(const std::filesystem::path& path);

}  // namespace ncslam::trfe
