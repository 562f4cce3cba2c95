// Generates a synthetic RGB-D rendezvous sequence in the sequence format (docs/DATASET.md):
// rgb/, depth/, masks/, cam_K.txt, ob_in_cam/ (ground-truth T_cam_obj), meta.yaml, model/
// (mesh.ply in the object frame and symmetries.txt) and frame_info.txt (time, range and depth
// sensor of each frame). Files already in the output directory are overwritten, others kept.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "ncslam/sim/depth_sensor.h"

namespace ncslam::sim {

// The generator's output version: raised whenever the same options give different files
// (a renderer, sensor or preset change), so that caches of generated sequences (`ncslam bench`)
// know theirs are stale.
inline constexpr int kGeneratorVersion = 1;

struct GenerateOptions {
  std::string preset = "demo";
  std::filesystem::path out;
  std::optional<int> frames;  // the preset's when unset
  std::optional<int> width;
  std::optional<int> height;
  unsigned seed = 1;
  std::optional<std::filesystem::path> mesh;  // instead of the preset's procedural model
  double mesh_scale = 1.0;
  std::string mesh_axes;  // "X,Y": the file axes that are the body X and Y (ParseMeshAxes)
  std::optional<SensorKind> sensor;  // the preset's (auto) when unset
  int samples_per_pixel = 1;         // 4: 2x2 anti-aliasing of the colour images
  DepthSensorParams sensor_params;
  std::function<void(int done, int total)> progress;  // called after each frame
};

struct GenerateSummary {
  int frames = 0;
  double seconds = 0.0;  // wall time of the whole generation
  double render_seconds = 0.0;
  double depth_scale = 0.0;  // metres per depth-PNG unit (chosen so the ranges fit)
  std::string model;
  int stereo_frames = 0;
  int lidar_frames = 0;
  int ideal_frames = 0;
  int frames_without_target = 0;  // the target was entirely out of view
};

// Throws std::invalid_argument for bad options (unknown preset, sizes, frames) and
// std::runtime_error for unreadable meshes or unwritable outputs, naming the file.
GenerateSummary GenerateSequence(const GenerateOptions& options);

// The depth scale for a sequence whose depths reach `max_depth` metres: the finest of 0.5, 1,
// 2, 5, 10 mm per unit with which max_depth * 1.25 fits in 16 bits.
double ChooseDepthScale(double max_depth);

}  // namespace ncslam::sim
