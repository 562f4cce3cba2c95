// A keyframe's images as the reconstruction keeps them: the target's depth and colour, already
// masked, possibly subsampled, with the matching intrinsics. Plain arrays, so that recon/ needs
// no image library (pipeline/ converts the tracker's frames, recon_input.h).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ncslam::recon {

struct KeyframeImage {
  int frame = -1;  // frame index in the sequence (the keyframe graph's PoseKey(frame))
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // of these (subsampled) pixels
  std::vector<float> depth;          // metres along z, row-major; 0: none or not target
  std::vector<Eigen::Vector3f> rgb;  // RGB in [0, 1], row-major
  // Unit surface normals (camera frame, towards the camera; zero: none), row-major, or empty:
  // then they are taken from the depth's central differences (tsdf_fusion.h, DepthNormals),
  // which needs dense depth (a lidar's rows or stereo holes leave few pixels with four
  // neighbours: give the normals then).
  std::vector<Eigen::Vector3f> normals;

  bool InBounds(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  float Depth(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
  const Eigen::Vector3f& Colour(int u, int v) const {
    return rgb[static_cast<size_t>(v) * width + u];
  }
  // z K^-1 [u v 1]^T.
  Eigen::Vector3d BackProject(double u, double v, double z) const {
    return {z * (u - K(0, 2)) / K(0, 0), z * (v - K(1, 2)) / K(1, 1), z};
  }
  // Number of pixels with a depth.
  int CountValid() const;
  // Bytes held by the images.
  size_t MemoryBytes() const {
    return depth.size() * sizeof(float) + (rgb.size() + normals.size()) * sizeof(Eigen::Vector3f);
  }
};

// Throws std::invalid_argument naming the keyframe when sizes disagree, the intrinsics are not
// a pinhole with positive focal lengths, or a depth is negative or not finite.
void ValidateKeyframeImage(const KeyframeImage& image);

}  // namespace ncslam::recon
