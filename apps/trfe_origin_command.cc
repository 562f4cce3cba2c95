// `ncslam trfe fit-origin`: fits the learned TRF origin (docs/TRFE.md "Learned origin") of a
// trained weights file on rendered clouds of the training shapes, scores it on rendered clouds
// of the test shapes, and writes the weights with it.
#include <fmt/core.h>
#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/training/trfe_origin_fit.h"
#include "ncslam/training/trfe_rendered_cloud.h"

namespace ncslam::apps {
namespace {

struct FitOriginArgs {
  std::string weights, out;
  int shapes = 300, clouds = 3, test_shapes = 40, test_clouds = 3;
  double lambda = 1e-4;
  std::uint64_t seed = 1;
  int threads = 2;
};

std::string Cell(double v) { return std::isnan(v) ? "-" : fmt::format("{:.4f}", v); }

void PrintOriginTable(std::ostream& out, const std::string& title,
                      const trfe::TrfeOriginScores& scores) {
  out << title << "\n"
      << fmt::format("  {:<10} {:>7} {:>10} {:>14} {:>10} {:>16}\n", "category", "clouds", "seen",
                     "seen centred", "learned", "learned centred");
  auto row = [&](const std::string& name, const trfe::TrfeOriginScore& s) {
    out << fmt::format("  {:<10} {:>7} {:>10} {:>14} {:>10} {:>16}\n", name, s.clouds, Cell(s.seen),
                       Cell(s.seen_centred), Cell(s.learned), Cell(s.learned_centred));
  };
  for (int c = 0; c < trfe::kNumCategories; ++c) {
    if (scores.per_category[c].clouds > 0) row(trfe::CategoryName(c), scores.per_category[c]);
  }
  row("all", scores.all);
}

void RunFitOrigin(const FitOriginArgs& args) {
  torch::set_num_threads(args.threads);
  std::vector<trfe::TrfeNet> nets = trfe::LoadTrfeEnsemble(args.weights);
  std::cout << fmt::format(
                   "Learned origin for {} ({} network{}): ridge lambda {:g}, fitted on {} "
                   "rendered clouds of each of {} training shapes per category\n",
                   args.weights, nets.size(), nets.size() > 1 ? "s" : "", args.lambda, args.clouds,
                   args.shapes)
            << std::flush;
  const trfe::TrfeRenderOptions render;
  std::vector<sim::TrfeCloud> train, test;
  {
    ProgressBar bar("render training clouds");
    train = trfe::MakeRenderedTrfeClouds(sim::TrfeSplit::kTrain, args.shapes, args.clouds, render,
                                         args.seed, {}, args.threads,
                                         [&](int done, int total) { bar.Update(done, total); });
    bar.Finish();
  }
  {
    ProgressBar bar("render test clouds");
    test = trfe::MakeRenderedTrfeClouds(sim::TrfeSplit::kTest, args.test_shapes, args.test_clouds,
                                        render, args.seed, {}, args.threads,
                                        [&](int done, int total) { bar.Update(done, total); });
    bar.Finish();
  }
  std::vector<trfe::TrfeNetImpl*> members;
  for (trfe::TrfeNet& net : nets) members.push_back(net.get());
  const bool had_origin = !nets.front()->origin_regressor().empty();
  const trfe::TrfeOriginScores before = trfe::ScoreTrfeOrigin(members, test);
  for (size_t i = 0; i < nets.size(); ++i) {
    ProgressBar bar(fmt::format("fit network {} of {}", i + 1, nets.size()));
    trfe::FitTrfeOrigin(*nets[i], train, args.lambda, 32,
                        [&](int done, int total) { bar.Update(done, total); });
    bar.Finish();
  }
  const trfe::TrfeOriginScores after = trfe::ScoreTrfeOrigin(members, test);
  std::cout << fmt::format(
      "Origin error on {} rendered test clouds ({} held-out shapes per category x {}), mean "
      "distance to the true surface centroid in shape radii. seen: the seen cloud's "
      "area-uniform centroid; centred: along the axes the predicted category's symmetries "
      "reverse, the middle of the seen extent (the tracker's trfe.symmetric_origin).\n",
      test.size(), args.test_shapes, args.test_clouds);
  if (had_origin) PrintOriginTable(std::cout, "The learned origin the file had:", before);
  PrintOriginTable(std::cout, "The learned origin fitted now:", after);
  if (nets.size() == 1) {
    trfe::SaveTrfeWeights(nets.front(), args.out);
  } else {
    trfe::SaveTrfeEnsemble(nets, args.out);
  }
  std::cout << "Weights with the learned origin written to " << args.out << "\n";
}

}  // namespace

void AddTrfeFitOriginCommand(CLI::App& trfe) {
  auto args = std::make_shared<FitOriginArgs>();
  auto* fit = trfe.add_subcommand(
      "fit-origin",
      "Fit the learned TRF origin of trained weights (where the whole target's surface centroid "
      "lies, from the part that was seen) on rendered clouds, score it, and write the weights "
      "with it; the network itself is not changed (docs/TRFE.md)");
  fit->add_option("--weights", args->weights, "Trained weights file (or ensemble file)")
      ->required()
      ->check(CLI::ExistingFile);
  fit->add_option("--out", args->out, "Weights file to write (may be the same file)")->required();
  fit->add_option("--shapes", args->shapes, "Training shapes per category")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  fit->add_option("--clouds", args->clouds, "Rendered clouds per training shape")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  fit->add_option("--test-shapes", args->test_shapes, "Held-out test shapes per category")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  fit->add_option("--test-clouds", args->test_clouds, "Rendered clouds per test shape")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  fit->add_option("--lambda", args->lambda, "Ridge weight per training cloud")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  fit->add_option("--seed", args->seed, "Seed of the rendered clouds")->capture_default_str();
  fit->add_option("--threads", args->threads, "CPU threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  fit->callback([args] { RunFitOrigin(*args); });
}

}  // namespace ncslam::apps
