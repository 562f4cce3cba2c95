// Edge-preserving depth denoising (paper III-A, docs/ARCHITECTURE.md 1.1 "depth denoising"): a
// bilateral filter over the valid pixels only,
//
//   z'(p) = sum_q w_s(p, q) w_r(p, q) z(q) / sum_q w_s(p, q) w_r(p, q),
//   w_s = exp(-|p - q|^2 / (2 sigma_space^2)),  w_r = exp(-(z(p) - z(q))^2 / (2 sigma_r^2)),
//
// summing over the valid q (z(q) > 0) of the (2 radius + 1)^2 window whose depth is within
// max_sigmas * sigma_r of z(p). Invalid pixels stay invalid (no hole filling).
//
// The range sigma follows the frame's own noise: sigma_r = noise_sigmas * sigma_n(z), with
// sigma_n estimated per depth band (noise_bands quartiles of the depth, interpolated between
// them; one value for the frame when the bands have too few samples) robustly from horizontal
// second differences d = z(u-1) - 2 z(u) + z(u+1) of the
// valid pixels (var d = 6 sigma_n^2 for independent noise; sigma_n = 1.4826 median|d| /
// sqrt(6), which edges and curvature barely move), floored at min_sigma_depth. Depth noise
// differs by sensor (stereo: grows with z^2; lidar: constant) and a fixed sigma fits none of
// them; with estimation off, or too few samples, sigma_r = sigma_depth +
// sigma_depth_per_metre * z(p).
//
// Why not cv::bilateralFilter: it weighs invalid (zero) neighbours like any other value and
// quantises its range kernel over the whole image's value range. Here zeros never enter a sum,
// and surfaces more than max_sigmas * sigma_r apart are never mixed.
#pragma once

#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

namespace ncslam {

struct DepthDenoiseConfig {
  bool enabled = true;
  int radius = 3;                  // pixels: the window is (2 radius + 1)^2
  double sigma_space = 2.0;        // pixels, spatial Gaussian
  double max_sigmas = 3.0;         // neighbours beyond this many sigma_r are left out
  bool estimate_noise = true;      // sigma_r from the frame's own noise (see above)
  double noise_sigmas = 2.5;       // sigma_r = this * estimated noise sigma_n
  double min_sigma_depth = 0.002;  // metres, floor of sigma_r (quantised, noiseless depth)
  int min_noise_samples = 200;     // fewer second differences: the fixed model is used
  int noise_bands = 4;  // sigma_n per depth quartile (each with min_noise_samples), interpolated
  double sigma_depth = 0.02;             // fixed model: metres at z = 0
  double sigma_depth_per_metre = 0.005;  // fixed model: added per metre of depth
};

// The depth noise sigma_n (metres) estimated from second differences along rows (every
// `row_step`-th row), over the triples whose middle pixel is at least min_depth away, or
// nothing when fewer than min_samples such triples exist.
std::optional<double> EstimateDepthNoise(const cv::Mat& depth, int min_samples, int row_step = 2,
                                         float min_depth = 0.0f);

struct NoiseBand {
  double depth = 0.0;  // metres, the band's median depth
  double sigma = 0.0;  // metres, sigma_n of the band's triples
};
// sigma_n per depth band: the valid triples sorted by their mean depth and split into `bands`
// bands of equal count, each estimated as EstimateDepthNoise does; empty when fewer than
// min_samples triples exist.
std::vector<NoiseBand> EstimateDepthNoiseBands(const cv::Mat& depth, int min_samples, int bands,
                                               int row_step = 2);
// sigma_n at depth z, linear between the bands' depths and constant beyond them (0: no band).
double NoiseAt(const std::vector<NoiseBand>& bands, double z);

// depth: CV_32FC1 metres, 0 = invalid. Returns the filtered depth (same type and size); a
// disabled config returns a copy. `noise_sigma`, when given, receives the estimated sigma_n
// (0 when not estimated: estimation off or too few samples). Throws std::invalid_argument for a
// wrong type or bad config.
cv::Mat DenoiseDepth(const cv::Mat& depth, const DepthDenoiseConfig& config,
                     double* noise_sigma = nullptr);

}  // namespace ncslam
