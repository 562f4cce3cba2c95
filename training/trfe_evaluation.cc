#include "ncslam/training/trfe_evaluation.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "ncslam/frontends/trfe/pca_frame.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_inference.h"

namespace ncslam::trfe {

std::vector<sim::TrfeShape> MakeTrfeShapes(sim::TrfeSplit split, int shapes_per_category,
                                           const sim::TrfeShapeSelection& selection,
                                           const sim::TrfeShapeOptions& shape) {
  std::vector<std::pair<sim::ShapeCategory, unsigned>> instances;
  for (int c = 0; c < kNumCategories; ++c) {
    const auto category = static_cast<sim::ShapeCategory>(c);
    for (unsigned seed : sim::TrfeSplitSeeds(split, shapes_per_category, category, selection)) {
      instances.emplace_back(category, seed);
    }
  }
  std::vector<sim::TrfeShape> shapes(instances.size());
  at::parallel_for(0, shapes.size(), 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      shapes[i] = sim::MakeTrfeShape(instances[i].first, instances[i].second, shape);
    }
  });
  return shapes;
}

std::vector<sim::TrfeCloud> MakeTrfeClouds(sim::TrfeSplit split, int shapes_per_category,
                                           int clouds_per_shape,
                                           const sim::TrfeCloudOptions& options, std::uint64_t seed,
                                           const sim::TrfeShapeSelection& selection,
                                           const sim::TrfeShapeOptions& shape) {
  const std::vector<sim::TrfeShape> shapes =
      MakeTrfeShapes(split, shapes_per_category, selection, shape);
  std::vector<sim::TrfeCloud> clouds(shapes.size() * clouds_per_shape);
  at::parallel_for(0, clouds.size(), 1, [&](int64_t begin, int64_t end) {
    for (int64_t index = begin; index < end; ++index) {
      clouds[index] =
          sim::MakeTrfeCloud(shapes[index / clouds_per_shape], options, seed * 1000003u + index);
    }
  });
  return clouds;
}

TrfeScores Summarise(const std::vector<sim::TrfeCloud>& clouds, const std::vector<double>& errors,
                     const std::vector<double>& line_errors, const std::vector<bool>& correct,
                     double milliseconds_per_cloud) {
  if (errors.size() != clouds.size() || line_errors.size() != clouds.size() ||
      correct.size() != clouds.size()) {
    throw std::invalid_argument("Summarise: one error, line error and verdict per cloud");
  }
  auto score = [&](int category) {
    std::vector<double> e;
    double line_sum = 0.0;
    int right = 0;
    for (size_t i = 0; i < clouds.size(); ++i) {
      if (category >= 0 && static_cast<int>(clouds[i].category) != category) continue;
      e.push_back(errors[i] * 180.0 / M_PI);
      line_sum += line_errors[i] * 180.0 / M_PI;
      right += correct[i] ? 1 : 0;
    }
    TrfeScore s;
    s.count = static_cast<int>(e.size());
    if (e.empty()) return s;
    s.mean_line_error_deg = line_sum / e.size();
    for (double v : e) {
      s.mean_error_deg += v / e.size();
      s.within_10deg += (v < 10.0) / double(e.size());
      s.beyond_90deg += (v > 90.0) / double(e.size());
    }
    // The middle value, or the mean of the two middle values for an even count.
    const size_t middle = e.size() / 2;
    std::nth_element(e.begin(), e.begin() + middle, e.end());
    s.median_error_deg = e[middle];
    if (e.size() % 2 == 0) {
      s.median_error_deg =
          0.5 * (s.median_error_deg + *std::max_element(e.begin(), e.begin() + middle));
    }
    s.accuracy = right / double(e.size());
    return s;
  };
  TrfeScores scores;
  for (size_t i = 0; i < clouds.size(); ++i) {
    TrfeCloudScore c;
    c.shape = clouds[i].shape_name;
    c.category = static_cast<int>(clouds[i].category);
    c.correct = correct[i];
    c.error_deg = errors[i] * 180.0 / M_PI;
    c.line_error_deg = line_errors[i] * 180.0 / M_PI;
    scores.per_cloud.push_back(c);
  }
  for (int c = 0; c < kNumCategories; ++c) scores.per_category[c] = score(c);
  scores.all = score(-1);
  scores.milliseconds_per_cloud = milliseconds_per_cloud;
  return scores;
}

TrfeScores EvaluateTrfeNet(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                           int batch_size, const std::function<void(int, int)>& progress,
                           int views) {
  return EvaluateTrfeEnsemble({&net}, clouds, batch_size, progress, views);
}

TrfeScores EvaluateTrfeEnsemble(const std::vector<TrfeNetImpl*>& nets,
                                const std::vector<sim::TrfeCloud>& clouds, int batch_size,
                                const std::function<void(int, int)>& progress, int views) {
  std::vector<double> errors(clouds.size()), line_errors(clouds.size());
  std::vector<bool> correct(clouds.size());
  std::vector<double> confidence(clouds.size()), direction_confidence(clouds.size());
  std::vector<std::array<int, 3>> reversed(clouds.size());
  double milliseconds = 0.0;
  for (size_t begin = 0; begin < clouds.size(); begin += batch_size) {
    const size_t end = std::min(clouds.size(), begin + batch_size);
    std::vector<CloudMatrix6f> batch;
    for (size_t i = begin; i < end; ++i) batch.push_back(clouds[i].points_normals);
    const std::vector<TrfePrediction> predictions = PredictEnsemble(nets, batch, views);
    for (size_t i = begin; i < end; ++i) {
      const TrfePrediction& p = predictions[i - begin];
      const int truth = static_cast<int>(clouds[i].category);
      errors[i] = CategoryRotationError(p.R_cloud_trf, clouds[i].R_cloud_trf, truth);
      line_errors[i] = LineRotationError(p.R_cloud_trf, clouds[i].R_cloud_trf, truth);
      reversed[i] = ReversedAxes(p.R_cloud_trf, clouds[i].R_cloud_trf, truth);
      correct[i] = p.category == truth;
      confidence[i] = p.confidence;
      direction_confidence[i] = p.direction_confidence;
      milliseconds += p.milliseconds;
    }
    if (progress) progress(static_cast<int>(end), static_cast<int>(clouds.size()));
  }
  TrfeScores scores = Summarise(clouds, errors, line_errors, correct,
                                milliseconds / std::max<size_t>(1, clouds.size()));
  for (size_t i = 0; i < clouds.size(); ++i) {
    scores.per_cloud[i].confidence = confidence[i];
    scores.per_cloud[i].direction_confidence = direction_confidence[i];
    scores.per_cloud[i].reversed = reversed[i];
  }
  return scores;
}

TrfeScores EvaluatePcaBaseline(const std::vector<sim::TrfeCloud>& clouds) {
  std::vector<double> errors(clouds.size()), line_errors(clouds.size());
  std::vector<bool> correct(clouds.size(), true);
  std::vector<std::array<int, 3>> reversed(clouds.size());
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < clouds.size(); ++i) {
    const Eigen::Matrix3d R = PcaBaselineRotation(clouds[i].points_normals);
    const int truth = static_cast<int>(clouds[i].category);
    errors[i] = CategoryRotationError(R, clouds[i].R_cloud_trf, truth);
    line_errors[i] = LineRotationError(R, clouds[i].R_cloud_trf, truth);
    reversed[i] = ReversedAxes(R, clouds[i].R_cloud_trf, truth);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  TrfeScores scores =
      Summarise(clouds, errors, line_errors, correct, ms / std::max<size_t>(1, clouds.size()));
  for (size_t i = 0; i < clouds.size(); ++i) scores.per_cloud[i].reversed = reversed[i];
  return scores;
}

}  // namespace ncslam::trfe
