// TRFE-Net inference time (target: <= 100 ms per cloud on the 2-core machine): one merged
// cloud of 2048 points with normals through TrfePredictor::Predict (normalisation, principal
// axes, the network, the expert's rotation), with the committed weights (models/trfe_net.pt)
// or, when they are missing, a freshly initialised network of the same architecture. The
// arguments are the number of Torch threads and of views (principal-axes flips combined; the
// committed weights' default is 4 when they were trained with flip views). Other weights:
// NCSLAM_BENCH_TRFE_WEIGHTS=W.pt build/bench/ncslam_bench_trfe (a candidate must stay within
// the target before it replaces the committed file).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/sim/trfe_dataset.h"

namespace {

std::filesystem::path Weights() {
  if (const char* given = std::getenv("NCSLAM_BENCH_TRFE_WEIGHTS"); given && *given) {
    if (!std::filesystem::is_regular_file(given)) {
      std::fprintf(stderr, "ncslam_bench_trfe: NCSLAM_BENCH_TRFE_WEIGHTS: no file %s\n", given);
      std::exit(2);
    }
    return given;
  }
  std::filesystem::path path = ncslam::trfe::DefaultTrfeWeights();
  if (path.empty()) {
    path = std::filesystem::temp_directory_path() / "ncslam_bench_trfe.pt";
    ncslam::trfe::TrfeNet net(ncslam::trfe::TrfeNetOptions{});
    ncslam::trfe::SaveTrfeWeights(net, path);
  }
  return path;
}

// The same weights with a learned origin (zero regressions: the cost does not depend on them),
// written once to a temporary file.
std::filesystem::path WeightsWithOrigin() {
  static const std::filesystem::path path = [] {
    ncslam::trfe::TrfeNet net = ncslam::trfe::LoadTrfeEnsemble(Weights()).front();
    ncslam::trfe::TrfeOriginRegressor origin;
    const auto rows = net->FeatureWidth() + ncslam::trfe::kOriginQuantileFeatures + 1;
    for (int64_t k = 0; k < net->options().num_categories; ++k) {
      origin.weights.push_back(Eigen::MatrixXd::Zero(rows, 3));
    }
    net->set_origin_regressor(origin);
    const auto out = std::filesystem::temp_directory_path() / "ncslam_bench_trfe_origin.pt";
    ncslam::trfe::SaveTrfeWeights(net, out);
    return out;
  }();
  return path;
}

// Arguments: threads, views, and 1 for weights with a learned origin (its extra cost: the
// input-frame cloud's area-uniform centroid and quantiles, and one small product).
void BM_TrfePredict(benchmark::State& state) {
  torch::set_num_threads(static_cast<int>(state.range(0)));
  const ncslam::trfe::TrfePredictor predictor(state.range(2) ? WeightsWithOrigin() : Weights(),
                                              static_cast<int>(state.range(1)));
  const auto shape = ncslam::sim::MakeTrfeShape(ncslam::sim::ShapeCategory::kNoSymmetry, 900001,
                                                ncslam::sim::TrfeShapeOptions{});
  ncslam::sim::TrfeCloudOptions options;
  options.augment = false;
  const auto cloud = ncslam::sim::MakeTrfeCloud(shape, options, 1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(predictor.Predict(cloud.points_normals));
  }
}
BENCHMARK(BM_TrfePredict)
    ->ArgsProduct({{1, 2}, {1, 2, 4}, {0, 1}})
    ->ArgNames({"threads", "views", "origin"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
