// `ncslam trfe train | eval | predict`: TRFE-Net, the network that finds the target's body
// frame (TRF) from the merged keyframe cloud (paper section III-C).
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "apps/trfe_table.h"
#include "frontends/trfe/trfe_evaluation.h"
#include "frontends/trfe/trfe_inference.h"
#include "frontends/trfe/trfe_predictor.h"
#include "frontends/trfe/trfe_trainer.h"
#include "frontends/trfe/trfe_weights.h"

namespace ncslam::apps {
namespace {

struct TrainArgs {
  std::string out;
  trfe::TrfeTrainOptions options;
  bool no_two_stage = false, quaternion = false, no_expanded_space = false, raw_frame = false;
  bool no_direction_head = false, flip_views = false;
};

void RunTrain(TrainArgs args) {
  trfe::TrfeTrainOptions& o = args.options;
  o.net.two_stage = !args.no_two_stage;
  o.net.rotation_output =
      args.quaternion ? trfe::RotationOutput::kQuaternion : trfe::RotationOutput::kAxes;
  o.net.pca_input_frame = !args.raw_frame;
  // A quaternion has no separate axes to give directions to.
  o.net.direction_head = !args.no_direction_head && !args.quaternion;
  // The flips only exist in the principal-axes frame.
  o.net.flip_views = args.flip_views && !args.raw_frame;
  o.loss.expanded_solution_space = !args.no_expanded_space;
  o.checkpoint = args.out;
  std::cout << fmt::format(
      "Training TRFE-Net on {} procedural shapes per category ({} + {} epochs, batch {}, seed "
      "{})\n  network: {}\n  weights: {} (written after every epoch)\n",
      o.train_shapes_per_category, o.pretrain_epochs, o.epochs, o.batch_size, o.seed,
      trfe::DescribeOptions(o.net), args.out);
  // One bar per epoch, started when the previous epoch ends (so its rate counts whole steps).
  auto bar = std::make_unique<ProgressBar>("epoch 1");
  trfe::TrfeTrainCallbacks callbacks;
  callbacks.on_step = [&](int step, int steps) { bar->Update(step, steps); };
  callbacks.on_epoch = [&](const trfe::TrfeEpochReport& r) {
    bar->Finish();
    std::cout << fmt::format(
                     "epoch {:>3}/{} {:<9} loss {:.3f} (regression {:.3f}, direction {:.3f}, "
                     "classification {:.3f})  validation: accuracy {:.1f}%, mean E_R {:.2f} deg  "
                     "lr {:.2e}  "
                     "{:.0f} s",
                     r.epoch, r.total_epochs, r.pretraining ? "[pretrain]" : "", r.train_loss,
                     r.train_regression, r.train_direction, r.train_classification,
                     100 * r.validation_accuracy, r.validation_error_deg, r.learning_rate,
                     r.seconds)
              << std::endl;
    bar = std::make_unique<ProgressBar>(fmt::format("epoch {}", r.epoch + 1));
  };
  trfe::TrainTrfeNet(o, callbacks);
  std::cout << "Weights written to " << args.out << "\n";
}

// The given weights file, else the default one; an error when neither exists.
std::string WeightsOrDefault(const std::string& given) {
  if (!given.empty()) return given;
  const std::filesystem::path fallback = trfe::DefaultTrfeWeights();
  if (fallback.empty()) {
    throw std::runtime_error("no --weights given and no default weights (models/trfe_net.pt)");
  }
  return fallback.string();
}

struct EvalArgs {
  std::vector<std::string> weights;
  int shapes = 40;
  int clouds = 3;
  bool augment = false;
  std::uint64_t seed = 1;
  int threads = 2;
  int views = 0;
};

void RunEval(const EvalArgs& args) {
  torch::set_num_threads(args.threads);
  std::vector<std::string> weights = args.weights;
  if (weights.empty()) weights.push_back(WeightsOrDefault(""));
  gen::TrfeCloudOptions cloud;
  cloud.augment = args.augment;
  std::cout << fmt::format(
      "Test clouds: {} held-out shapes per category x {} clouds each, {} augmentation\n",
      args.shapes, args.clouds, args.augment ? "with" : "without");
  const auto clouds =
      trfe::MakeTrfeClouds(gen::TrfeSplit::kTest, args.shapes, args.clouds, cloud, args.seed);
  std::vector<TrfeTableRow> rows;
  for (const std::string& w : weights) {
    trfe::TrfeNet net = trfe::LoadTrfeWeights(w);
    ProgressBar bar("eval " + w);
    const int views = args.views > 0 ? args.views : trfe::DefaultViews(net->options());
    auto scores = trfe::EvaluateTrfeNet(
        *net, clouds, 32, [&](int done, int total) { bar.Update(done, total); }, views);
    bar.Finish();
    rows.push_back({w,
                    fmt::format("{}; {} view{}", trfe::DescribeOptions(net->options()), views,
                                views > 1 ? "s" : ""),
                    scores});
  }
  rows.push_back({"PCA baseline", "principal axes, Y = largest spread, skewness signs",
                  trfe::EvaluatePcaBaseline(clouds)});
  PrintTrfeTable(std::cout, rows);
}

struct PredictArgs {
  std::string cloud;
  std::string weights;
  int views = 0;
};

void RunPredict(const PredictArgs& args) {
  const std::string weights = WeightsOrDefault(args.weights);
  const trfe::CloudMatrix6f cloud = ReadCloudWithNormals(args.cloud);
  const trfe::TrfePredictor predictor(weights, args.views);
  const trfe::TrfePrediction p = predictor.Predict(cloud);
  PrintTrfePrediction(std::cout, args.cloud, p);
  std::cout << fmt::format("weights     {}\n", predictor.Describe());
}

}  // namespace

void AddTrfeCommand(CLI::App& app) {
  auto* trfe = app.add_subcommand(
      "trfe",
      "TRFE-Net: find a spacecraft's body frame (X payload, Y wing axis) from a point "
      "cloud with normals; train it, score it, or run it on a cloud");
  trfe->require_subcommand(1);

  auto train_args = std::make_shared<TrainArgs>();
  auto* train = trfe->add_subcommand(
      "train",
      "Train TRFE-Net on procedural spacecraft (shows progress and validation error "
      "per epoch; writes the weights after every epoch)");
  auto& o = train_args->options;
  train->add_option("--out", train_args->out, "Weights file to write (e.g. models/trfe_net.pt)")
      ->required();
  train->add_option("--epochs", o.epochs, "Fine-tuning epochs (after pre-training)")
      ->capture_default_str();
  train
      ->add_option("--pretrain-epochs", o.pretrain_epochs,
                   "Epochs of classification-only pre-training of the encoder")
      ->capture_default_str();
  train
      ->add_option("--shapes", o.train_shapes_per_category,
                   "Training shapes per category (one fresh cloud each per epoch)")
      ->capture_default_str();
  train
      ->add_option("--validation-shapes", o.validation_shapes_per_category,
                   "Validation shapes per category (another split than the training shapes)")
      ->capture_default_str();
  train->add_option("--batch", o.batch_size, "Clouds per step")->capture_default_str();
  train->add_option("--lr", o.learning_rate, "Adam learning rate")->capture_default_str();
  train->add_option("--seed", o.seed, "Random seed (same seed, same weights)")
      ->capture_default_str();
  train->add_option("--threads", o.threads, "CPU threads")->capture_default_str();
  train
      ->add_option("--max-steps", o.max_steps_per_epoch,
                   "Cap on steps per epoch (0: one pass over the shapes)")
      ->capture_default_str();
  train->add_flag("--no-two-stage", train_args->no_two_stage,
                  "Ablation: one shared regressor instead of one expert per category");
  train->add_flag("--quaternion", train_args->quaternion,
                  "Ablation: regress a quaternion instead of the decoupled X and Y axes (no "
                  "direction head either)");
  train->add_flag("--no-direction-head", train_args->no_direction_head,
                  "Ablation: regress X and Y with their directions, without the separate "
                  "decision of which way each points");
  train->add_flag("--no-expanded-space", train_args->no_expanded_space,
                  "Ablation: score only the generated frame, not every accepted answer");
  train->add_flag("--raw-frame", train_args->raw_frame,
                  "Ablation: feed the cloud as it is, not in its principal-axes frame");
  train->add_flag("--flip-views", train_args->flip_views,
                  "Variant: turn each training cloud's principal-axes frame by a random one of "
                  "its four sign flips, and combine all four at inference (measured worse than "
                  "the default, docs/TRFE.md)");
  train->callback([train_args] { RunTrain(*train_args); });

  auto eval_args = std::make_shared<EvalArgs>();
  auto* eval = trfe->add_subcommand(
      "eval", "Score weights on held-out procedural shapes against the PCA baseline (Table II)");
  eval->add_option("--weights", eval_args->weights,
                   "Weights file(s); several give one row each (default models/trfe_net.pt)");
  eval->add_option("--shapes", eval_args->shapes, "Test shapes per category")
      ->capture_default_str();
  eval->add_option("--clouds", eval_args->clouds, "Clouds (random views) per shape")
      ->capture_default_str();
  eval->add_flag("--augment", eval_args->augment,
                 "Augment the test clouds too (jitter, scaling, panels, crops, dropout)");
  eval->add_option("--seed", eval_args->seed, "Seed of the test clouds")->capture_default_str();
  eval->add_option("--threads", eval_args->threads, "CPU threads")->capture_default_str();
  eval->add_option("--views", eval_args->views,
                   "Principal-axes flips to predict from and combine, 1..4 (0: 4 for weights "
                   "trained with flip views, else 1)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  eval->callback([eval_args] { RunEval(*eval_args); });

  auto predict_args = std::make_shared<PredictArgs>();
  auto* predict = trfe->add_subcommand(
      "predict", "Run TRFE-Net on one cloud: category, X, Y, the rotation and a confidence");
  predict
      ->add_option("--cloud", predict_args->cloud,
                   "PLY point cloud with normals (nx ny nz), or a mesh (sampled)")
      ->required();
  predict->add_option("--weights", predict_args->weights,
                      "Weights file (default models/trfe_net.pt)");
  predict
      ->add_option("--views", predict_args->views,
                   "Principal-axes flips to predict from and combine, 1..4 (0: 4 for weights "
                   "trained with flip views, else 1)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  predict->callback([predict_args] { RunPredict(*predict_args); });
}

}  // namespace ncslam::apps
