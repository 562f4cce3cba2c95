// The tracker's view of a TRFE-Net training cloud (trfe_dataset.h, step 5): a merged keyframe
// cloud is not a set of clean area-uniform surface samples but depth pixels of a few keyframes,
// back-projected and merged (MergeKeyframeClouds). SenseSamples turns the chosen samples into
// such a cloud, in the body frame, from the cloud's simulated viewpoints:
//
//   - density: a sample is kept with probability proportional to the pixels that fall on it,
//     the sum over the viewpoints it faces of cos(incidence) / distance^2 (near, face-on parts
//     and parts seen by several keyframes are denser); the rows dropped repeat kept ones, as
//     overlapping keyframes repeat surface points;
//   - lidar rows (a share of the clouds): only bands across the main view direction are kept
//     (scan lines), period and duty drawn per cloud;
//   - range noise along the ray to the nearest viewpoint, sigma growing with the squared
//     distance (stereo), drawn per cloud; normals turned by noise drawn per cloud (normals
//     estimated from noisy depth);
//   - outliers: a share of the rows moved along their ray (mixed pixels at depth edges).
//
// This is a model of the sensors in the sample domain (cheap enough for every training cloud),
// not a rendering through sim/depth_sensor.h; its parameters are fractions of the model radius.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "ncslam/sim/trfe_shape.h"

namespace ncslam::sim {

struct TrfeSensorOptions {
  bool enabled = true;
  double probability = 0.75;           // share of the (augmented) clouds made tracker-like
  bool density = true;                 // pixel-density resampling
  double lidar_probability = 0.25;     // share of those seen as lidar rows
  double max_range_noise = 0.03;       // sigma at the nearest viewpoint, radii, U[0, max]
  double max_normal_noise_deg = 12.0;  // normals' tangential sigma, U[0, max] degrees
  double max_outliers = 0.03;          // share of rows moved along the ray, U[0, max]
  double outlier_range = 0.3;          // ... by up to this many radii

  // Throws std::invalid_argument naming the first bad value.
  void Validate() const;
};

// Degrades `samples` (body frame, metres) as seen from `viewpoints` (body frame, metres; none:
// nothing is done). radius: the model radius, metres.
void SenseSamples(const std::vector<Eigen::Vector3d>& viewpoints, const TrfeSensorOptions& options,
                  double radius, std::mt19937_64& rng, TrfeSamples* samples);

}  // namespace ncslam::sim
