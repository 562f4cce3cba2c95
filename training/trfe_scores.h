// The scores of the TRFE table (Torch-free, for printing): per category and over all clouds.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace ncslam::trfe {

struct TrfeScore {
  int count = 0;
  double mean_error_deg = 0.0;
  double median_error_deg = 0.0;
  double within_10deg = 0.0;  // fraction of clouds with an error under 10 degrees
  double beyond_90deg = 0.0;  // fraction over 90 degrees: an axis came out reversed or swapped
  double mean_line_error_deg = 0.0;  // mean LineRotationError: as if every direction were right
  double accuracy = 0.0;             // classifier (1 for the baseline, which does not classify)
};

// One cloud's result, for a per-cloud listing (`trfe eval --per-cloud`).
struct TrfeCloudScore {
  std::string shape;    // the shape instance the cloud was drawn from
  int category = 0;     // the truth (trfe_categories.h)
  bool correct = true;  // the classifier chose it
  double error_deg = 0.0, line_error_deg = 0.0;
  // The classifier's probability of its choice and the direction confidence (TrfePrediction);
  // -1 for the baseline, which has neither.
  double confidence = -1.0, direction_confidence = -1.0;
  // Per body axis X, Y, Z: 1 reversed, 0 right, -1 not defined by the true category
  // (trfe::ReversedAxes).
  std::array<int, 3> reversed = {-1, -1, -1};
};

struct TrfeScores {
  std::array<TrfeScore, 4> per_category;  // kNumCategories
  TrfeScore all;
  std::vector<TrfeCloudScore> per_cloud;  // in the clouds' order
  double milliseconds_per_cloud = 0.0;
};

}  // namespace ncslam::trfe
