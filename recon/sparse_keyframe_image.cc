#include "ncslam/recon/sparse_keyframe_image.h"

namespace ncslam::recon {

SparseKeyframeImage::SparseKeyframeImage(const KeyframeImage& image)
    : frame_(image.frame), width_(image.width), height_(image.height), K_(image.K) {
  ValidateKeyframeImage(image);
  const size_t kept = static_cast<size_t>(image.CountValid());
  pixels_.reserve(kept);
  depth_.reserve(kept);
  rgb_.reserve(kept);
  if (!image.normals.empty()) normals_.reserve(kept);
  for (size_t i = 0; i < image.depth.size(); ++i) {
    if (!(image.depth[i] > 0.0f)) continue;
    pixels_.push_back(static_cast<std::uint32_t>(i));
    depth_.push_back(image.depth[i]);
    rgb_.push_back(image.rgb[i]);
    if (!image.normals.empty()) normals_.push_back(image.normals[i]);
  }
}

KeyframeImage SparseKeyframeImage::Unpack() const {
  KeyframeImage image;
  image.frame = frame_;
  image.width = width_;
  image.height = height_;
  image.K = K_;
  const size_t n = static_cast<size_t>(width_) * height_;
  image.depth.assign(n, 0.0f);
  image.rgb.assign(n, PackedColour::Zero());
  if (!normals_.empty()) image.normals.assign(n, PackedNormal::Zero());
  for (size_t k = 0; k < pixels_.size(); ++k) {
    image.depth[pixels_[k]] = depth_[k];
    image.rgb[pixels_[k]] = rgb_[k];
    if (!normals_.empty()) image.normals[pixels_[k]] = normals_[k];
  }
  return image;
}

size_t SparseKeyframeImage::MemoryBytes() const {
  return pixels_.capacity() * sizeof(std::uint32_t) + depth_.capacity() * sizeof(float) +
         rgb_.capacity() * sizeof(PackedColour) + normals_.capacity() * sizeof(PackedNormal);
}

}  // namespace ncslam::recon
