// TRFE-Net inference time (target: <= 100 ms per cloud on the 2-core machine): one merged
// cloud of 2048 points with normals through TrfePredictor::Predict (normalisation, principal
// axes, the network, the expert's rotation), with the committed weights (models/trfe_net.pt)
// or, when they are missing, a freshly initialised network of the same architecture. The
// arguments are the number of Torch threads and of views (principal-axes flips combined; the
// committed weights' default is 4 when they were trained with flip views).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <filesystem>

#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/sim/trfe_dataset.h"

namespace {

std::filesystem::path Weights() {
  std::filesystem::path path = ncslam::trfe::DefaultTrfeWeights();
  if (path.empty()) {
    path = std::filesystem::temp_directory_path() / "ncslam_bench_trfe.pt";
    ncslam::trfe::TrfeNet net(ncslam::trfe::TrfeNetOptions{});
    ncslam::trfe::SaveTrfeWeights(net, path);
  }
  return path;
}

void BM_TrfePredict(benchmark::State& state) {
  torch::set_num_threads(static_cast<int>(state.range(0)));
  const ncslam::trfe::TrfePredictor predictor(Weights(), static_cast<int>(state.range(1)));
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
    ->ArgsProduct({{1, 2}, {1, 2, 4}})
    ->ArgNames({"threads", "views"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
