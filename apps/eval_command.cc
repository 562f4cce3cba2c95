// `ncslam eval`: scores a run's estimated poses (and optionally its mesh) against a sequence's
// ground truth. Parsing and printing only; the work is eval::EvaluateRun (eval/run_evaluation.h).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "ncslam/eval/evaluation_report.h"
#include "ncslam/eval/run_evaluation.h"
#include "ncslam/pipeline/sequence_depth_views.h"

namespace ncslam::apps {
namespace {

struct EvalArgs {
  std::string gt_dir;
  std::string est_dir;
  std::string align = "first-frame";
  std::string gt_mesh;
  std::string est_mesh;
  double spacing_mm = 5.0;
  std::int64_t max_samples = 3000000;
  std::uint64_t seed = 0;
  bool json = false;
  bool observed = true;
};

void RunEval(const EvalArgs& args) {
  eval::RunEvaluationOptions options;
  options.sequence_dir = args.gt_dir;
  options.run_dir = args.est_dir;
  options.alignment = eval::ParseAlignment(args.align);
  if (!args.gt_mesh.empty()) options.gt_mesh = args.gt_mesh;
  if (!args.est_mesh.empty()) options.est_mesh = args.est_mesh;
  // A run with model.ply on a sequence with model/mesh.ply: the chamfer distance too.
  eval::UseRunModelIfPresent(options);
  options.chamfer.sampling.spacing = 1e-3 * args.spacing_mm;
  options.chamfer.sampling.max_samples = args.max_samples;
  options.chamfer.sampling.seed = args.seed;
  // The part of the true surface the sequence's depth measured (eval/observed_surface.h).
  if (options.gt_mesh && args.observed)
    options.read_depth = SequenceDepthViews(options.sequence_dir);

  const eval::RunEvaluation evaluation = eval::EvaluateRun(options);
  for (const std::string& warning : eval::EvaluationWarnings(evaluation)) {
    std::cerr << "ncslam eval: warning: " << warning << "\n";
  }
  std::cout << (args.json ? eval::FormatEvaluationJson(evaluation)
                          : eval::FormatEvaluationTable(evaluation));
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Score estimated poses (and optionally a reconstructed mesh) against ground truth.\n"
      "Reads SEQ_DIR/ob_in_cam/ (true T_cam_obj, one 4x4 file per frame) and\n"
      "RUN_DIR/ob_in_cam/ (estimates, same format), and prints the ESA Kelvins pose\n"
      "score: E_T (relative translation error), E_R (rotation error, degrees) and\n"
      "E_P = mean of E_R [rad] + E_T, over the ground-truth frames that have an estimate.\n"
      "With --gt-mesh and --est-mesh it also prints the chamfer distance (cm, and\n"
      "relative to the true model's size). Definitions: docs/METRICS.md; file formats:\n"
      "docs/DATASET.md.\n"
      "Example: ncslam eval --gt data/seq01 --est runs/seq01 --align trf");
  cmd->add_option("--gt", args->gt_dir,
                  "Sequence directory with the ground truth: ob_in_cam/ holds the\n"
                  "true poses, model/symmetries.txt (optional) the symmetries.")
      ->required()
      ->check(CLI::ExistingDirectory)
      ->type_name("SEQ_DIR");
  cmd->add_option("--est", args->est_dir,
                  "Run output directory: its ob_in_cam/ holds the estimates.")
      ->required()
      ->check(CLI::ExistingDirectory)
      ->type_name("RUN_DIR");
  cmd->add_option("--align", args->align,
                  "How the estimate's frame is matched to the true object frame:\n"
                  "first-frame: the estimate is in its own frame (e.g. the\n"
                  "  tracker's SRF); the constant offset is fixed at the first\n"
                  "  scored frame.\n"
                  "trf: the estimate is in the target's body frame (after TRF\n"
                  "  estimation); scored directly, best symmetry per frame.")
      ->check(CLI::IsMember({"first-frame", "trf"}))
      ->capture_default_str();
  CLI::Option* gt_mesh =
      cmd->add_option("--gt-mesh", args->gt_mesh,
                      "True mesh, in the object frame (PLY, OBJ, STL, glTF/GLB, ...).\n"
                      "Without --gt-mesh/--est-mesh, SEQ_DIR/model/mesh.ply and\n"
                      "RUN_DIR/model.ply are scored when both exist.")
          ->check(CLI::ExistingFile)
          ->type_name("FILE");
  CLI::Option* est_mesh =
      cmd->add_option("--est-mesh", args->est_mesh,
                      "Estimated mesh, in the estimate's frame (e.g. RUN_DIR/model.ply);\n"
                      "moved to the object frame with the poses' alignment.")
          ->check(CLI::ExistingFile)
          ->type_name("FILE");
  gt_mesh->needs(est_mesh);
  est_mesh->needs(gt_mesh);
  cmd->add_option("--spacing-mm", args->spacing_mm,
                  "Chamfer sampling: one surface sample per spacing^2 of area.")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-samples", args->max_samples,
                  "Chamfer sampling: at most this many samples per mesh; a\n"
                  "larger surface is sampled more coarsely (with a warning).")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the chamfer surface sampling.")
      ->capture_default_str();
  cmd->add_flag("!--no-observed", args->observed,
                "Skip the chamfer distance over the part of the true surface the\n"
                "sequence's depth measured (by default computed when SEQ_DIR has\n"
                "depth/: it reads every frame's depth, a few seconds).");
  cmd->add_flag("--json", args->json,
                "Print one JSON object instead of the table (keys: align,\n"
                "E_T, E_R_deg, E_P, frames, missing, ..., chamfer_cm, chamfer_rel).");
  cmd->callback([args] { RunEval(*args); });
}

}  // namespace ncslam::apps
