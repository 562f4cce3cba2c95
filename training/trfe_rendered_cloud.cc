#include "ncslam/training/trfe_rendered_cloud.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

#include "ncslam/core/se3.h"
#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/tracker_config.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/trfe_augment.h"
#include "ncslam/training/trfe_evaluation.h"

namespace ncslam::trfe {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMinPoints = 64;  // as TrfFusion::Predict asks of the pool
constexpr int kDraws = 5;

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("TrfeRenderOptions: " + what);
}

Eigen::Vector3d UnitVector(std::mt19937_64& rng) { return sim::TrfeUniformRotation(rng).col(0); }

// A unit vector orthogonal to `v`, uniform in angle.
Eigen::Vector3d Orthogonal(const Eigen::Vector3d& v, std::mt19937_64& rng) {
  Eigen::Vector3d a = v.unitOrthogonal();
  const Eigen::Vector3d b = v.cross(a);
  const double t = sim::TrfeUniform(rng, 0.0, 2.0 * M_PI);
  return std::cos(t) * a + std::sin(t) * b;
}

// A camera at `centre` (body frame) looking at `aim`, rolled by a random angle: T_cam_obj.
SE3 LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& aim, std::mt19937_64& rng) {
  const Eigen::Vector3d z = (aim - centre).normalized();
  const Eigen::Vector3d x = Orthogonal(z, rng);
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_cam_obj;
  R_cam_obj.row(0) = x.transpose();
  R_cam_obj.row(1) = y.transpose();
  R_cam_obj.row(2) = z.transpose();
  return SE3(Eigen::Quaterniond(R_cam_obj), -R_cam_obj * centre);
}

// One keyframe's cloud in the body frame (model metres) given its true and its tracked pose.
void AddKeyframe(const sim::Renderer& renderer, const sim::PinholeCamera& camera,
                 const SE3& T_cam_obj, const SE3& T_cam_obj_tracked, double scale,
                 const Eigen::Vector3d& sun_cam, const TrfeRenderOptions& options,
                 unsigned sensor_seed, sim::RenderedFrame* rendered,
                 std::vector<Eigen::Matrix<float, 1, 6>>* rows, TrfeMergedCloud* merged) {
  sim::RenderSettings settings;
  settings.sun_direction_cam = sun_cam;
  settings.star_field = false;  // no depth, and the mask marks the target
  settings.num_threads = 1;
  renderer.Render(camera, T_cam_obj, settings, rendered);
  // The scene scaled by `scale`: depth scales, angles and images do not.
  for (float& z : rendered->depth) z = static_cast<float>(z * scale);
  std::vector<float> depth;
  const sim::SensorKind used = sim::ApplyDepthSensor(
      options.sensor, options.sensor_params, *rendered, camera.K(0, 0), sensor_seed, &depth);
  RgbdFrame frame;
  frame.K = camera.K;
  const cv::Mat rgb(camera.height, camera.width, CV_8UC3, rendered->rgb.data());
  cv::cvtColor(rgb, frame.rgb, cv::COLOR_RGB2BGR);
  // Views of the buffers, which outlive Preprocess (it reads them only).
  frame.depth = cv::Mat(camera.height, camera.width, CV_32FC1, depth.data());
  frame.mask = cv::Mat(camera.height, camera.width, CV_8UC1, rendered->mask.data());
  const TrackerConfig defaults;
  const PreprocessedFrame pre = Preprocess(frame, defaults.preprocess);
  if (pre.num_points == 0) return;
  const OrientedCloud cloud = KeyframeCloud(pre, defaults.pool);
  if (cloud.p_cam.empty()) return;
  const SE3 T_obj_cam = T_cam_obj_tracked.Inverse();
  const Eigen::Matrix3d R_obj_cam = T_obj_cam.rotation().toRotationMatrix();
  for (size_t i = 0; i < cloud.p_cam.size(); ++i) {
    Eigen::Matrix<float, 1, 6> row;
    row.head<3>() = (T_obj_cam * (cloud.p_cam[i] / scale)).transpose().cast<float>();
    row.tail<3>() = (R_obj_cam * cloud.n_cam[i]).transpose().cast<float>();
    if (row.allFinite()) rows->push_back(row);
  }
  ++merged->keyframes;
  merged->stereo_keyframes += used == sim::SensorKind::kStereo ? 1 : 0;
  merged->lidar_keyframes += used == sim::SensorKind::kLidar ? 1 : 0;
}

TrfeMergedCloud RenderOnce(const sim::Renderer& renderer, double radius, const TrfeRenderOptions& o,
                           std::mt19937_64& rng) {
  const int keyframes = sim::TrfeUniformInt(rng, o.min_keyframes, o.max_keyframes);
  const Eigen::Vector3d main = UnitVector(rng);
  const Eigen::Vector3d arc_axis = Orthogonal(main, rng);
  const double arc = sim::TrfeUniform(rng, o.min_arc_deg, o.max_arc_deg) * kDeg;
  const double start = sim::TrfeUniform(rng, o.min_distance, o.max_distance);
  const double end = sim::TrfeUniform(rng, o.min_distance, o.max_distance);
  const double range =
      std::exp(sim::TrfeUniform(rng, std::log(o.min_range), std::log(o.max_range)));
  const double scale = range / (start * radius);  // metres of the scene per model metre
  const double fov = sim::TrfeUniform(rng, o.min_fov_deg, o.max_fov_deg) * kDeg;
  const sim::PinholeCamera camera = sim::PinholeCamera::FromFov(o.width, o.height, fov);
  TrfeMergedCloud merged;
  merged.range = range;
  std::vector<Eigen::Matrix<float, 1, 6>> rows;
  sim::RenderedFrame rendered;
  for (int k = 0; k < keyframes; ++k) {
    const double f = keyframes > 1 ? double(k) / (keyframes - 1) : 0.5;
    const Eigen::Vector3d direction = Eigen::AngleAxisd((f - 0.5) * arc, arc_axis) * main;
    const double distance = (start + f * (end - start)) * radius;
    const Eigen::Vector3d aim = o.max_aim_offset * radius * sim::TrfeUniform(rng) * UnitVector(rng);
    const SE3 T_cam_obj = LookAt(distance * direction, aim, rng);
    // The tracker's error: a small rotation and translation of the pose it files the cloud by.
    const double sigma_t = o.pose_noise_ratio * distance;
    const Eigen::Vector3d dt(sigma_t * sim::TrfeGaussian(rng), sigma_t * sim::TrfeGaussian(rng),
                             sigma_t * sim::TrfeGaussian(rng));
    const SE3 T_cam_obj_tracked =
        SE3(SO3Exp(Eigen::Vector3d(sim::TrfeGaussian(rng), sim::TrfeGaussian(rng),
                                   sim::TrfeGaussian(rng)) *
                   (o.pose_noise_deg * kDeg)),
            dt) *
        T_cam_obj;
    // The sun: from behind the camera, up to max_sun_angle_deg off.
    const double sun_angle = sim::TrfeUniform(rng, 0.0, o.max_sun_angle_deg) * kDeg;
    const Eigen::Vector3d back(0.0, 0.0, -1.0);
    const Eigen::Vector3d sun = Eigen::AngleAxisd(sun_angle, Orthogonal(back, rng)) * back;
    AddKeyframe(renderer, camera, T_cam_obj, T_cam_obj_tracked, scale, sun, o,
                static_cast<unsigned>(rng()), &rendered, &rows, &merged);
  }
  // A random subset of at most max_points rows (Fisher-Yates on the first ones).
  const int n = static_cast<int>(rows.size()), kept = std::min(n, o.max_points);
  for (int i = 0; i < kept; ++i) std::swap(rows[i], rows[sim::TrfeUniformInt(rng, i, n - 1)]);
  merged.points_normals.resize(kept, 6);
  for (int i = 0; i < kept; ++i) merged.points_normals.row(i) = rows[i];
  return merged;
}

}  // namespace

void TrfeRenderOptions::Validate() const {
  Require(min_keyframes >= 1 && max_keyframes >= min_keyframes,
          "needs 1 <= min_keyframes <= max_keyframes");
  Require(min_arc_deg >= 0.0 && max_arc_deg >= min_arc_deg && max_arc_deg <= 360.0,
          "needs 0 <= min_arc_deg <= max_arc_deg <= 360");
  Require(min_distance > 1.0 && max_distance >= min_distance && std::isfinite(max_distance),
          "needs 1 < min_distance <= max_distance (model radii)");
  Require(min_range > 0.0 && max_range >= min_range && std::isfinite(max_range),
          "needs 0 < min_range <= max_range (metres)");
  Require(max_aim_offset >= 0.0 && max_aim_offset < 1.0, "max_aim_offset must be in [0, 1)");
  Require(max_sun_angle_deg >= 0.0 && max_sun_angle_deg <= 180.0,
          "max_sun_angle_deg must be in [0, 180]");
  Require(width >= 16 && height >= 16, "the image must be at least 16 x 16 pixels");
  Require(min_fov_deg > 0.0 && max_fov_deg >= min_fov_deg && max_fov_deg < 180.0,
          "needs 0 < min_fov_deg <= max_fov_deg < 180");
  Require(pose_noise_deg >= 0.0 && pose_noise_ratio >= 0.0, "pose noise must be >= 0");
  Require(max_points >= kMinPoints, "max_points must be at least " + std::to_string(kMinPoints));
}

TrfeMergedCloud RenderMergedCloud(const sim::Renderer& renderer, double radius,
                                  const TrfeRenderOptions& options, std::uint64_t seed) {
  options.Validate();
  if (!(radius > 0.0)) throw std::invalid_argument("RenderMergedCloud: the radius must be > 0");
  std::mt19937_64 rng(seed);
  for (int draw = 0; draw < kDraws; ++draw) {
    TrfeMergedCloud merged = RenderOnce(renderer, radius, options, rng);
    if (merged.points_normals.rows() >= kMinPoints) return merged;
  }
  throw std::runtime_error("RenderMergedCloud: " + std::to_string(kDraws) +
                           " trajectories in a row saw fewer than " + std::to_string(kMinPoints) +
                           " target points (seed " + std::to_string(seed) + ")");
}

sim::TrfeCloud ToTrfeCloud(const TrfeMergedCloud& merged, const sim::TrfeShape& shape,
                           int num_points, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  sim::TrfeCloud cloud;
  cloud.category = shape.category;
  cloud.symmetries = shape.symmetries;
  cloud.shape_name = shape.name;
  cloud.shape_radius = shape.radius;
  cloud.R_cloud_trf = sim::TrfeUniformRotation(rng);
  const CloudMatrix6f rotated = RotateCloud(merged.points_normals, cloud.R_cloud_trf.transpose());
  cloud.points_normals = NormaliseCloud(rotated, num_points, rng(), &cloud.centroid, &cloud.scale);
  return cloud;
}

std::vector<std::vector<TrfeMergedCloud>> RenderMergedClouds(
    const std::vector<sim::TrfeShape>& shapes, int clouds_per_shape,
    const TrfeRenderOptions& options, std::uint64_t seed, int threads,
    const std::function<void(int done, int total)>& progress) {
  options.Validate();
  if (clouds_per_shape < 1 || threads < 1) {
    throw std::invalid_argument("RenderMergedClouds: clouds per shape and threads must be >= 1");
  }
  const int total = static_cast<int>(shapes.size());
  std::vector<std::vector<TrfeMergedCloud>> out(total);
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  const auto work = [&]() {
    for (int i = next++; i < total; i = next++) {
      try {
        const sim::SpacecraftModel model = sim::MakeProceduralModel(shapes[i].name);
        const sim::Renderer renderer(model);
        for (int j = 0; j < clouds_per_shape; ++j) {
          out[i].push_back(
              RenderMergedCloud(renderer, shapes[i].radius, options, seed + 1000003ull * i + j));
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = total;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress && !error) progress(done, total);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, total); ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
  return out;
}

std::vector<sim::TrfeCloud> MakeRenderedTrfeClouds(
    sim::TrfeSplit split, int shapes_per_category, int clouds_per_shape,
    const TrfeRenderOptions& options, std::uint64_t seed, const sim::TrfeShapeSelection& selection,
    int threads, const std::function<void(int done, int total)>& progress) {
  const std::vector<sim::TrfeShape> shapes = MakeTrfeShapes(split, shapes_per_category, selection);
  const auto merged =
      RenderMergedClouds(shapes, clouds_per_shape, options, seed, threads, progress);
  std::vector<sim::TrfeCloud> clouds;
  for (size_t i = 0; i < shapes.size(); ++i) {
    for (size_t j = 0; j < merged[i].size(); ++j) {
      clouds.push_back(
          ToTrfeCloud(merged[i][j], shapes[i], kTrfeCloudPoints, seed + 7919ull * i + j));
    }
  }
  return clouds;
}

}  // namespace ncslam::trfe
