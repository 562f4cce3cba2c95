// TRFE-Net clouds made the way the tracker makes them (docs/TRFE.md "Rendered clouds"): a
// partial trajectory of keyframes around a procedural spacecraft is rendered through the
// generator's renderer and depth sensor (sim/renderer.h, sim/depth_sensor.h: stereo holes and
// z^2 noise below 10 m, lidar rows and range noise beyond), each keyframe's depth goes through
// the tracker's own preprocessing (frontends/preprocess.h: range gate, denoising, flying pixels,
// outliers, normals) and keyframe cloud (KeyframeCloud, memory_pool.h), and the clouds are
// merged in the body frame as MergeKeyframeClouds merges them in the SRF. The sample-domain
// sensor model of sim/trfe_sensor.h imitates this cheaply; these clouds are the thing itself,
// at about 0.1-0.3 s each with one thread.
//
// One merged cloud, in this order (one std::mt19937_64 seeded with `seed`):
//   1. keyframes: 3..12 camera directions along an arc of 15..150 degrees about a random axis
//      through a random main direction (the target tumbling in front of the camera), at a
//      distance of 1.8..7 model radii that moves linearly from a start to an end value (an
//      approach or a retreat), each camera aimed up to 0.25 radii off the centre with a random
//      roll, the sun 0..80 degrees from the camera's back;
//   2. scale: the scene is scaled so that the first keyframe's range is 0.8..60 m (log-uniform),
//      so that the sensor model (auto: stereo below 10 m, lidar beyond) sees metric ranges;
//   3. each keyframe rendered (640 x 480, 45..60 degrees horizontal field of view), its depth
//      measured by the sensor, preprocessed with the tracker's defaults and the target mask,
//      and reduced to its keyframe cloud;
//   4. each keyframe's cloud put in the body frame by its true pose disturbed by the tracker's
//      own error (0.2 degrees and 0.2% of the range, Gaussian sigma), and the clouds merged.
//
// The network's cloud (ToTrfeCloud): a uniform random rotation, then NormaliseCloud (a random
// subset of 2048 rows, centred, unit radius), as the tracker's predictor does.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"
#include "ncslam/sim/depth_sensor.h"
#include "ncslam/sim/renderer.h"
#include "ncslam/sim/trfe_dataset.h"

namespace ncslam::trfe {

struct TrfeRenderOptions {
  int min_keyframes = 3, max_keyframes = 12;
  double min_arc_deg = 15.0, max_arc_deg = 150.0;  // the keyframe directions' total span
  double min_distance = 1.8, max_distance = 7.0;   // camera distance, model radii
  double min_range = 0.8, max_range = 60.0;        // metres at the first keyframe (log-uniform)
  double max_aim_offset = 0.25;                    // model radii
  double max_sun_angle_deg = 80.0;                 // from the direction behind the camera
  int width = 640, height = 480;
  double min_fov_deg = 45.0, max_fov_deg = 60.0;  // horizontal
  sim::SensorKind sensor = sim::SensorKind::kAuto;
  sim::DepthSensorParams sensor_params;
  double pose_noise_deg = 0.2;      // per keyframe, rotation sigma about each axis
  double pose_noise_ratio = 0.002;  // per keyframe, translation sigma per axis, times the range
  int max_points = 4096;  // merged rows kept (a random subset), what a bank stores per cloud

  // Throws std::invalid_argument naming the first bad value.
  void Validate() const;
};

// One merged keyframe cloud in the body frame (TRF), model metres.
struct TrfeMergedCloud {
  CloudMatrix6f points_normals;  // x y z nx ny nz
  int keyframes = 0;             // keyframes with target points
  int stereo_keyframes = 0, lidar_keyframes = 0;
  double range = 0.0;  // metres, the first keyframe's (after scaling)
};

// Renders and merges one cloud of `model` (body frame = TRF; radius: its largest vertex
// distance, metres) with `renderer` (built on that model). Up to four more draws are made when
// the keyframes see fewer than 64 target points in all; then std::runtime_error.
TrfeMergedCloud RenderMergedCloud(const sim::Renderer& renderer, double radius,
                                  const TrfeRenderOptions& options, std::uint64_t seed);

// The network's cloud of a merged cloud, labelled with the shape's category and symmetries:
// R_cloud_trf uniform random, num_points rows (seed: the rotation and the subset).
sim::TrfeCloud ToTrfeCloud(const TrfeMergedCloud& merged, const sim::TrfeShape& shape,
                           int num_points, std::uint64_t seed);

// clouds_per_shape merged clouds of each of `shapes` (the procedural spacecraft of their names,
// random_<category>_<seed>, rebuilt for the renderer), shape by shape, on `threads` threads;
// cloud j of shape i from seed + 1000003 * i + j. progress(done, total) after each shape.
// Throws std::invalid_argument for a shape that is not a random procedural one.
std::vector<std::vector<TrfeMergedCloud>> RenderMergedClouds(
    const std::vector<sim::TrfeShape>& shapes, int clouds_per_shape,
    const TrfeRenderOptions& options, std::uint64_t seed, int threads,
    const std::function<void(int done, int total)>& progress = {});

// Test (or validation) clouds: clouds_per_shape rendered clouds of each shape of
// MakeTrfeShapes(split, shapes_per_category, selection), in its order, each cloud a fresh
// trajectory (RenderMergedClouds with `seed`) and rotation.
std::vector<sim::TrfeCloud> MakeRenderedTrfeClouds(
    sim::TrfeSplit split, int shapes_per_category, int clouds_per_shape,
    const TrfeRenderOptions& options, std::uint64_t seed,
    const sim::TrfeShapeSelection& selection = {}, int threads = 1,
    const std::function<void(int done, int total)>& progress = {});

}  // namespace ncslam::trfe
