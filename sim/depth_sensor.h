// Depth sensor models applied to the renderer's ideal depth.
//
//   ideal   the rendered z-depth, unchanged
//   stereo  close range (< 10 m): z noise sigma = z^2 * sigma_disparity / (f * baseline), holes
//           where the surface is seen at a grazing angle and where the image has too little
//           texture for stereo matching (local intensity variation below a threshold)
//   lidar   long range: range noise sigma_range along the ray, returns on a sparser scan
//           pattern (every `lidar_row_step`-th row) and random dropouts
//   auto    per frame: stereo when the target's median depth is below `auto_switch_range`,
//           lidar beyond (as the PEU-track sequences switch sensors by range)
#pragma once

#include <string>
#include <vector>

#include "ncslam/sim/renderer.h"

namespace ncslam::sim {

enum class SensorKind { kIdeal, kStereo, kLidar, kAuto };

// "ideal", "stereo", "lidar", "auto"; throws std::invalid_argument naming the valid values.
SensorKind ParseSensorKind(const std::string& name);
std::string SensorKindName(SensorKind kind);

struct DepthSensorParams {
  double stereo_baseline = 0.3;          // metres
  double stereo_sigma_disparity = 0.15;  // pixels
  double stereo_max_range = 12.0;        // metres; no returns beyond
  double grazing_cos = 0.17;             // holes where |n . ray| < this (~80 degrees)
  double texture_threshold = 2.0;        // holes where local intensity std (8-bit) < this
  int texture_window = 5;                // pixels, odd
  double lidar_sigma_range = 0.02;       // metres
  int lidar_row_step = 2;                // keep every n-th row
  double lidar_dropout = 0.05;           // fraction of returns lost
  double lidar_max_range = 150.0;        // metres
  double auto_switch_range = 10.0;       // metres
};

// The measured depth (metres, 0 = no return) of a rendered frame. `fx` is the focal length in
// pixels; `seed` makes the noise deterministic. Returns the model actually used (auto resolves
// to stereo or lidar).
SensorKind ApplyDepthSensor(SensorKind kind, const DepthSensorParams& params,
                            const RenderedFrame& frame, double fx, unsigned seed,
                            std::vector<float>* depth_out);

}  // namespace ncslam::sim
