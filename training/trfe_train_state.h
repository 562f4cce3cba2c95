// The state of a TRFE training between two epochs, written beside its weights so that `ncslam
// trfe train --resume` continues a training that was stopped (a killed job, a machine handed
// back) where it was: the network's parameters and buffers, Adam's moments, the trainer's
// random generator, its order of the training shapes and Torch's generator (dropout), the
// epochs done, and a fingerprint of the training's
// options, so that a state is never continued by another training.
// Heavy header (Torch): training/ and apps only.
#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "ncslam/frontends/trfe/trfe_net.h"

namespace ncslam::trfe {

// Where the state of a training writing `checkpoint` is kept: "CHECKPOINT.state".
std::filesystem::path TrainStatePath(const std::filesystem::path& checkpoint);

// What the trainer carries from one epoch to the next besides the network and the optimizer.
struct TrainProgress {
  int epochs_done = 0;
  std::mt19937_64 rng;
  std::vector<size_t> order;  // the training shapes' order (shuffled in place every epoch)
};

// Written whole or not at all (SaveArchiveWhole). Throws std::runtime_error naming the file.
void SaveTrainState(const std::filesystem::path& path, TrfeNet& net, torch::optim::Adam& optimizer,
                    const TrainProgress& progress, const std::string& fingerprint);

// Restores the network, the optimizer, `progress` and Torch's generator from `path`. Throws
// std::runtime_error naming the file when it is not a training state, was written by a training of
// other options (the message lists the options that differ), or does not fit the network.
void LoadTrainState(const std::filesystem::path& path, const std::string& fingerprint, TrfeNet& net,
                    torch::optim::Adam& optimizer, TrainProgress& progress);

}  // namespace ncslam::trfe
