#include "ncslam/training/trfe_origin_fit.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncslam/frontends/trf_origin.h"
#include "ncslam/frontends/trfe/area_uniform_points.h"
#include "ncslam/frontends/trfe/trfe_inference.h"

namespace ncslam::trfe {
namespace {

// The true TRF origin in a cloud's normalised frame.
Eigen::Vector3d TrueOrigin(const sim::TrfeCloud& cloud) { return -cloud.centroid / cloud.scale; }

// The batches [begin, end) of `count` items.
template <typename F>
void ForBatches(size_t count, int batch_size, const F& f,
                const std::function<void(int, int)>& progress) {
  const size_t step = static_cast<size_t>(std::max(1, batch_size));
  for (size_t begin = 0; begin < count; begin += step) {
    const size_t end = std::min(count, begin + step);
    f(begin, end);
    if (progress) progress(static_cast<int>(end), static_cast<int>(count));
  }
}

}  // namespace

TrfeOriginRegressor FitTrfeOrigin(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                                  double lambda, int batch_size,
                                  const std::function<void(int done, int total)>& progress) {
  if (clouds.empty()) throw std::invalid_argument("FitTrfeOrigin: no clouds");
  std::vector<Eigen::VectorXd> features;
  std::vector<Eigen::Vector3d> offsets;
  std::vector<int> categories;
  torch::NoGradGuard no_grad;
  net.eval();
  ForBatches(
      clouds.size(), batch_size,
      [&](size_t begin, size_t end) {
        std::vector<CloudMatrix6f> batch;
        for (size_t i = begin; i < end; ++i) batch.push_back(clouds[i].points_normals);
        std::vector<Eigen::Matrix3d> R_cloud_input;
        const torch::Tensor input = StackInput(batch, InputFrameOf(net.options()), &R_cloud_input);
        const torch::Tensor encoded = net.Encode(input);
        for (size_t i = begin; i < end; ++i) {
          // A network of fewer categories (an older three-category one) has no regression for
          // the others' clouds.
          if (static_cast<int64_t>(clouds[i].category) >= net.options().num_categories) continue;
          const Eigen::Matrix3d& R = R_cloud_input[i - begin];
          const OriginInput in =
              MakeOriginInput(batch[i - begin], R, encoded, static_cast<int64_t>(i - begin));
          features.push_back(in.features);
          offsets.push_back(R.transpose() * TrueOrigin(clouds[i]) - in.geometry.reference);
          categories.push_back(static_cast<int>(clouds[i].category));
        }
      },
      progress);
  TrfeOriginRegressor regressor = FitOriginRegressor(
      features, offsets, categories, static_cast<int>(net.options().num_categories), lambda);
  net.set_origin_regressor(regressor);
  return regressor;
}

TrfeOriginScores ScoreTrfeOrigin(const std::vector<TrfeNetImpl*>& nets,
                                 const std::vector<sim::TrfeCloud>& clouds, int batch_size,
                                 const std::function<void(int done, int total)>& progress) {
  TrfeOriginScores scores;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto add = [](TrfeOriginScore& s, double seen, double seen_centred, double learned,
                double learned_centred) {
    s.seen += seen, s.seen_centred += seen_centred, s.learned += learned;
    s.learned_centred += learned_centred, ++s.clouds;
  };
  ForBatches(
      clouds.size(), batch_size,
      [&](size_t begin, size_t end) {
        std::vector<CloudMatrix6f> batch;
        for (size_t i = begin; i < end; ++i) batch.push_back(clouds[i].points_normals);
        const std::vector<TrfePrediction> predictions = PredictEnsemble(nets, batch);
        for (size_t i = begin; i < end; ++i) {
          const sim::TrfeCloud& cloud = clouds[i];
          const TrfePrediction& p = predictions[i - begin];
          // The tracker's voxel: 1/20 of the cloud's radius, which is 1 here.
          const std::vector<Eigen::Vector3d> points =
              AreaUniformPoints(cloud.points_normals, kOriginVoxel);
          const std::array<bool, 3> centred = CentredAxes(p.category);
          const Eigen::Vector3d seen = SymmetricOrigin(points, p.R_cloud_trf, {});
          const Eigen::Vector3d seen_centred = SymmetricOrigin(points, p.R_cloud_trf, centred);
          const Eigen::Vector3d truth = TrueOrigin(cloud);
          const double radii = cloud.scale / cloud.shape_radius;  // normalised units to radii
          auto error = [&](const Eigen::Vector3d& o) { return (o - truth).norm() * radii; };
          const double learned = p.has_origin ? error(p.origin) : nan;
          const double learned_centred =
              p.has_origin ? error(SymmetricOrigin(points, p.R_cloud_trf, centred, p.origin)) : nan;
          for (TrfeOriginScore* s :
               {&scores.per_category[static_cast<int>(cloud.category)], &scores.all}) {
            add(*s, error(seen), error(seen_centred), learned, learned_centred);
          }
        }
      },
      progress);
  auto mean = [](TrfeOriginScore& s) {
    if (s.clouds == 0) return;
    for (double* v : {&s.seen, &s.seen_centred, &s.learned, &s.learned_centred}) *v /= s.clouds;
  };
  for (TrfeOriginScore& s : scores.per_category) mean(s);
  mean(scores.all);
  return scores;
}

}  // namespace ncslam::trfe
