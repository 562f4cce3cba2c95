// A deterministic star field for the black background of rendered frames: sparse single-pixel
// stars of varying brightness, fixed in the image for a given seed (the renderer does not know
// the camera's inertial attitude, so the stars do not move with it).
#pragma once

#include <cstdint>
#include <vector>

namespace ncslam::sim {

// Draws round(density * width * height) stars from `seed` and lights those that fall on
// uncovered pixels (covered[v * width + u] == 0) of the sRGB image `rgb` (width*height*3).
// Star positions do not depend on what is covered, so a target never moves the other stars.
void AddStarField(unsigned seed, double density, int width, int height,
                  const std::vector<std::uint8_t>& covered, std::vector<std::uint8_t>* rgb);

}  // namespace ncslam::sim
