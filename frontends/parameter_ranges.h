// The accepted range of every numeric tracker parameter (docs/CONFIG.md). Values outside would
// not fail at once but later and far away: a denoising radius of 1e5 pixels allocates gigabytes
// and crashes inside OpenCV, 2e9 features fail in std::vector::reserve, 0 RANSAC inliers accept
// anything. ValidateTrackerConfig checks every parameter against its range first, so a bad
// value is an error naming the parameter, its range and the value given.
#pragma once

#include <string>

#include "ncslam/frontends/tracker_config.h"

namespace ncslam {

struct ParameterRange {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  // min itself excluded
  bool max_open = false;
  bool Contains(double value) const;  // false for NaN
  std::string ToString() const;       // "[1, 15]", "(0, 1)", ...
};

// The range of a numeric parameter by its dotted name, or nullptr for a non-numeric one.
const ParameterRange* FindParameterRange(const std::string& name);

// Throws std::invalid_argument "config: NAME must be in RANGE (got VALUE)" for the first numeric
// parameter outside its range, and std::logic_error for a numeric parameter without a range
// (a new parameter must be given one).
void CheckParameterRanges(const TrackerConfig& config);

}  // namespace ncslam
