#include "ncslam/sim/generate_sequence.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "ncslam/io/camera_io.h"
#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/frame_files.h"
#include "ncslam/io/ply_writer.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/sequence_meta.h"
#include "ncslam/io/symmetry_io.h"
#include "ncslam/sim/mesh_model_loader.h"
#include "ncslam/sim/presets.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/renderer.h"
#include "ncslam/sim/trajectory.h"

namespace ncslam::sim {
namespace fs = std::filesystem;
namespace {

// Fixed PNG settings so that the same input gives byte-identical files.
const std::vector<int> kPngParams = {cv::IMWRITE_PNG_COMPRESSION, 3};

void WritePng(const fs::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image, kPngParams);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": cannot write image: " + e.what());
  }
  if (!ok) throw std::runtime_error(path.string() + ": cannot write image");
}

void CreateDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
}

SpacecraftModel LoadModel(const GenerateOptions& options, const Preset& preset) {
  if (options.mesh) {
    return LoadMeshModel(
        *options.mesh, options.mesh_scale,
        options.mesh_axes.empty() ? Eigen::Matrix3d::Identity() : ParseMeshAxes(options.mesh_axes));
  }
  return MakeProceduralModel(preset.model);
}

// The trajectory's seed: --seed mixed with the preset name (FNV-1a), so that presets sharing a
// seed still start from different attitudes and lines of sight.
unsigned TrajectorySeed(unsigned seed, const std::string& preset) {
  std::uint32_t h = 2166136261u;
  for (char c : preset) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return h ^ seed;
}

double ModelRadius(const SpacecraftModel& model) {
  return model.mesh.vertices.rowwise().norm().maxCoeff();
}

}  // namespace

double ChooseDepthScale(double max_depth) {
  for (double scale : {0.0005, 0.001, 0.002, 0.005, 0.01}) {
    if (1.25 * max_depth <= 65535.0 * scale) return scale;
  }
  return 0.01;
}

GenerateSummary GenerateSequence(const GenerateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Preset& preset = FindPreset(options.preset);
  if (options.out.empty()) throw std::invalid_argument("an output directory is required");
  const int width = options.width.value_or(preset.width);
  const int height = options.height.value_or(preset.height);
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw std::invalid_argument("image size must be between 16 and 8192 pixels per side");
  }
  TrajectorySpec trajectory_spec = preset.trajectory;
  if (options.frames) {
    if (*options.frames <= 0) throw std::invalid_argument("--frames must be positive");
    trajectory_spec.frames = *options.frames;
  }
  if (options.samples_per_pixel != 1 && options.samples_per_pixel != 4) {
    throw std::invalid_argument("samples per pixel must be 1 or 4");
  }
  const SensorKind sensor = options.sensor.value_or(preset.sensor);

  const SpacecraftModel model = LoadModel(options, preset);
  const PinholeCamera camera =
      PinholeCamera::FromFov(width, height, preset.horizontal_fov_deg * M_PI / 180.0);
  const std::vector<TrajectoryFrame> trajectory =
      MakeTrajectory(trajectory_spec, camera, TrajectorySeed(options.seed, preset.name));
  double max_range = 0.0;
  for (const TrajectoryFrame& f : trajectory) max_range = std::max(max_range, f.range);

  GenerateSummary summary;
  summary.model = model.name;
  summary.depth_scale = ChooseDepthScale(max_range + ModelRadius(model));

  const fs::path& out = options.out;
  for (const char* dir : {io::kRgbDir, io::kDepthDir, io::kMaskDir, io::kPoseDir, io::kModelDir}) {
    CreateDirectory(out / dir);
    // A sequence directory holds one generated sequence: frames of an earlier, longer one would
    // be read as frames of this one, which meta.yaml no longer describes.
    io::RemoveFrameFiles(out / dir);
  }
  io::WriteCameraIntrinsics(out / io::kCameraFile, camera.K);
  io::SequenceMeta meta;
  meta.depth_scale = summary.depth_scale;
  meta.fps = trajectory_spec.fps;
  meta.object = model.name;
  meta.preset = preset.name;
  meta.seed = options.seed;
  meta.sensor = SensorKindName(sensor);
  io::WriteSequenceMeta(out / io::kMetaFile, meta);
  io::WritePly(out / io::kModelDir / io::kModelMeshFile, model.mesh);
  io::WriteSymmetries(out / io::kModelDir / io::kSymmetryFile, model.symmetries);

  const fs::path info_path = out / "frame_info.txt";
  std::ofstream info(info_path);
  if (!info) throw std::runtime_error(info_path.string() + ": cannot write");
  info << "# frame time_s range_m sensor target_pixels\n";

  const Renderer renderer(model);
  RenderSettings settings;
  settings.star_field = preset.star_field;
  settings.star_seed = options.seed;
  settings.samples_per_pixel = options.samples_per_pixel;
  std::vector<float> depth;
  for (size_t k = 0; k < trajectory.size(); ++k) {
    const TrajectoryFrame& f = trajectory[k];
    settings.sun_direction_cam = f.sun_direction_cam;
    settings.earth_direction_cam = f.earth_direction_cam;
    const auto render_start = std::chrono::steady_clock::now();
    const RenderedFrame frame = renderer.Render(camera, f.T_cam_obj, settings);
    summary.render_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
    const SensorKind used =
        ApplyDepthSensor(sensor, options.sensor_params, frame, camera.K(0, 0),
                         options.seed * 1000003u + static_cast<unsigned>(k), &depth);
    summary.stereo_frames += used == SensorKind::kStereo;
    summary.lidar_frames += used == SensorKind::kLidar;
    summary.ideal_frames += used == SensorKind::kIdeal;

    cv::Mat rgb(height, width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat depth16(height, width, CV_16UC1);
    for (int i = 0; i < width * height; ++i) {
      const double units = std::round(depth[i] / summary.depth_scale);
      depth16.at<std::uint16_t>(i / width, i % width) =
          (depth[i] > 0.0f && units <= 65535.0) ? static_cast<std::uint16_t>(units) : 0;
    }
    const cv::Mat mask(height, width, CV_8UC1, const_cast<std::uint8_t*>(frame.mask.data()));
    const std::string name = io::PoseFileName(static_cast<int>(k));
    const std::string stem = name.substr(0, name.find('.'));
    WritePng(out / io::kRgbDir / (stem + ".png"), bgr);
    WritePng(out / io::kDepthDir / (stem + ".png"), depth16);
    WritePng(out / io::kMaskDir / (stem + ".png"), mask);
    io::WritePoseFile(out / io::kPoseDir / name, f.T_cam_obj);
    const int target_pixels = cv::countNonZero(mask);
    summary.frames_without_target += target_pixels == 0;
    info << k << ' ' << f.time_s << ' ' << f.range << ' ' << SensorKindName(used) << ' '
         << target_pixels << '\n';
    ++summary.frames;
    if (options.progress) options.progress(summary.frames, static_cast<int>(trajectory.size()));
  }
  info.close();
  if (!info) throw std::runtime_error(info_path.string() + ": write failed");
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ncslam::sim
