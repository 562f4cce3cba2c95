#include "ncslam/sim/star_field.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "ncslam/sim/shading.h"

namespace ncslam::sim {
namespace {

// Linear brightness b = kFaintest + (1 - kFaintest) x^kSteepness with x uniform: mostly faint
// stars, a few bright ones (a rough stand-in for the magnitude distribution).
constexpr double kFaintest = 0.01;
constexpr double kSteepness = 4.0;
// A slight tint per star (blue-white to yellow-white), as a fraction of the brightness.
constexpr double kMaxTint = 0.15;

}  // namespace

void AddStarField(unsigned seed, double density, int width, int height,
                  const std::vector<std::uint8_t>& covered, std::vector<std::uint8_t>* rgb) {
  const std::size_t num_pixels = static_cast<std::size_t>(width) * height;
  if (!(density >= 0.0 && density <= 1.0)) {
    throw std::invalid_argument("star field: density must be in [0, 1] stars per pixel");
  }
  if (covered.size() != num_pixels || rgb == nullptr || rgb->size() != 3 * num_pixels) {
    throw std::invalid_argument("star field: image buffers do not match the image size");
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> column(0, width - 1);
  std::uniform_int_distribution<int> row(0, height - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const long num_stars = std::lround(density * static_cast<double>(num_pixels));
  for (long k = 0; k < num_stars; ++k) {
    const int u = column(rng);
    const int v = row(rng);
    const double brightness = kFaintest + (1.0 - kFaintest) * std::pow(unit(rng), kSteepness);
    const double tint = kMaxTint * (2.0 * unit(rng) - 1.0);  // > 0: warmer
    const std::size_t i = static_cast<std::size_t>(v) * width + u;
    if (covered[i] != 0) continue;
    const double linear[3] = {brightness * (1.0 + tint), brightness, brightness * (1.0 - tint)};
    for (int c = 0; c < 3; ++c) {
      std::uint8_t& value = (*rgb)[3 * i + c];
      value = std::max(value, LinearToSrgb8(linear[c]));
    }
  }
}

}  // namespace ncslam::sim
