// `ncslam trfe train | eval | predict`: TRFE-Net, the network that finds the target's body
// frame (TRF) from the merged keyframe cloud (paper section III-C).
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "apps/trfe_table.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/io/ply_writer.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/spacecraft_model.h"
#include "ncslam/training/trfe_evaluation.h"
#include "ncslam/training/trfe_part_evaluation.h"
#include "ncslam/training/trfe_train_state.h"
#include "ncslam/training/trfe_trainer.h"

namespace ncslam::apps {
namespace {

// "a, b, c".
std::string Join(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

std::string FamilyList() { return Join(sim::RandomSpacecraftFamilies()); }

// ", 50% of the nosym shapes telescopes, without hex_bus" or "" for the default selection.
std::string DescribeSelection(const sim::TrfeShapeSelection& selection) {
  std::string text;
  if (selection.telescope_share >= 0) {
    text +=
        fmt::format(", {:.0f}% of the nosym shapes telescopes", 100 * selection.telescope_share);
  }
  if (!selection.excluded_families.empty()) {
    text += ", without " + Join(selection.excluded_families);
  }
  if (!selection.only_families.empty()) text += ", only " + Join(selection.only_families);
  return text;
}

struct TrainArgs {
  std::string out;
  trfe::TrfeTrainOptions options;
  bool no_two_stage = false, quaternion = false, no_expanded_space = false, raw_frame = false;
  bool no_direction_head = false, flip_views = false, z_direction = false, no_z_direction = false;
  bool face_aligned_frame = false, principal_axes_frame = false, no_sensor_model = false;
  bool back_faces = false;
  bool resume = false;
  double width_scale = 1.0;
  double part_weight = 0.0;  // 0: no part head
  bool part_pooling = false;
};

// The options that make a training what it is, one per line as CLI11 writes a config file, for
// the training state's fingerprint: all but where it is written, the threads (a resumed
// training may use other ones; same threads, same weights) and --resume itself.
std::string TrainingFingerprint(const CLI::App& train) {
  std::istringstream in(train.config_to_str(true, false));
  std::string fingerprint;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("out=", 0) == 0 || line.rfind("threads=", 0) == 0 ||
        line.rfind("resume=", 0) == 0) {
      continue;
    }
    fingerprint += line + "\n";
  }
  return fingerprint;
}

void RunTrain(TrainArgs args) {
  trfe::TrfeTrainOptions& o = args.options;
  o.net.two_stage = !args.no_two_stage;
  o.net.rotation_output =
      args.quaternion ? trfe::RotationOutput::kQuaternion : trfe::RotationOutput::kAxes;
  o.net.pca_input_frame = !args.raw_frame;
  // A quaternion has no separate axes to give directions to.
  o.net.direction_head = !args.no_direction_head && !args.quaternion;
  // The Z logit and the face-aligned frame are the defaults (both measured better, docs/TRFE.md);
  // --z-direction and --face-aligned-frame are still accepted, as the committed command lines
  // in models/README.md name them.
  o.net.z_direction = !args.no_z_direction && o.net.direction_head;
  o.net.face_aligned_frame = !args.principal_axes_frame && !args.raw_frame;
  // The flips only exist in the principal-axes frame.
  o.net.flip_views = args.flip_views && !args.raw_frame;
  o.loss.expanded_solution_space = !args.no_expanded_space;
  o.cloud.sensor.enabled = !args.no_sensor_model;
  o.shape.back_faces = args.back_faces;
  o.net.part_classes = args.part_weight > 0.0 ? sim::kNumSpacecraftParts : 0;
  o.loss.part_weight = args.part_weight;
  o.net.part_pooling = args.part_pooling;
  if (args.part_pooling && args.part_weight <= 0.0) {
    throw std::invalid_argument(
        "trfe train: --part-pooling needs the part head (--part-weight > 0)");
  }
  o.net.num_categories = trfe::kNumCategories;  // as the trainer sets it (for the log line)
  if (args.width_scale != 1.0) {
    const auto scaled = [&](int64_t width) {
      return std::max<int64_t>(4, std::lround(args.width_scale * static_cast<double>(width)));
    };
    o.net.embed_dim = scaled(o.net.embed_dim);
    o.net.group1_dim = scaled(o.net.group1_dim);
    o.net.group2_dim = scaled(o.net.group2_dim);
    o.net.fused_dim = scaled(o.net.fused_dim);
    o.net.head_hidden = scaled(o.net.head_hidden);
  }
  o.checkpoint = args.out;
  o.resume = args.resume;
  std::cout << fmt::format(
                   "Training TRFE-Net on {} procedural shapes per category ({} + {} epochs, "
                   "batch {}, seed {}{}{})\n  network: {}\n  weights: {} (written after every "
                   "epoch)\n",
                   o.train_shapes_per_category, o.pretrain_epochs, o.epochs, o.batch_size, o.seed,
                   DescribeSelection(o.selection), args.back_faces ? ", back faces sampled" : "",
                   trfe::DescribeOptions(o.net), args.out)
            << std::flush;  // before the progress bars (stderr) when both go to one file
  // One bar per epoch, started when the previous epoch ends (so its rate counts whole steps).
  auto bar = std::make_unique<ProgressBar>("epoch 1");
  trfe::TrfeTrainCallbacks callbacks;
  std::unique_ptr<ProgressBar> render_bar;
  if (o.rendered_share > 0.0) {
    std::cout << fmt::format(
                     "  rendered clouds: {} per training shape, {:.0f}% of the training clouds "
                     "(rendered once, before the first epoch)",
                     o.rendered_clouds_per_shape, 100 * o.rendered_share)
              << std::endl;
    render_bar = std::make_unique<ProgressBar>("render");
    callbacks.on_render = [&](int done, int total) {
      render_bar->Update(done, total);
      if (done < total) return;
      render_bar->Finish();
      bar = std::make_unique<ProgressBar>("epoch 1");  // its rate from the first step
    };
  }
  callbacks.on_step = [&](int step, int steps) { bar->Update(step, steps); };
  const std::string state = trfe::TrainStatePath(o.checkpoint).string();
  if (o.resume && !std::filesystem::exists(state)) {
    std::cout << "  no training state " << state << " to resume: starting at epoch 1" << std::endl;
  }
  callbacks.on_resume = [&](int epochs_done) {
    std::cout << fmt::format("  resuming from {} after epoch {}", state, epochs_done) << std::endl;
    bar = std::make_unique<ProgressBar>(fmt::format("epoch {}", epochs_done + 1));
  };
  callbacks.on_epoch = [&](const trfe::TrfeEpochReport& r) {
    bar->Finish();
    std::cout << fmt::format(
                     "epoch {:>3}/{} {:<9} loss {:.3f} (regression {:.3f}, direction {:.3f}, "
                     "classification {:.3f}{})  validation: accuracy {:.1f}%, mean E_R {:.2f} "
                     "deg  lr {:.2e}  {:.0f} s",
                     r.epoch, r.total_epochs, r.pretraining ? "[pretrain]" : "", r.train_loss,
                     r.train_regression, r.train_direction, r.train_classification,
                     o.net.part_classes > 0 ? fmt::format(", parts {:.3f}", r.train_part) : "",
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
  bool augment = false, rendered = false, back_faces = false;
  std::uint64_t seed = 1;
  int threads = 2;
  int views = 0;
  bool ensemble = false;
  std::string per_cloud;
  std::vector<std::string> families;
};

void RunEval(const EvalArgs& args) {
  torch::set_num_threads(args.threads);
  std::vector<std::string> weights = args.weights;
  if (weights.empty()) weights.push_back(WeightsOrDefault(""));
  sim::TrfeCloudOptions cloud;
  cloud.augment = args.augment;
  sim::TrfeShapeSelection selection;
  selection.only_families = args.families;
  sim::TrfeShapeOptions shape;
  shape.back_faces = args.back_faces;
  std::cout << fmt::format(
                   "Test clouds: {} held-out shapes per category x {} clouds each, {}{}{}\n",
                   args.shapes, args.clouds,
                   args.rendered ? "rendered through the sensors and the tracker's preprocessing"
                                 : (args.augment ? "with augmentation" : "without augmentation"),
                   args.back_faces && !args.rendered ? ", back faces sampled" : "",
                   DescribeSelection(selection))
            << std::flush;
  std::vector<sim::TrfeCloud> clouds;
  if (args.rendered) {
    ProgressBar bar("render");
    clouds = trfe::MakeRenderedTrfeClouds(sim::TrfeSplit::kTest, args.shapes, args.clouds, {},
                                          args.seed, selection, args.threads,
                                          [&](int done, int total) { bar.Update(done, total); });
    bar.Finish();
  } else {
    clouds = trfe::MakeTrfeClouds(sim::TrfeSplit::kTest, args.shapes, args.clouds, cloud, args.seed,
                                  selection, shape);
  }
  std::vector<TrfeTableRow> rows;
  // Every network of every file (an ensemble file holds several), and the file of each.
  std::vector<trfe::TrfeNet> nets;
  std::vector<size_t> file_of;
  for (size_t f = 0; f < weights.size(); ++f) {
    for (trfe::TrfeNet& net : trfe::LoadTrfeEnsemble(weights[f])) {
      nets.push_back(net);
      file_of.push_back(f);
    }
  }
  // One row per weights file, or with --ensemble one row for all of them together.
  std::vector<std::vector<size_t>> row_members(args.ensemble ? 1 : weights.size());
  for (size_t i = 0; i < nets.size(); ++i) row_members[args.ensemble ? 0 : file_of[i]].push_back(i);
  for (const std::vector<size_t>& members : row_members) {
    std::vector<trfe::TrfeNetImpl*> row_nets;
    std::string name;
    for (size_t k = 0; k < members.size(); ++k) {
      const size_t i = members[k];
      row_nets.push_back(nets[i].get());
      if (k == 0 || file_of[i] != file_of[members[k - 1]]) {
        name += (name.empty() ? "" : " + ") + weights[file_of[i]];
      }
    }
    const std::string description = trfe::DescribeMembers(row_nets, args.views);
    ProgressBar bar("eval " + name);
    auto scores = trfe::EvaluateTrfeEnsemble(
        row_nets, clouds, 32, [&](int done, int total) { bar.Update(done, total); }, args.views);
    bar.Finish();
    rows.push_back({name, description, scores});
  }
  rows.push_back({"PCA baseline", "principal axes, Y = largest spread, skewness signs",
                  trfe::EvaluatePcaBaseline(clouds)});
  PrintTrfeTable(std::cout, rows);
  for (size_t i = 0; i < nets.size() && !args.rendered; ++i) {
    if (nets[i]->options().part_classes <= 0) continue;
    std::cout << fmt::format(
                     "Part head of {}{} on the test clouds' centres:\n", weights[file_of[i]],
                     nets.size() > weights.size() ? fmt::format(" (network {})", i + 1) : "")
              << trfe::DescribePartScores(trfe::EvaluatePartHead(*nets[i], clouds));
  }
  if (!args.per_cloud.empty()) {
    std::cout << "Measuring how visible each half turn is on each shape (its symmetry defects)\n";
    WriteTrfeCloudCsv(args.per_cloud, rows, MeasureHalfTurnDefects(rows));
    std::cout << "Per-cloud results written to " << args.per_cloud << "\n";
  }
}

struct EnsembleArgs {
  std::string out;
  std::vector<std::string> weights;
};

void RunEnsemble(const EnsembleArgs& args) {
  std::vector<trfe::TrfeNet> nets;
  for (const std::string& w : args.weights) {
    for (trfe::TrfeNet& net : trfe::LoadTrfeEnsemble(w)) nets.push_back(net);
  }
  trfe::SaveTrfeEnsemble(nets, args.out);
  std::cout << fmt::format("Ensemble of {} networks written to {}\n", nets.size(), args.out);
}

struct PredictArgs {
  std::string cloud;
  std::string weights;
  int views = 0;
  int threads = 0;
  std::string parts_out;
};

void RunPredict(const PredictArgs& args) {
  if (args.threads > 0) torch::set_num_threads(args.threads);
  const std::string weights = WeightsOrDefault(args.weights);
  const trfe::CloudMatrix6f cloud = ReadCloudWithNormals(args.cloud);
  const trfe::TrfePredictor predictor(weights, args.views);
  const trfe::TrfePrediction p = predictor.Predict(cloud);
  PrintTrfePrediction(std::cout, args.cloud, p);
  std::cout << fmt::format("weights     {}\n", predictor.Describe());
  if (!args.parts_out.empty()) {
    if (p.centres.empty()) {
      throw std::invalid_argument("trfe predict: --parts-out needs weights with a part head (" +
                                  weights + " has none; `trfe train --part-weight`)");
    }
    io::WritePly(args.parts_out, CentresByPart(p));
    std::cout << fmt::format("parts       written to {} (the centres, coloured by part)\n",
                             args.parts_out);
  }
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
      ->add_option("--telescope-share", o.selection.telescope_share,
                   "Share of the no-symmetry training shapes that are telescopes, 0..1 "
                   "(default: the generator's mix, one in three)")
      ->check(CLI::Range(0.0, 1.0));
  train->add_option("--hold-out-family", o.selection.excluded_families,
                    "Leave this shape family out of the training and validation shapes, to score "
                    "the weights on it with 'trfe eval --family' (repeatable; the families: " +
                        FamilyList() + ")");
  train
      ->add_option("--validation-shapes", o.validation_shapes_per_category,
                   "Validation shapes per category (another split than the training shapes)")
      ->capture_default_str();
  train->add_option("--batch", o.batch_size, "Clouds per step")->capture_default_str();
  train->add_option("--lr", o.learning_rate, "Adam learning rate")->capture_default_str();
  train
      ->add_option("--direction-weight", o.loss.direction_weight,
                   "Weight of the direction decisions' cross-entropy in the loss (eq. 16 + the "
                   "direction head's term)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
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
  auto* raw_frame = train->add_flag("--raw-frame", train_args->raw_frame,
                                    "Ablation: feed the cloud as it is, not in its principal-axes "
                                    "frame");
  auto* principal_axes = train->add_flag(
      "--principal-axes-frame", train_args->principal_axes_frame,
      "Ablation: the principal-axes input frame as it is, not turned onto the cloud's dominant "
      "surface normals");
  train
      ->add_flag("--face-aligned-frame", train_args->face_aligned_frame,
                 "The default, kept for earlier command lines: the principal-axes input frame "
                 "turned onto the cloud's dominant surface normals (a box bus's faces), so that "
                 "it is not arbitrary in a plane of equal spread (docs/TRFE.md)")
      ->excludes(raw_frame)
      ->excludes(principal_axes);
  train
      ->add_option("--width-scale", train_args->width_scale,
                   "Variant: every layer's width times this (the embedding, both grouping layers "
                   "and so the attention, the fused feature, the heads: 32/32/64/128/128 at 1); "
                   "training and inference cost grow about with its square (docs/TRFE.md)")
      ->check(CLI::Range(0.25, 4.0))
      ->capture_default_str();
  train
      ->add_option("--neighbours", o.net.neighbours,
                   "Variant: k of the kNN grouping (the paper's 16; 8 here to fit the CPU budget)")
      ->check(CLI::Range(2, 32))
      ->capture_default_str();
  train
      ->add_option("--keypoints", o.net.keypoints,
                   "Keypoint pooling: learned attention maps that each pool the centres' "
                   "positions into one point, for the decisions of which way X and Y point "
                   "(0: none; docs/TRFE.md)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  train
      ->add_option("--part-weight", train_args->part_weight,
                   "Part loss: a head that names the part each of the encoder's centres lies on "
                   "(solar panel, aperture door, payload, ...), trained with this weight beside "
                   "the pose losses, so that the encoder learns to tell the parts whose place "
                   "gives the axes' ways (0: no part head; docs/TRFE.md)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  train->add_flag("--part-pooling", train_args->part_pooling,
                  "With the part head: append where each part is (the centres' mean position "
                  "weighted by the head's probability of the part) and its share of the centres "
                  "to the global feature, for the experts to read (docs/TRFE.md)");
  auto* no_z = train->add_flag(
      "--no-z-direction", train_args->no_z_direction,
      "Ablation: decide the ways of X and Y each on its own, without the third direction "
      "decision for Z (Z = X x Y) that lets an axis with a weak cue follow the other two");
  train
      ->add_flag("--z-direction", train_args->z_direction,
                 "The default, kept for earlier command lines: the Z direction decision")
      ->excludes(no_z);
  train->add_flag("--flip-views", train_args->flip_views,
                  "Variant: turn each training cloud's principal-axes frame by a random one of "
                  "its four sign flips, and combine all four at inference (measured worse than "
                  "the default, docs/TRFE.md)");
  train
      ->add_option("--rendered-share", o.rendered_share,
                   "Share of the training clouds rendered through the generator's depth sensors "
                   "(stereo, lidar) along partial trajectories and merged from the tracker's "
                   "keyframe clouds, 0..1 (docs/TRFE.md; 0: surface samples only)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  train
      ->add_option("--rendered-clouds", o.rendered_clouds_per_shape,
                   "Rendered merged clouds per training shape (rendered once before the first "
                   "epoch, about 0.2 s each per thread)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  train
      ->add_option("--side-crop-share", o.cloud.crop.side_share,
                   "Share of the no-symmetry training clouds that lose one side beyond a plane "
                   "across the wing axis, 0.15-0.4 radii from the origin: a wing the camera never "
                   "measured (docs/TRFE.md; 0: none)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  train->add_flag("--back-faces", train_args->back_faces,
                  "Sample the back sides of open surfaces too where they can be seen from outside "
                  "(the inside of a telescope's tube through its aperture), with the normal "
                  "facing the viewer, as the tracker's clouds have them (docs/TRFE.md)");
  train->add_flag("--no-sensor-model", train_args->no_sensor_model,
                  "Ablation: train on clean surface samples only, not on clouds made the way "
                  "the tracker sees a target (pixel density, lidar rows, range and normal noise, "
                  "outliers; docs/TRFE.md)");
  train->add_flag("--resume", train_args->resume,
                  "Continue a training that was stopped: the state written beside --out after "
                  "every epoch (OUT.state; removed when the training completes) is loaded and the "
                  "training goes on after its last epoch, to the weights an uninterrupted run "
                  "gives with the same --threads. The other options must be those of the "
                  "stopped run; without a state it starts at epoch 1");
  train->callback([train_args, train] {
    train_args->options.fingerprint = TrainingFingerprint(*train);
    RunTrain(*train_args);
  });

  auto eval_args = std::make_shared<EvalArgs>();
  auto* eval = trfe->add_subcommand(
      "eval", "Score weights on held-out procedural shapes against the PCA baseline (Table II)");
  eval->add_option("--weights", eval_args->weights,
                   "Weights file(s); several give one row each (default models/trfe_net.pt)");
  eval->add_option("--shapes", eval_args->shapes, "Test shapes per category")
      ->capture_default_str();
  eval->add_option("--clouds", eval_args->clouds, "Clouds (random views) per shape")
      ->capture_default_str();
  eval->add_option("--family", eval_args->families,
                   "Only the test shapes of this family, e.g. one the weights were trained "
                   "without ('trfe train --hold-out-family'; repeatable; the families: " +
                       FamilyList() + ")");
  auto* augment =
      eval->add_flag("--augment", eval_args->augment,
                     "Augment the test clouds too (jitter, scaling, panels, crops, dropout)");
  eval->add_flag("--back-faces", eval_args->back_faces,
                 "Test clouds with the back sides of open surfaces sampled where they can be seen "
                 "(as trfe train --back-faces; rendered clouds have them anyway)");
  eval->add_flag("--rendered", eval_args->rendered,
                 "Render the test clouds as the tracker would see them (the generator's depth "
                 "sensors along partial trajectories, the tracker's preprocessing, keyframe "
                 "clouds merged; docs/TRFE.md) instead of sampling the surface")
      ->excludes(augment);
  eval->add_option("--seed", eval_args->seed, "Seed of the test clouds")->capture_default_str();
  eval->add_option("--threads", eval_args->threads, "CPU threads")->capture_default_str();
  eval->add_option("--views", eval_args->views,
                   "Principal-axes flips to predict from and combine, 1..4 (0: 4 for weights "
                   "trained with flip views, else 1)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  eval->add_option("--per-cloud", eval_args->per_cloud,
                   "Also write every cloud's result, row by row, to this CSV file (shape, "
                   "category, E_R, line error, confidences, which body axes came out reversed)");
  eval->add_flag("--ensemble", eval_args->ensemble,
                 "Score all the --weights files together as one ensemble (probabilities "
                 "averaged, rotations combined) instead of one row each");
  eval->callback([eval_args] { RunEval(*eval_args); });

  auto ensemble_args = std::make_shared<EnsembleArgs>();
  auto* ensemble = trfe->add_subcommand(
      "ensemble",
      "Put several trained weights files into one ensemble file: eval, predict and track then "
      "average the members' answers (docs/TRFE.md)");
  ensemble->add_option("--out", ensemble_args->out, "Ensemble file to write")->required();
  ensemble
      ->add_option("--weights", ensemble_args->weights,
                   "Weights files to combine (ensemble files are flattened into their members)")
      ->required()
      ->check(CLI::ExistingFile);
  ensemble->callback([ensemble_args] { RunEnsemble(*ensemble_args); });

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
  predict->add_option(
      "--parts-out", predict_args->parts_out,
      "With weights that have a part head: write the network's centres as a PLY point cloud "
      "coloured by the part it names (aperture door red, solar panels blue, ...; the colours are "
      "listed in docs/TRFE.md)");
  predict
      ->add_option("--threads", predict_args->threads,
                   "CPU threads for the network (0: Torch's default, every core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  predict->callback([predict_args] { RunPredict(*predict_args); });

  AddTrfeFitOriginCommand(*trfe);
}

}  // namespace ncslam::apps
