#include "ncslam/sim/presets.h"

#include <stdexcept>

namespace ncslam::sim {
namespace {

// The rest of the paper's grid (three targets x four conditions, the `paper` suite of `ncslam
// bench`): each condition's trajectory and light as in the preset above that has it, at ranges
// that fit each target in the image (Hubble ~13 m long, by lidar; Gaofen ~7 m with its wings;
// the 3U CubeSat 0.34 m).
void AddConditionGrid(std::vector<Preset>& presets) {
  struct Target {
    const char* model;
    const char* label;
    const char* prefix;
    double fov;
    double near_range;  // the condition presets' ranges, in units of this
  };
  const Target targets[] = {{"hubble", "Hubble-like telescope", "hubble", 50.0, 20.0},
                            {"gaofen", "Gaofen-like satellite", "gaofen", 60.0, 6.0},
                            {"cubesat_3u", "3U CubeSat", "cubesat", 50.0, 0.9}};
  for (const Target& t : targets) {
    const auto add = [&](const std::string& condition, const std::string& what, const auto& set) {
      const std::string name = std::string(t.prefix) + "_" + condition;
      for (const Preset& p : presets) {
        if (p.name == name) return;  // defined above
      }
      Preset p;
      p.name = name;
      p.model = t.model;
      p.horizontal_fov_deg = t.fov;
      p.description = std::string(t.label) + ": " + what + " (the paper's grid)";
      set(p.trajectory);
      presets.push_back(p);
    };
    const double r = t.near_range;
    add("large_motion", "tumbling at up to 12 deg/s with sudden changes of angular acceleration",
        [&](TrajectorySpec& s) {
          s.spin_rate_deg_s = 8.0;
          s.max_spin_rate_deg_s = 12.0;
          s.accel_changes_per_s = 0.5;
          s.max_accel_deg_s2 = 4.0;
          s.start_range = 1.5 * r;
          s.end_range = 1.1 * r;
          s.flyaround_rate_deg_s = 1.0;
          s.sun_phase_deg = 50.0;
        });
    add("specular", "lit from near the camera (saturated specular highlights), 3 deg/s tumble",
        [&](TrajectorySpec& s) {
          s.spin_rate_deg_s = 3.0;
          s.start_range = 1.6 * r;
          s.end_range = r;
          s.sun_phase_deg = 12.0;
        });
    add("symmetric", "6 deg/s tumble seen close, where look-alike views come round",
        [&](TrajectorySpec& s) {
          s.spin_rate_deg_s = 6.0;
          s.start_range = 1.4 * r;
          s.end_range = r;
          s.sun_phase_deg = 60.0;
        });
    add("partial", "the camera's pointing swings sideways so the target leaves the image in part",
        [&](TrajectorySpec& s) {
          s.spin_rate_deg_s = 3.0;
          s.start_range = 1.4 * r;
          s.end_range = 1.1 * r;
          s.pointing_swing = 0.9;
          s.pointing_period_s = 6.0;
        });
  }
}

std::vector<Preset> MakePresets() {
  std::vector<Preset> presets;
  {
    Preset p;
    p.name = "demo";
    p.description =
        "Gaofen-like satellite at 11 -> 9 m, slow tumble, 60 frames; stereo/lidar switch at "
        "10 m (short, for `ncslam demo`)";
    p.model = "gaofen";
    p.horizontal_fov_deg = 60.0;
    p.trajectory.frames = 60;
    p.trajectory.spin_rate_deg_s = 4.0;
    p.trajectory.start_range = 11.0;
    p.trajectory.end_range = 9.0;
    p.trajectory.sun_phase_deg = 40.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "hubble_large_motion";
    p.description =
        "Hubble-like telescope tumbling at up to 12 deg/s with sudden changes of angular "
        "acceleration, 45 -> 30 m, fly-around 1 deg/s; lidar range";
    p.model = "hubble";
    p.trajectory.spin_rate_deg_s = 8.0;
    p.trajectory.max_spin_rate_deg_s = 12.0;
    p.trajectory.accel_changes_per_s = 0.5;
    p.trajectory.max_accel_deg_s2 = 4.0;
    p.trajectory.start_range = 45.0;
    p.trajectory.end_range = 30.0;
    p.trajectory.flyaround_rate_deg_s = 1.0;
    p.trajectory.sun_phase_deg = 50.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "gaofen_specular";
    p.description =
        "Gaofen-like satellite with gold MLI lit from near the camera (saturated specular "
        "highlights), 12 -> 6 m, 3 deg/s tumble";
    p.model = "gaofen";
    p.horizontal_fov_deg = 60.0;
    p.trajectory.spin_rate_deg_s = 3.0;
    p.trajectory.start_range = 12.0;
    p.trajectory.end_range = 6.0;
    p.trajectory.sun_phase_deg = 12.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "cubesat_symmetric";
    p.description =
        "3U CubeSat (8 symmetric poses) at 1.6 -> 0.8 m, 6 deg/s tumble: tests that the "
        "tracker does not flip between look-alike poses";
    p.model = "cubesat_3u";
    p.trajectory.spin_rate_deg_s = 6.0;
    p.trajectory.start_range = 1.6;
    p.trajectory.end_range = 0.8;
    p.trajectory.sun_phase_deg = 60.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "gaofen_partial";
    p.description =
        "Gaofen-like satellite at 7 -> 5 m with the camera pointing swinging sideways so the "
        "target leaves the image in part";
    p.model = "gaofen";
    p.horizontal_fov_deg = 60.0;
    p.trajectory.spin_rate_deg_s = 3.0;
    p.trajectory.start_range = 7.0;
    p.trajectory.end_range = 5.0;
    p.trajectory.pointing_swing = 0.9;
    p.trajectory.pointing_period_s = 6.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "gaofen_approach";
    p.description =
        "Far-to-near approach of a Gaofen-like satellite, 40 -> 8 m with a fly-around; the depth "
        "sensor switches from lidar to stereo at 10 m";
    p.model = "gaofen";
    p.horizontal_fov_deg = 60.0;
    p.trajectory.spin_rate_deg_s = 2.0;
    p.trajectory.start_range = 40.0;
    p.trajectory.end_range = 8.0;
    p.trajectory.flyaround_rate_deg_s = 2.0;
    presets.push_back(p);
  }
  {
    Preset p;
    p.name = "cubesat_small_dark";
    p.description =
        "1U CubeSat at 3 -> 2.5 m, backlit (dark, little texture), about 30 x 30 pixels: "
        "features fail, the dense term and re-localisation must hold the track";
    p.model = "cubesat_1u";
    p.trajectory.frames = 150;
    p.trajectory.spin_rate_deg_s = 5.0;
    p.trajectory.start_range = 3.0;
    p.trajectory.end_range = 2.5;
    p.trajectory.sun_phase_deg = 150.0;
    presets.push_back(p);
  }
  AddConditionGrid(presets);
  return presets;
}

}  // namespace

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = MakePresets();
  return presets;
}

const Preset& FindPreset(const std::string& name) {
  std::string names;
  for (const Preset& p : Presets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("unknown preset '" + name + "'; valid presets: " + names +
                              " (see `ncslam generate --list-presets`)");
}

}  // namespace ncslam::sim
