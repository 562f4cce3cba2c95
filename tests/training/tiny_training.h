// A training of a fraction of a second for the trainer's tests: the small network on 256-point
// clouds, 8 shapes per category (6 batches of 4), one pre-training and three fine-tuning epochs.
#pragma once

#include "ncslam/training/trfe_trainer.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::test {

inline trfe::TrfeTrainOptions TinyRun() {
  trfe::TrfeTrainOptions o;
  o.net = SmallNetOptions();
  o.cloud.num_points = 256;
  o.train_shapes_per_category = 8;
  o.validation_shapes_per_category = 1;
  o.validation_clouds_per_shape = 2;
  o.pretrain_epochs = 1;
  o.epochs = 3;
  o.batch_size = 4;
  o.max_steps_per_epoch = 6;
  o.learning_rate = 3e-3;
  // Explicitly one: TrainTrfeNet sets the process-wide Torch thread count, and with two every
  // later test slowed down 50-100x here while other jobs shared the machine (spin-waiting).
  o.threads = 1;
  return o;
}

}  // namespace ncslam::test
