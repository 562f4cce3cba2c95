// Local image texture for the stereo sensor model: the standard deviation of the grey level
// (8-bit units) in a square window around each pixel, the cue that tells whether block matching
// can find a disparity there.
#pragma once

#include <cstdint>
#include <vector>

namespace ncslam::sim {

// `rgb` is width*height*3 (8-bit); grey = 0.299 R + 0.587 G + 0.114 B. The window is
// `window` x `window` pixels (odd, >= 1), clipped at the image border. O(1) per pixel through
// integral images of the grey level and its square.
std::vector<float> LocalIntensityStd(const std::vector<std::uint8_t>& rgb, int width, int height,
                                     int window);

}  // namespace ncslam::sim
