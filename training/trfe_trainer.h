// Training of TRFE-Net on the generator's procedural spacecraft (paper section III-C):
// classification pre-training of the encoder (the paper pre-trains on ModelNet40, which is not
// available here, so the encoder is pre-trained on this data's own shape categories), then
// fine-tuning of everything on eq. 16. One fresh augmented cloud per training shape and epoch;
// the validation clouds are fixed (no augmentation) and come from shapes of another split.
// Heavy header (Torch): frontends/trfe and apps only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "ncslam/frontends/trfe/trfe_net.h"
#include "ncslam/sim/trfe_dataset.h"
#include "ncslam/training/trfe_loss.h"
#include "ncslam/training/trfe_rendered_cloud.h"

namespace ncslam::trfe {

struct TrfeTrainOptions {
  TrfeNetOptions net;
  TrfeLossOptions loss;
  sim::TrfeCloudOptions cloud;
  int train_shapes_per_category = 300;
  // Which training shapes (sim::TrfeShapeSelection: the telescopes' share, families held out).
  // The validation shapes leave out the same families, with the generator's own mix of
  // telescopes.
  sim::TrfeShapeSelection selection;
  // How the training and validation shapes are sampled (sim::TrfeShapeOptions::back_faces: the
  // inside of open tubes as a sensor sees it).
  sim::TrfeShapeOptions shape;
  // The share of the training clouds rendered through the generator's sensors and the
  // tracker's preprocessing (trfe_rendered_cloud.h) instead of made from surface samples:
  // rendered_clouds_per_shape merged clouds of every training shape are rendered once, before
  // the first epoch (on `threads` threads), and each epoch takes one of them at random, with a
  // fresh rotation and subset. 0: none (the earlier recipes).
  double rendered_share = 0.0;
  int rendered_clouds_per_shape = 2;
  TrfeRenderOptions render;
  int validation_shapes_per_category = 20;
  int validation_clouds_per_shape = 2;
  int pretrain_epochs = 5;  // classification only
  int epochs = 70;          // fine-tuning epochs after pre-training
  int batch_size = 16;
  double learning_rate = 1e-3;  // Adam
  double weight_decay = 1e-4;
  double final_learning_rate_fraction = 0.05;  // cosine decay over the fine-tuning epochs
  int max_steps_per_epoch = 0;                 // 0: one pass over the shapes (tests set it)
  std::uint64_t seed = 1;
  // One thread by default: with two, OpenMP's spin-waiting made a step 4x slower whenever
  // anything else ran on this 2-core machine (measured 2.5 s against 0.6 s with one thread).
  int threads = 1;
  std::filesystem::path checkpoint;  // written after every epoch when not empty
  // With a checkpoint, the training state (trfe_train_state.h) is written beside it after every
  // epoch (TrainStatePath) and removed when the training completes. With `resume` and that
  // file present the training continues after the epochs it holds, and ends with the weights
  // of a training never stopped (given the same threads). `fingerprint` identifies the
  // training's options (`ncslam trfe train` writes its options as text); a state of another
  // fingerprint is refused.
  bool resume = false;
  std::string fingerprint;
};

struct TrfeEpochReport {
  int epoch = 0;  // 1-based over pre-training + fine-tuning
  int total_epochs = 0;
  bool pretraining = false;
  int steps = 0;
  double train_loss = 0.0, train_regression = 0.0, train_classification = 0.0;
  double train_direction = 0.0;       // the direction head's loss (0 without it)
  double train_part = 0.0;            // the part loss (0 without the part head)
  double validation_accuracy = 0.0;   // classifier, fraction
  double validation_error_deg = 0.0;  // mean rotation error, accepted answers of the truth
  double seconds = 0.0;
  double learning_rate = 0.0;
};

struct TrfeTrainCallbacks {
  std::function<void(int step, int steps)> on_step;  // within the epoch
  std::function<void(const TrfeEpochReport&)> on_epoch;
  std::function<void(int done, int total)> on_render;  // shapes rendered, before the epochs
  std::function<void(int epochs_done)> on_resume;      // a training state was loaded
};

// Throws std::invalid_argument for inconsistent options (`resume` without a checkpoint among
// them), std::runtime_error naming the file for a training state that cannot be continued.
TrfeNet TrainTrfeNet(const TrfeTrainOptions& options, const TrfeTrainCallbacks& callbacks = {});

// One optimisation step's targets from a batch of clouds, in the network's input frame.
TrfeTargets MakeTargets(const std::vector<sim::TrfeCloud>& clouds,
                        const std::vector<Eigen::Matrix3d>& R_cloud_input);

}  // namespace ncslam::trfe
