// Embree ray-casting renderer for synthetic RGB-D frames of one spacecraft model.
//
// A pinhole camera (OpenCV frame: x right, y down, z forward; pixel centres at integer (u, v))
// looks at the model placed at T_cam_obj. Shading: the sun as a directional light with
// Blinn-Phong specular highlights (they saturate on reflective parts), hard shadows, Earth-shine
// as a dim directional fill light, a small ambient term; the background is black space with an
// optional star field. Depth is the ideal z-depth in metres; the mask marks target pixels.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

struct PinholeCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  int width = 640;
  int height = 480;
  static PinholeCamera FromFov(int width, int height, double horizontal_fov_rad);
};

struct RenderSettings {
  Eigen::Vector3d sun_direction_cam{0.0, -0.5, -1.0};  // towards the sun, camera frame
  double sun_irradiance = 1.0;
  Eigen::Vector3d earth_direction_cam{0.0, 1.0, 0.0};  // towards the Earth, camera frame
  double earthshine = 0.08;
  double ambient = 0.02;
  double exposure = 1.0;
  bool star_field = true;
  unsigned star_seed = 1;
  // Stars per pixel; fixed in the image (not tied to the camera's attitude), drawn from star_seed.
  double star_density = 5e-4;
  int samples_per_pixel = 1;  // 1 (no anti-aliasing) or 4 (2x2 supersampling)
  int num_threads = 0;        // 0: all hardware threads
};

// One rendered frame, row-major, (u, v) = (column, row).
struct RenderedFrame {
  int width = 0;
  int height = 0;
  // The intrinsics it was rendered with (the lidar model needs each pixel's ray).
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<std::uint8_t> rgb;     // width*height*3, sRGB 8-bit, R G B order
  std::vector<float> depth;          // width*height, z in metres, 0 = no return
  std::vector<std::uint8_t> mask;    // width*height, 255 = target
  std::vector<float> incidence_cos;  // width*height, |n . view ray| at the hit, 0 = no hit
};

class Renderer {
 public:
  // Builds the ray-tracing scene once (throws std::runtime_error if Embree fails).
  explicit Renderer(const SpacecraftModel& model);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderedFrame Render(const PinholeCamera& camera, const SE3& T_cam_obj,
                       const RenderSettings& settings) const;
  // The same into an existing frame, reusing its buffers (no allocation when the size is
  // unchanged: the sequence writer renders every frame of a sequence into one).
  void Render(const PinholeCamera& camera, const SE3& T_cam_obj, const RenderSettings& settings,
              RenderedFrame* frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ncslam::sim
