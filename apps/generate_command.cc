// `ncslam generate`: render a synthetic RGB-D rendezvous sequence with exact ground truth.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "ncslam/sim/generate_sequence.h"
#include "ncslam/sim/presets.h"
#include "ncslam/sim/procedural_spacecraft.h"

namespace ncslam::apps {
namespace {

struct GenerateArgs {
  std::string preset = "demo";
  std::string out;
  int frames = 0;
  int width = 0;
  int height = 0;
  unsigned seed = 1;
  std::string mesh;
  double mesh_scale = 1.0;
  std::string mesh_axes;
  std::string sensor;
  bool anti_aliasing = false;
  bool list_presets = false;
};

void ListPresets() {
  std::cout << "Presets (ncslam generate --preset NAME):\n";
  for (const sim::Preset& p : sim::Presets()) {
    std::cout << fmt::format("  {:<20} {} [{} frames, {}x{}, model {}]\n", p.name, p.description,
                             p.trajectory.frames, p.width, p.height, p.model);
  }
  std::cout << "\nProcedural models used by the presets:";
  for (const std::string& m : sim::ProceduralModelNames()) std::cout << ' ' << m;
  std::cout << "\nUse --mesh FILE [--mesh-scale S] to render any mesh file instead.\n";
}

void Run(const GenerateArgs& args) {
  if (args.list_presets) {
    ListPresets();
    return;
  }
  if (args.out.empty()) throw std::invalid_argument("--out DIR is required (or --list-presets)");
  sim::GenerateOptions options;
  options.preset = args.preset;
  options.out = args.out;
  if (args.frames != 0) options.frames = args.frames;
  if (args.width != 0) options.width = args.width;
  if (args.height != 0) options.height = args.height;
  options.seed = args.seed;
  if (!args.mesh.empty()) options.mesh = args.mesh;
  options.mesh_scale = args.mesh_scale;
  options.mesh_axes = args.mesh_axes;
  if (!args.sensor.empty()) options.sensor = sim::ParseSensorKind(args.sensor);
  options.samples_per_pixel = args.anti_aliasing ? 4 : 1;
  ProgressBar bar("generate " + args.preset);
  options.progress = [&bar](int done, int total) { bar.Update(done, total); };
  const sim::GenerateSummary s = sim::GenerateSequence(options);
  bar.Finish();
  std::cout << fmt::format(
      "Wrote {} frames of '{}' (model {}) to {}\n  rendering {:.1f} frames/s, total {:.1f} s; "
      "depth scale {} m/unit; depth sensor: {} stereo, {} lidar, {} ideal frames\n",
      s.frames, args.preset, s.model, args.out, s.frames / std::max(s.render_seconds, 1e-9),
      s.seconds, s.depth_scale, s.stereo_frames, s.lidar_frames, s.ideal_frames);
  if (s.frames_without_target > 0) {
    std::cout << fmt::format("  note: the target is out of view in {} frames\n",
                             s.frames_without_target);
  }
}

}  // namespace

void AddGenerateCommand(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand(
      "generate",
      "Render a synthetic RGB-D rendezvous sequence (images, depth, masks, exact ground-truth "
      "poses) of a procedural spacecraft or a mesh file, in the sequence format of "
      "docs/DATASET.md.");
  cmd->add_option("--preset", args->preset, "Scenario preset (see --list-presets)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output sequence directory (created if missing)");
  cmd->add_option("--frames", args->frames, "Number of frames (default: the preset's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--width", args->width, "Image width in pixels (default 640)")
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--height", args->height, "Image height in pixels (default 480)")
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--seed", args->seed, "Random seed: the same seed gives identical files")
      ->capture_default_str();
  cmd->add_option("--mesh", args->mesh,
                  "Render this mesh file (OBJ, PLY, STL, glTF/GLB, 3DS, FBX, ...) instead of the "
                  "preset's model")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mesh-scale", args->mesh_scale,
                  "Multiply the mesh's coordinates by this (for files not in metres)")
      ->capture_default_str();
  cmd->add_option("--mesh-axes", args->mesh_axes,
                  "The mesh file's signed axes that are the body X (payload or boresight) and Y "
                  "(solar-wing axis), e.g. +z,-x: the ground truth is then in that body frame "
                  "(TRF), so that `eval --align trf` scores TRFE (default: the file's axes)");
  cmd->add_option("--sensor", args->sensor,
                  "Depth sensor model: auto (stereo under 10 m, lidar beyond; default), "
                  "stereo, lidar or ideal")
      ->check(CLI::IsMember({"auto", "stereo", "lidar", "ideal"}));
  cmd->add_flag("--anti-aliasing", args->anti_aliasing, "2x2 supersampling of the colour images");
  cmd->add_flag("--list-presets", args->list_presets, "Describe the presets and exit");
  cmd->callback([args] { Run(*args); });
}

}  // namespace ncslam::apps
