// A keyframe's images as the reconstruction keeps them: the target's depth and colour, already
// masked, possibly subsampled, with the matching intrinsics. Plain arrays, so that recon/ needs
// no image library (pipeline/ converts the tracker's frames, recon_input.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ncslam::recon {

// Colours and normals are kept packed (a long run holds recon.held_images keyframes of them):
// RGB 8 bits per channel, which is what the sensor gave, and unit normals as 16-bit fixed point
// (1/32767, far below the normals' own noise). 13 bytes per pixel instead of 28.
using PackedColour = Eigen::Matrix<std::uint8_t, 3, 1>;  // RGB, 0-255
using PackedNormal = Eigen::Matrix<std::int16_t, 3, 1>;  // n * 32767

struct KeyframeImage {
  int frame = -1;  // frame index in the sequence (the keyframe graph's PoseKey(frame))
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // of these (subsampled) pixels
  std::vector<float> depth;       // metres along z, row-major; 0: none or not target
  std::vector<PackedColour> rgb;  // row-major (PackColour)
  // Unit surface normals (camera frame, towards the camera; zero: none), row-major, or empty:
  // then they are taken from the depth's central differences (tsdf_fusion.h, DepthNormals),
  // which needs dense depth (a lidar's rows or stereo holes leave few pixels with four
  // neighbours: give the normals then).
  std::vector<PackedNormal> normals;  // (PackNormal)

  bool InBounds(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  float Depth(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
  // RGB in [0, 1].
  Eigen::Vector3f Colour(int u, int v) const {
    return rgb[static_cast<size_t>(v) * width + u].cast<float>() * (1.0f / 255.0f);
  }
  // The normal of pixel i (row-major), unit length up to 1e-4; zero: none.
  Eigen::Vector3f Normal(size_t i) const { return normals[i].cast<float>() * (1.0f / 32767.0f); }
  // RGB in [0, 1] (clamped) to 8 bits, rounded; a unit normal (components clamped to [-1, 1]).
  static PackedColour PackColour(const Eigen::Vector3f& rgb01);
  static PackedNormal PackNormal(const Eigen::Vector3f& n);
  // z K^-1 [u v 1]^T.
  Eigen::Vector3d BackProject(double u, double v, double z) const {
    return {z * (u - K(0, 2)) / K(0, 0), z * (v - K(1, 2)) / K(1, 1), z};
  }
  // Number of pixels with a depth.
  int CountValid() const;
  // Bytes held by the images.
  size_t MemoryBytes() const {
    return depth.size() * sizeof(float) + rgb.size() * sizeof(PackedColour) +
           normals.size() * sizeof(PackedNormal);
  }
};

// Throws std::invalid_argument naming the keyframe when sizes disagree, the intrinsics are not
// a pinhole with positive focal lengths, or a depth is negative or not finite.
void ValidateKeyframeImage(const KeyframeImage& image);

}  // namespace ncslam::recon
