#include "ncslam/frontends/trfe/trfe_predictor.h"

#include <fmt/core.h>

#include <chrono>
#include <numeric>
#include <random>
#include <stdexcept>

#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/frontends/trfe/trfe_weights.h"

namespace ncslam::trfe {

CloudMatrix6f NormaliseCloud(const CloudMatrix6f& cloud, int num_points, std::uint64_t seed,
                             Eigen::Vector3d* centroid_out, double* scale_out) {
  if (cloud.rows() < 16) {
    throw std::invalid_argument("TRFE: a cloud needs at least 16 points, got " +
                                std::to_string(cloud.rows()));
  }
  if (!cloud.allFinite()) throw std::invalid_argument("TRFE: the cloud has non-finite values");
  const Eigen::Vector3d centroid = cloud.leftCols<3>().cast<double>().colwise().mean();
  const double scale = (cloud.leftCols<3>().cast<double>().rowwise() - centroid.transpose())
                           .rowwise()
                           .norm()
                           .maxCoeff();
  if (!(scale > 0)) throw std::invalid_argument("TRFE: the cloud has zero extent");
  std::vector<int> rows(cloud.rows());
  std::iota(rows.begin(), rows.end(), 0);
  std::mt19937_64 rng(seed);
  if (cloud.rows() >= num_points) {
    if (cloud.rows() > num_points) std::shuffle(rows.begin(), rows.end(), rng);
    rows.resize(num_points);
  } else {
    std::uniform_int_distribution<int> pick(0, static_cast<int>(cloud.rows()) - 1);
    while (static_cast<int>(rows.size()) < num_points) rows.push_back(pick(rng));
  }
  CloudMatrix6f out(num_points, 6);
  for (int i = 0; i < num_points; ++i) {
    out.row(i) = cloud.row(rows[i]);
    out.block<1, 3>(i, 0) =
        ((cloud.block<1, 3>(rows[i], 0).cast<double>() - centroid.transpose()) / scale)
            .cast<float>();
    const float length = out.block<1, 3>(i, 3).norm();
    if (length > 0) out.block<1, 3>(i, 3) /= length;
  }
  if (centroid_out) *centroid_out = centroid;
  if (scale_out) *scale_out = scale;
  return out;
}

struct TrfePredictor::Impl {
  std::vector<TrfeNet> nets;  // one, or the members of an ensemble file
  std::vector<TrfeNetImpl*> members;
  std::filesystem::path path;
  int views = 0;  // 0: each member's default
};

TrfePredictor::TrfePredictor(const std::filesystem::path& weights, int views) : impl_(new Impl) {
  impl_->nets = LoadTrfeEnsemble(weights);
  impl_->path = weights;
  impl_->views = views;
  for (TrfeNet& net : impl_->nets) {
    impl_->members.push_back(net.get());
    try {
      ResolveViews(net->options(), views);  // fail here, not at the first prediction
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(weights.string() + ": " + e.what());
    }
  }
}
TrfePredictor::~TrfePredictor() = default;
TrfePredictor::TrfePredictor(TrfePredictor&&) noexcept = default;
TrfePredictor& TrfePredictor::operator=(TrfePredictor&&) noexcept = default;

TrfePrediction TrfePredictor::Predict(const CloudMatrix6f& cloud) const {
  const auto start = std::chrono::steady_clock::now();
  Eigen::Vector3d centroid;
  double scale = 0.0;
  const CloudMatrix6f input =
      NormaliseCloud(cloud, kTrfeCloudPoints, /*seed=*/0, &centroid, &scale);
  TrfePrediction prediction = PredictEnsemble(impl_->members, {input}, impl_->views).front();
  prediction.centroid = centroid;
  prediction.scale = scale;
  if (prediction.has_origin) prediction.origin = centroid + scale * prediction.origin;
  for (Eigen::Vector3d& c : prediction.centres) c = centroid + scale * c;
  prediction.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return prediction;
}

std::string TrfePredictor::Describe() const {
  return fmt::format("{} ({})", impl_->path.string(),
                     DescribeMembers(impl_->members, impl_->views));
}

std::filesystem::path DefaultTrfeWeights() {
#ifdef NCSLAM_DEFAULT_TRFE_WEIGHTS
  const std::filesystem::path path = NCSLAM_DEFAULT_TRFE_WEIGHTS;
  if (std::filesystem::is_regular_file(path)) return path;
#endif
  return {};
}

}  // namespace ncslam::trfe
