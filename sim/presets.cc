#include "ncslam/sim/presets.h"

#include <stdexcept>

namespace ncslam::sim {
namespace {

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
