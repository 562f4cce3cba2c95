// Physically motivated relative motion between a chaser camera and a tumbling target, all
// deterministic from a seed.
//
// World frame W: the target's centre of mass at the origin (the model origin, its surface
// centroid, stands in for it), inertial axes. The target tumbles: it starts at a random attitude
// spinning about a random axis, and at random instants (a Poisson process) its angular
// acceleration jumps to a new random value, as for a failed satellite disturbed by outgassing
// or a stuck thruster; the spin rate is capped. The chaser approaches along a line of sight
// whose range shrinks geometrically from start_range to end_range, while flying around the
// target at a constant rate about an axis orthogonal to the line of sight. The camera looks at
// the target, or, for partial views, swings its pointing sideways by a fraction of the half
// field of view so that the target leaves the image in part. Sun and Earth directions are fixed
// in W.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/sim/renderer.h"

namespace ncslam::sim {

struct TrajectorySpec {
  int frames = 300;
  double fps = 30.0;
  // Tumbling.
  double spin_rate_deg_s = 3.0;
  double max_spin_rate_deg_s = 20.0;
  double accel_changes_per_s = 0.0;  // rate of sudden angular-acceleration changes
  double max_accel_deg_s2 = 0.0;     // magnitude of a new angular acceleration (up to)
  // Chaser.
  double start_range = 10.0;  // metres, camera to target centre
  double end_range = 10.0;
  double flyaround_rate_deg_s = 0.0;
  // Pointing: amplitude of the sideways swing as a fraction of the half horizontal field of
  // view (0: always centred; 1: the centre reaches the image border) and its period.
  double pointing_swing = 0.0;
  double pointing_period_s = 8.0;
  // Illumination: angle between the sun direction and the target-to-chaser direction at t = 0
  // (0: sun behind the camera, fully lit; 90: side-lit; > 90: backlit).
  double sun_phase_deg = 45.0;
};

struct TrajectoryFrame {
  double time_s = 0.0;
  SE3 T_cam_obj;
  Eigen::Vector3d sun_direction_cam;    // unit, towards the sun
  Eigen::Vector3d earth_direction_cam;  // unit, towards the Earth
  double range = 0.0;                   // metres, camera centre to target centre
};

// Throws std::invalid_argument for non-positive frames, fps or ranges.
std::vector<TrajectoryFrame> MakeTrajectory(const TrajectorySpec& spec, const PinholeCamera& camera,
                                            unsigned seed);

}  // namespace ncslam::sim
