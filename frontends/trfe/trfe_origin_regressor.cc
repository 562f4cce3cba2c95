#include "ncslam/frontends/trfe/trfe_origin_regressor.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ncslam/frontends/trfe/area_uniform_points.h"

namespace ncslam::trfe {

OriginGeometry MakeOriginGeometry(const CloudMatrix6f& input_cloud) {
  if (input_cloud.rows() == 0) throw std::invalid_argument("MakeOriginGeometry: empty cloud");
  OriginGeometry g;
  g.reference = AreaUniformCentroid(input_cloud, kOriginVoxel);
  g.quantiles.resize(kOriginQuantileFeatures);
  const double levels[] = {0.01, 0.05, 0.5, 0.95, 0.99};
  std::vector<float> coordinate(input_cloud.rows());
  for (int axis = 0; axis < 3; ++axis) {
    for (Eigen::Index r = 0; r < input_cloud.rows(); ++r) coordinate[r] = input_cloud(r, axis);
    std::sort(coordinate.begin(), coordinate.end());
    for (int k = 0; k < 5; ++k) {
      const auto at = static_cast<size_t>(levels[k] * static_cast<double>(coordinate.size() - 1));
      g.quantiles[axis * 5 + k] = coordinate[at] - g.reference[axis];
    }
  }
  return g;
}

Eigen::VectorXd OriginFeatures(const Eigen::VectorXd& feature, const OriginGeometry& geometry) {
  Eigen::VectorXd x(feature.size() + geometry.quantiles.size() + 1);
  x << feature, geometry.quantiles, 1.0;
  return x;
}

Eigen::Vector3d TrfeOriginRegressor::Predict(int category, const Eigen::VectorXd& features,
                                             const OriginGeometry& geometry) const {
  if (category < 0 || category >= static_cast<int>(weights.size())) {
    throw std::invalid_argument("TrfeOriginRegressor: no weights for category " +
                                std::to_string(category));
  }
  const Eigen::MatrixXd& W = weights[category];
  if (features.size() != W.rows()) {
    throw std::invalid_argument("TrfeOriginRegressor: " + std::to_string(features.size()) +
                                " features, the weights take " + std::to_string(W.rows()));
  }
  return geometry.reference + W.transpose() * features;
}

TrfeOriginRegressor FitOriginRegressor(const std::vector<Eigen::VectorXd>& features,
                                       const std::vector<Eigen::Vector3d>& offsets,
                                       const std::vector<int>& categories, int num_categories,
                                       double lambda) {
  if (features.empty() || features.size() != offsets.size() ||
      features.size() != categories.size()) {
    throw std::invalid_argument(
        "FitOriginRegressor: one offset and one category per feature vector, and at least one");
  }
  if (num_categories < 1 || !(lambda > 0.0) || !std::isfinite(lambda)) {
    throw std::invalid_argument("FitOriginRegressor: categories and lambda must be positive");
  }
  const Eigen::Index width = features.front().size();
  TrfeOriginRegressor out;
  out.lambda = lambda;
  out.clouds.assign(num_categories, 0);
  std::vector<Eigen::MatrixXd> AtA(num_categories, Eigen::MatrixXd::Zero(width, width));
  std::vector<Eigen::MatrixXd> AtY(num_categories, Eigen::MatrixXd::Zero(width, 3));
  for (size_t i = 0; i < features.size(); ++i) {
    const int k = categories[i];
    if (k < 0 || k >= num_categories) {
      throw std::invalid_argument("FitOriginRegressor: category " + std::to_string(k) +
                                  " out of range");
    }
    if (features[i].size() != width || !features[i].allFinite() || !offsets[i].allFinite()) {
      throw std::invalid_argument("FitOriginRegressor: features of different widths or not finite");
    }
    AtA[k].selfadjointView<Eigen::Lower>().rankUpdate(features[i]);
    AtY[k] += features[i] * offsets[i].transpose();
    ++out.clouds[k];
  }
  for (int k = 0; k < num_categories; ++k) {
    if (out.clouds[k] == 0) {
      out.weights.push_back(Eigen::MatrixXd::Zero(width, 3));
      continue;
    }
    Eigen::MatrixXd A = AtA[k].selfadjointView<Eigen::Lower>();
    A.diagonal().array() += lambda * out.clouds[k];
    out.weights.push_back(A.ldlt().solve(AtY[k]));
  }
  return out;
}

}  // namespace ncslam::trfe
