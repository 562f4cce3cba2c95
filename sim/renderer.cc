#include "ncslam/sim/renderer.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "ncslam/sim/embree_scene.h"
#include "ncslam/sim/shading.h"
#include "ncslam/sim/star_field.h"

namespace ncslam::sim {
namespace {

// The 2x2 supersampling pattern, in pixels from the pixel centre.
constexpr double kSubpixelOffsets[4][2] = {
    {-0.25, -0.25}, {0.25, -0.25}, {-0.25, 0.25}, {0.25, 0.25}};
// Shadow rays start this far off the surface, as a fraction of (model size + hit distance), so
// that Embree's single-precision test does not hit the triangle the ray starts on.
constexpr double kShadowOffsetFraction = 1e-4;
// Rays outside the projected bounding box of the model are not traced (most of a frame is
// empty space); the box is only projected when it lies entirely this far in front of the camera.
constexpr double kMinCullingDepth = 1e-6;  // metres
constexpr double kCullingMarginPx = 1.0;

// Pixels [u_begin, u_end) x [v_begin, v_end): where the target can appear.
struct PixelRect {
  int u_begin = 0, u_end = 0, v_begin = 0, v_end = 0;
};

// What one Render() call shares between its rows, in the object frame (the BVH's frame).
struct FrameContext {
  const RenderSettings* settings = nullptr;
  PixelRect target_rect;
  Eigen::Matrix3d K_inv;
  Eigen::Matrix3d R_obj_cam;
  Eigen::Vector3d p_obj_cam;  // camera centre
  LightRig lights;
};

void ValidateSettings(const PinholeCamera& camera, const RenderSettings& settings) {
  if (camera.width <= 0 || camera.height <= 0) {
    throw std::invalid_argument("Render: camera width and height must be positive");
  }
  if (!camera.K.allFinite() || !(camera.K(0, 0) > 0.0) || !(camera.K(1, 1) > 0.0)) {
    throw std::invalid_argument("Render: camera K needs finite entries and fx, fy > 0");
  }
  if (settings.samples_per_pixel != 1 && settings.samples_per_pixel != 4) {
    throw std::invalid_argument("Render: samples_per_pixel must be 1 or 4, got " +
                                std::to_string(settings.samples_per_pixel));
  }
  if (settings.num_threads < 0) {
    throw std::invalid_argument("Render: num_threads must be >= 0 (0: all hardware threads)");
  }
  if (!(settings.sun_direction_cam.norm() > 0.0) || !(settings.earth_direction_cam.norm() > 0.0)) {
    throw std::invalid_argument("Render: sun and Earth directions must be non-zero");
  }
}

}  // namespace

PinholeCamera PinholeCamera::FromFov(int width, int height, double horizontal_fov_rad) {
  if (width <= 0 || height <= 0 || !(horizontal_fov_rad > 0.0 && horizontal_fov_rad < M_PI)) {
    throw std::invalid_argument("PinholeCamera::FromFov: need width, height > 0 and 0 < fov < pi");
  }
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  const double f = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  camera.K << f, 0.0, 0.5 * (width - 1), 0.0, f, 0.5 * (height - 1), 0.0, 0.0, 1.0;
  return camera;
}

struct Renderer::Impl {
  SpacecraftModel model;
  double shadow_offset_scale = 1.0;                   // metres: the model's bounding-box diagonal
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();  // the model's bounding box, object frame
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  std::unique_ptr<EmbreeScene> scene;  // object frame

  Eigen::Vector3d Shade(const FrameContext& context, const RayHit& hit,
                        const Eigen::Vector3d& direction) const;
  void RenderPixel(const FrameContext& context, int u, int v, RenderedFrame* frame,
                   std::uint8_t* covered) const;
  void RenderRow(const FrameContext& context, int v, RenderedFrame* frame,
                 std::uint8_t* covered) const;
  PixelRect TargetRect(const PinholeCamera& camera, const SE3& T_cam_obj) const;
};

Eigen::Vector3d Renderer::Impl::Shade(const FrameContext& context, const RayHit& hit,
                                      const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d p_obj = context.p_obj_cam + hit.t * direction;
  const Eigen::Vector3d view_obj = -direction.normalized();
  // Meshes are not all closed or consistently oriented: shade the side that is seen.
  const Eigen::Vector3d n_obj = hit.normal.dot(view_obj) >= 0.0 ? hit.normal : -hit.normal;
  const Material& material = model.materials[model.triangle_material[hit.triangle]];
  SurfaceSample sample = SampleMaterial(material, p_obj, n_obj);
  if (material.kind == SurfaceKind::kPlain && model.mesh.HasColors()) {
    const auto corners = model.mesh.triangles.row(hit.triangle);
    const double w[3] = {1.0 - hit.barycentric_u - hit.barycentric_v, hit.barycentric_u,
                         hit.barycentric_v};
    sample.albedo.setZero();
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) {
        sample.albedo[c] += w[k] * Srgb8ToLinear(model.mesh.colors(corners[k], c));
      }
    }
  }
  bool sun_visible = false;
  if (n_obj.dot(context.lights.sun_direction) > 0.0) {
    const double offset = kShadowOffsetFraction * (shadow_offset_scale + hit.t * direction.norm());
    sun_visible = !scene->Occluded(p_obj + offset * n_obj, context.lights.sun_direction);
  }
  return ShadeBlinnPhong(sample, n_obj, view_obj, context.lights, sun_visible);
}

void Renderer::Impl::RenderPixel(const FrameContext& context, int u, int v, RenderedFrame* frame,
                                 std::uint8_t* covered) const {
  const std::size_t i = static_cast<std::size_t>(v) * frame->width + u;
  const int samples = context.settings->samples_per_pixel;
  // Rays are cast in the object frame, where the BVH was built once.
  const Eigen::Vector3d d_cam = context.K_inv * Eigen::Vector3d(u, v, 1.0);
  const Eigen::Vector3d d_obj = context.R_obj_cam * d_cam;
  RayHit hit;
  const bool centre_hit = scene->Intersect(context.p_obj_cam, d_obj, &hit);
  bool any_hit = centre_hit;
  Eigen::Vector3d radiance = Eigen::Vector3d::Zero();
  if (centre_hit) {
    frame->depth[i] = static_cast<float>(hit.t * d_cam.z());
    frame->mask[i] = 255;
    frame->incidence_cos[i] = static_cast<float>(std::abs(hit.normal.dot(d_obj)) / d_obj.norm());
    if (samples == 1) radiance = Shade(context, hit, d_obj);
  } else {
    frame->depth[i] = 0.0f;
    frame->mask[i] = 0;
    frame->incidence_cos[i] = 0.0f;
  }
  if (samples == 4) {
    for (const auto& offset : kSubpixelOffsets) {
      const Eigen::Vector3d d_sample_obj =
          context.R_obj_cam * (context.K_inv * Eigen::Vector3d(u + offset[0], v + offset[1], 1.0));
      RayHit sample_hit;
      if (!scene->Intersect(context.p_obj_cam, d_sample_obj, &sample_hit)) continue;
      radiance += 0.25 * Shade(context, sample_hit, d_sample_obj);
      any_hit = true;
    }
  }
  if (covered != nullptr) covered[i] = any_hit ? 1 : 0;
  // The sensor integrates over the pixel, then saturates.
  for (int c = 0; c < 3; ++c) {
    frame->rgb[3 * i + c] = any_hit ? LinearToSrgb8(context.settings->exposure * radiance[c]) : 0;
  }
}

void Renderer::Impl::RenderRow(const FrameContext& context, int v, RenderedFrame* frame,
                               std::uint8_t* covered) const {
  const int width = frame->width;
  const PixelRect& rect = context.target_rect;
  const bool row_inside = v >= rect.v_begin && v < rect.v_end;
  const int u_begin = row_inside ? rect.u_begin : width;
  const int u_end = row_inside ? rect.u_end : width;
  // Outside the target's rectangle every ray misses: write the background without tracing.
  auto clear = [&](int begin, int end) {
    const std::size_t a = static_cast<std::size_t>(v) * width + begin;
    const std::size_t b = static_cast<std::size_t>(v) * width + end;
    std::fill(frame->depth.begin() + a, frame->depth.begin() + b, 0.0f);
    std::fill(frame->mask.begin() + a, frame->mask.begin() + b, 0);
    std::fill(frame->incidence_cos.begin() + a, frame->incidence_cos.begin() + b, 0.0f);
    std::fill(frame->rgb.begin() + 3 * a, frame->rgb.begin() + 3 * b, 0);
    if (covered != nullptr) std::fill(covered + a, covered + b, 0);
  };
  clear(0, u_begin);
  for (int u = u_begin; u < u_end; ++u) RenderPixel(context, u, v, frame, covered);
  clear(u_end, width);
}

PixelRect Renderer::Impl::TargetRect(const PinholeCamera& camera, const SE3& T_cam_obj) const {
  const PixelRect whole{0, camera.width, 0, camera.height};
  const PixelRect none{0, 0, 0, 0};
  if (model.mesh.NumTriangles() == 0) return none;
  double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p_obj((corner & 1) ? box_max.x() : box_min.x(),
                                (corner & 2) ? box_max.y() : box_min.y(),
                                (corner & 4) ? box_max.z() : box_min.z());
    const Eigen::Vector3d p_cam = T_cam_obj * p_obj;
    // A box reaching behind the camera projects to no bounded rectangle: trace everything.
    if (!(p_cam.z() > kMinCullingDepth)) return whole;
    const Eigen::Vector3d uvw = camera.K * p_cam;
    u_min = std::min(u_min, uvw.x() / uvw.z());
    u_max = std::max(u_max, uvw.x() / uvw.z());
    v_min = std::min(v_min, uvw.y() / uvw.z());
    v_max = std::max(v_max, uvw.y() / uvw.z());
  }
  // The image of a box in front of the camera is the hull of its projected corners; a margin
  // of kCullingMarginPx covers the subsample offsets and rounding.
  auto clamp = [](double x, int hi) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(hi)));
  };
  PixelRect rect;
  rect.u_begin = clamp(std::floor(u_min - kCullingMarginPx), camera.width);
  rect.u_end = clamp(std::ceil(u_max + kCullingMarginPx) + 1.0, camera.width);
  rect.v_begin = clamp(std::floor(v_min - kCullingMarginPx), camera.height);
  rect.v_end = clamp(std::ceil(v_max + kCullingMarginPx) + 1.0, camera.height);
  if (rect.u_begin >= rect.u_end || rect.v_begin >= rect.v_end) return none;
  return rect;
}

Renderer::Renderer(const SpacecraftModel& model) : impl_(std::make_unique<Impl>()) {
  model.Validate();
  impl_->model = model;
  const io::Mesh& mesh = impl_->model.mesh;
  impl_->shadow_offset_scale = std::max(io::BoundingBoxDiagonal(mesh), 1e-3);
  if (mesh.NumVertices() > 0) {
    impl_->box_min = mesh.vertices.colwise().minCoeff().transpose();
    impl_->box_max = mesh.vertices.colwise().maxCoeff().transpose();
  }
  impl_->scene = std::make_unique<EmbreeScene>(mesh);
}

Renderer::~Renderer() = default;

RenderedFrame Renderer::Render(const PinholeCamera& camera, const SE3& T_cam_obj,
                               const RenderSettings& settings) const {
  RenderedFrame frame;
  Render(camera, T_cam_obj, settings, &frame);
  return frame;
}

void Renderer::Render(const PinholeCamera& camera, const SE3& T_cam_obj,
                      const RenderSettings& settings, RenderedFrame* frame) const {
  if (frame == nullptr) throw std::invalid_argument("Render: frame is null");
  ValidateSettings(camera, settings);
  const std::size_t num_pixels = static_cast<std::size_t>(camera.width) * camera.height;
  // Every pixel is written below, so buffers of a reused frame are not cleared first.
  frame->width = camera.width;
  frame->height = camera.height;
  frame->K = camera.K;
  frame->rgb.resize(3 * num_pixels);
  frame->depth.resize(num_pixels);
  frame->mask.resize(num_pixels);
  frame->incidence_cos.resize(num_pixels);
  // With supersampling a pixel whose centre ray misses may still show the target; stars must
  // not land there either.
  std::vector<std::uint8_t> covered(settings.samples_per_pixel > 1 ? num_pixels : 0);
  std::uint8_t* covered_data = covered.empty() ? nullptr : covered.data();

  const SE3 T_obj_cam = T_cam_obj.Inverse();
  FrameContext context;
  context.settings = &settings;
  context.K_inv = camera.K.inverse();
  context.R_obj_cam = T_obj_cam.RotationMatrix();
  context.p_obj_cam = T_obj_cam.translation();
  context.target_rect = impl_->TargetRect(camera, T_cam_obj);
  context.lights.sun_direction = context.R_obj_cam * settings.sun_direction_cam.normalized();
  context.lights.sun_irradiance = settings.sun_irradiance;
  context.lights.earth_direction = context.R_obj_cam * settings.earth_direction_cam.normalized();
  context.lights.earthshine = settings.earthshine;
  context.lights.ambient = settings.ambient;

  // Every pixel is a pure function of its coordinates, so handing rows out dynamically keeps the
  // image identical for any number of threads.
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int num_threads = settings.num_threads > 0 ? settings.num_threads : hardware;
  std::atomic<int> next_row{0};
  std::vector<std::exception_ptr> errors(num_threads);
  auto worker = [&](int k) {
    // Embree's recommended floating-point mode, set the same way in every worker.
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    try {
      for (int v = next_row++; v < camera.height; v = next_row++) {
        impl_->RenderRow(context, v, frame, covered_data);
      }
    } catch (...) {
      errors[k] = std::current_exception();
      next_row = camera.height;
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(num_threads);
  for (int k = 0; k < num_threads; ++k) threads.emplace_back(worker, k);
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }

  if (settings.star_field) {
    AddStarField(settings.star_seed, settings.star_density, camera.width, camera.height,
                 covered.empty() ? frame->mask : covered, &frame->rgb);
  }
}

}  // namespace ncslam::sim
