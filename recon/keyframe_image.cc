#include "ncslam/recon/keyframe_image.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ncslam::recon {

PackedColour KeyframeImage::PackColour(const Eigen::Vector3f& rgb01) {
  const Eigen::Vector3f c = (255.0f * rgb01.cwiseMax(0.0f).cwiseMin(1.0f)).array().round();
  return c.cast<std::uint8_t>();
}

PackedNormal KeyframeImage::PackNormal(const Eigen::Vector3f& n) {
  const Eigen::Vector3f c = (32767.0f * n.cwiseMax(-1.0f).cwiseMin(1.0f)).array().round();
  return c.cast<std::int16_t>();
}

int KeyframeImage::CountValid() const {
  int n = 0;
  for (float d : depth) n += d > 0.0f ? 1 : 0;
  return n;
}

void ValidateKeyframeImage(const KeyframeImage& image) {
  const std::string what = "keyframe " + std::to_string(image.frame) + ": ";
  const size_t pixels = static_cast<size_t>(std::max(image.width, 0)) * std::max(image.height, 0);
  if (image.width <= 0 || image.height <= 0 || image.depth.size() != pixels ||
      image.rgb.size() != pixels) {
    throw std::invalid_argument(what + "image is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " but holds " +
                                std::to_string(image.depth.size()) + " depths and " +
                                std::to_string(image.rgb.size()) + " colours");
  }
  if (!image.normals.empty() && image.normals.size() != pixels) {
    throw std::invalid_argument(what + "holds " + std::to_string(image.normals.size()) +
                                " normals for " + std::to_string(pixels) + " pixels");
  }
  if (!image.K.allFinite() || !(image.K(0, 0) > 0.0) || !(image.K(1, 1) > 0.0)) {
    throw std::invalid_argument(what + "intrinsics need positive, finite focal lengths");
  }
  for (float d : image.depth) {
    if (!std::isfinite(d) || d < 0.0f) {
      throw std::invalid_argument(what + "depth " + std::to_string(d) +
                                  " is negative or not finite");
    }
  }
}

}  // namespace ncslam::recon
