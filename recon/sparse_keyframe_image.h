// A keyframe's images as the reconstruction holds them between rounds (recon.held_images of
// them): only the pixels with a depth, the target's. A keyframe image is cropped to the target's
// bounding box, which a spacecraft with wings fills to 13-30% (the demo sequence), so the dense
// form holds mostly empty pixels. Each kept pixel costs 17 bytes (its position, depth, colour and
// normal) against 13 bytes for every pixel of the box in KeyframeImage.
//
// A round unpacks one image at a time where it needs the image's 2-D layout (projection in
// TSDF fusion, the depth's neighbours for normals), so only one dense image exists at a time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ncslam/recon/keyframe_image.h"

namespace ncslam::recon {

class SparseKeyframeImage {
 public:
  // Keeps the pixels of `image` with a depth > 0. Throws std::invalid_argument for an invalid
  // image (ValidateKeyframeImage).
  explicit SparseKeyframeImage(const KeyframeImage& image);

  int frame() const { return frame_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& K() const { return K_; }
  int CountValid() const { return static_cast<int>(pixels_.size()); }

  // The dense image: every kept pixel as it was given; the others have depth 0, colour 0 and
  // (when the image has normals) a zero normal, which is what their values mean to every reader
  // (no measurement).
  KeyframeImage Unpack() const;
  // Bytes held.
  size_t MemoryBytes() const;

 private:
  int frame_ = -1;
  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  std::vector<std::uint32_t> pixels_;  // row-major positions of the kept pixels, ascending
  std::vector<float> depth_;           // one per kept pixel
  std::vector<PackedColour> rgb_;
  std::vector<PackedNormal> normals_;  // empty when the image has none
};

}  // namespace ncslam::recon
