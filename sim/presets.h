// Named sequence presets: a model, a camera, a trajectory and a sensor, for the paper's four
// challenge conditions (large motion, specular surfaces, symmetric target, partial views), a
// far-to-near approach, and the short `demo` used by `ncslam demo`.
#pragma once

#include <string>
#include <vector>

#include "ncslam/sim/depth_sensor.h"
#include "ncslam/sim/trajectory.h"

namespace ncslam::sim {

struct Preset {
  std::string name;
  std::string description;  // one line for --list-presets
  std::string model;        // a procedural model name (procedural_spacecraft.h)
  int width = 640;
  int height = 480;
  double horizontal_fov_deg = 50.0;
  TrajectorySpec trajectory;
  SensorKind sensor = SensorKind::kAuto;
  bool star_field = true;
};

const std::vector<Preset>& Presets();
// Throws std::invalid_argument for an unknown name, listing the valid ones.
const Preset& FindPreset(const std::string& name);

}  // namespace ncslam::sim
