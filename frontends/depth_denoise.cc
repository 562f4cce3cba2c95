#include "ncslam/frontends/depth_denoise.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

// Range weights exp(-t / 2) tabulated over t = (dz / sigma_r)^2 in [0, max_sigmas^2].
constexpr int kRangeLutSize = 1024;
// Normal-consistent scale of the median absolute value, and sqrt(var d / sigma_n^2).
constexpr double kMadToSigma = 1.4826;
constexpr double kSecondDifferenceGain = 2.449489742783178;  // sqrt(6)

void CheckConfig(const DepthDenoiseConfig& config) {
  if (config.radius < 1 || !(config.sigma_space > 0.0) || !(config.max_sigmas > 0.0) ||
      !(config.noise_sigmas > 0.0) || !(config.min_sigma_depth > 0.0) ||
      config.min_noise_samples < 1 || config.noise_bands < 1 || !(config.sigma_depth >= 0.0) ||
      !(config.sigma_depth_per_metre >= 0.0) ||
      !(config.sigma_depth + config.sigma_depth_per_metre > 0.0)) {
    throw std::invalid_argument(
        "DenoiseDepth: need radius >= 1, sigma_space, max_sigmas, noise_sigmas and "
        "min_sigma_depth > 0, min_noise_samples and noise_bands >= 1, sigma_depth and "
        "sigma_depth_per_metre >= 0 "
        "and not both 0");
  }
}

// The horizontal second differences |z(u-1) - 2 z(u) + z(u+1)| of the valid triples on every
// row_step-th row whose middle pixel is at least min_depth away, and each triple's mean depth
// (for the bands: uncorrelated with its second difference, whereas banding by the middle
// depth would give the nearest band the triples whose middle pixel's noise is negative, a
// biased estimate).
struct Triples {
  std::vector<float> mean;
  std::vector<float> diff;
};

Triples CollectTriples(const cv::Mat& depth, int row_step, float min_depth = 0.0f) {
  Triples t;
  for (int v = 0; v < depth.rows; v += row_step) {
    const float* row = depth.ptr<float>(v);
    for (int u = 1; u + 1 < depth.cols; ++u) {
      if (row[u - 1] > 0.0f && row[u] > 0.0f && row[u + 1] > 0.0f && row[u] >= min_depth) {
        t.mean.push_back((row[u - 1] + row[u] + row[u + 1]) / 3.0f);
        t.diff.push_back(std::abs(row[u - 1] - 2.0f * row[u] + row[u + 1]));
      }
    }
  }
  return t;
}

float Median(std::vector<float>& v) {
  auto middle = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

// sigma_n from second differences (reorders `diff`).
double NoiseSigma(std::vector<float>& diff) {
  return kMadToSigma * Median(diff) / kSecondDifferenceGain;
}

std::optional<double> NoiseOf(std::vector<float> diff, int min_samples) {
  if (static_cast<int>(diff.size()) < min_samples || diff.empty()) return std::nullopt;
  return NoiseSigma(diff);
}

std::vector<NoiseBand> BandsOf(const Triples& t, int min_samples, int bands) {
  std::vector<NoiseBand> out;
  if (static_cast<int>(t.diff.size()) < min_samples || t.diff.size() < static_cast<size_t>(bands)) {
    return out;
  }
  // Band edges at the quantiles of the mean depth, then each band's median |d| and median
  // depth: nth_element only (a full sort cost several ms per frame).
  std::vector<float> means = t.mean;
  std::vector<float> edges;  // bands - 1 inner edges, ascending
  for (int b = 1; b < bands; ++b) {
    auto q = means.begin() + (b * means.size()) / bands;
    std::nth_element(means.begin(), q, means.end());
    edges.push_back(*q);
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<float>> d(bands), z(bands);
  for (size_t i = 0; i < t.diff.size(); ++i) {
    const int b =
        static_cast<int>(std::upper_bound(edges.begin(), edges.end(), t.mean[i]) - edges.begin());
    d[b].push_back(t.diff[i]);
    z[b].push_back(t.mean[i]);
  }
  for (int b = 0; b < bands; ++b) {
    if (d[b].empty()) continue;  // ties at an edge
    out.push_back({Median(z[b]), NoiseSigma(d[b])});
  }
  return out;
}

}  // namespace

std::vector<NoiseBand> EstimateDepthNoiseBands(const cv::Mat& depth, int min_samples, int bands,
                                               int row_step) {
  if (depth.type() != CV_32FC1 || row_step < 1 || bands < 1) {
    throw std::invalid_argument(
        "EstimateDepthNoiseBands: depth must be CV_32FC1, row_step and bands >= 1");
  }
  return BandsOf(CollectTriples(depth, row_step), min_samples, bands);
}

double NoiseAt(const std::vector<NoiseBand>& bands, double z) {
  if (bands.empty()) return 0.0;
  if (z <= bands.front().depth) return bands.front().sigma;
  for (size_t i = 1; i < bands.size(); ++i) {
    if (z <= bands[i].depth) {
      const double span = bands[i].depth - bands[i - 1].depth;
      const double t = span > 0.0 ? (z - bands[i - 1].depth) / span : 1.0;
      return bands[i - 1].sigma + t * (bands[i].sigma - bands[i - 1].sigma);
    }
  }
  return bands.back().sigma;
}

std::optional<double> EstimateDepthNoise(const cv::Mat& depth, int min_samples, int row_step,
                                         float min_depth) {
  if (depth.type() != CV_32FC1 || row_step < 1) {
    throw std::invalid_argument("EstimateDepthNoise: depth must be CV_32FC1, row_step >= 1");
  }
  return NoiseOf(std::move(CollectTriples(depth, row_step, min_depth).diff), min_samples);
}

cv::Mat DenoiseDepth(const cv::Mat& depth, const DepthDenoiseConfig& config, double* noise_sigma) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("DenoiseDepth: depth must be CV_32FC1");
  if (noise_sigma != nullptr) *noise_sigma = 0.0;
  if (!config.enabled || depth.empty()) return depth.clone();
  CheckConfig(config);

  // Range sigma: estimated (one value for the frame) or the fixed model (per pixel).
  // Per depth band where there are samples enough (stereo noise grows with z^2: a wing at 3 m
  // and the body at 10 m in one frame differ ninefold), else the frame's one estimate; both
  // from one pass over the image.
  std::optional<double> estimated;
  std::vector<NoiseBand> bands;
  if (config.estimate_noise) {
    const Triples triples = CollectTriples(depth, 2);
    estimated = NoiseOf(triples.diff, config.min_noise_samples);
    if (estimated && config.noise_bands > 1) {
      bands = BandsOf(triples, config.min_noise_samples * config.noise_bands, config.noise_bands);
    }
  }
  if (noise_sigma != nullptr) *noise_sigma = estimated.value_or(0.0);
  const bool use_estimate = estimated.has_value();
  const float estimated_sigma_r = static_cast<float>(
      std::max(config.min_sigma_depth, config.noise_sigmas * estimated.value_or(0.0)));

  const int r = config.radius;
  const int side = 2 * r + 1;
  std::vector<float> spatial(side * side);
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      spatial[(dv + r) * side + (du + r)] = static_cast<float>(
          std::exp(-(du * du + dv * dv) / (2.0 * config.sigma_space * config.sigma_space)));
    }
  }
  const float t_max = static_cast<float>(config.max_sigmas * config.max_sigmas);
  const float lut_scale = (kRangeLutSize - 1) / t_max;
  std::vector<float> range_lut(kRangeLutSize);
  for (int k = 0; k < kRangeLutSize; ++k) range_lut[k] = std::exp(-0.5f * k / lut_scale);

  cv::Mat out(depth.size(), CV_32FC1, cv::Scalar(0.0f));
  const int rows = depth.rows;
  const int cols = depth.cols;
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const float* center_row = depth.ptr<float>(v);
      float* out_row = out.ptr<float>(v);
      const int v0 = std::max(0, v - r), v1 = std::min(rows - 1, v + r);
      for (int u = 0; u < cols; ++u) {
        const float z = center_row[u];
        if (!(z > 0.0f)) continue;
        const float sigma_r =
            !bands.empty() ? static_cast<float>(std::max(config.min_sigma_depth,
                                                         config.noise_sigmas * NoiseAt(bands, z)))
            : use_estimate
                ? estimated_sigma_r
                : static_cast<float>(config.sigma_depth + config.sigma_depth_per_metre * z);
        const float inv_var = 1.0f / (sigma_r * sigma_r);
        const int u0 = std::max(0, u - r), u1 = std::min(cols - 1, u + r);
        float sum_w = 0.0f, sum_wz = 0.0f;
        for (int vv = v0; vv <= v1; ++vv) {
          const float* row = depth.ptr<float>(vv);
          const float* w_row = &spatial[(vv - v + r) * side + (r - u)];
          for (int uu = u0; uu <= u1; ++uu) {
            const float zq = row[uu];
            if (!(zq > 0.0f)) continue;
            const float t = (zq - z) * (zq - z) * inv_var;
            if (t > t_max) continue;
            const float w = w_row[uu] * range_lut[static_cast<int>(t * lut_scale)];
            sum_w += w;
            sum_wz += w * zq;
          }
        }
        out_row[u] = sum_wz / sum_w;  // sum_w >= 1: the centre always counts
      }
    }
  });
  return out;
}

}  // namespace ncslam
