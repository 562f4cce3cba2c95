// The stages of a TRFE-Net cloud (trfe_dataset.h) as free functions on a TrfeShape's samples in
// the body frame (TRF): simulated keyframe viewpoints and visibility, block cropping, solar-panel
// articulation, anisotropic scaling and jitter; and the random draws they use, written out (not
// std:: distributions, whose algorithms are implementation-defined) so that a seed gives the
// same numbers on every platform. Lengths in model radii unless said otherwise.
#pragma once

#include <Eigen/Core>
#include <array>
#include <random>
#include <vector>

#include "ncslam/sim/trfe_shape.h"

namespace ncslam::sim {

// ---- Random draws ----------------------------------------------------------------------------
double TrfeUniform(std::mt19937_64& rng);                        // [0, 1), 53 bits
double TrfeUniform(std::mt19937_64& rng, double lo, double hi);  // [lo, hi)
int TrfeUniformInt(std::mt19937_64& rng, int lo, int hi);        // lo .. hi, both included
double TrfeGaussian(std::mt19937_64& rng);                       // N(0, 1), Box-Muller
Eigen::Vector3d TrfeUnitVector(std::mt19937_64& rng);            // uniform on the sphere
// Uniform on SO(3): a normalised 4-D Gaussian as a quaternion.
Eigen::Matrix3d TrfeUniformRotation(std::mt19937_64& rng);

// ---- Visibility --------------------------------------------------------------------------------
struct TrfeVisibilityOptions {
  bool enabled = true;
  int min_views = 2;  // number of keyframe viewpoints, uniform in min .. max
  int max_views = 6;
  double cone_half_angle_deg = 50.0;  // view directions uniform in this cap around a random
                                      // main direction (an approach covers one side)
  double min_distance = 2.5;          // viewpoint distance from the TRF origin, uniform in
  double max_distance = 4.0;          // [min, max] model radii; min > 1 (outside the model)
  double min_facing_cosine = 0.1;     // n . (v - p) / |v - p| above this (no grazing views)
  double ray_offset = 1e-4;           // shadow-ray origin lifted along the normal
};

// Viewpoint positions in the body frame, metres.
std::vector<Eigen::Vector3d> DrawViewpoints(const TrfeVisibilityOptions& options, double radius,
                                            std::mt19937_64& rng);
// Whether sample `i` faces one of the viewpoints and the segment from it (lifted by ray_offset)
// to that viewpoint is unoccluded.
bool VisibleFromAny(const TrfeShape& shape, int i, const std::vector<Eigen::Vector3d>& viewpoints,
                    const TrfeVisibilityOptions& options);
// Whether a ray from p (lifted by `offset` metres along n) escapes the scene along one of `rays`
// random directions of n's hemisphere: the hidden-sample test of MakeTrfeShape.
bool ReachableFromOutside(const EmbreeScene& scene, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& n, double offset, int rays, std::mt19937_64& rng);

// ---- Block cropping (damage, incomplete observation) --------------------------------------------
struct TrfeCropOptions {
  bool enabled = true;
  int min_crops = 0;  // number of removed regions, uniform in min .. max
  int max_crops = 2;
  double min_size = 0.1;  // ball radius / box half-size per axis, uniform in [min, max]
  double max_size = 0.3;
  double ball_probability = 0.5;  // a ball, else a box along the body axes
  // A side out of view: with this probability one more crop removes everything beyond a plane
  // across the body Y axis (the wing axis), on a random side, min_side..max_side radii from the
  // origin: a wing (and what lies beyond it) that the camera never measured, as a sequence
  // whose target does not fit the view loses it. `nosym` shapes only (a symmetric shape that
  // lost a wing would look `nosym`). 0 (the default) draws nothing for it.
  double side_share = 0.0;
  double min_side = 0.15;  // shape radii (the bus of a winged spacecraft is within ~0.15)
  double max_side = 0.4;
};

struct TrfeCrop {
  bool ball = true;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // body frame, metres
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // metres; a ball uses x() as radius
  bool Contains(const Eigen::Vector3d& p) const;
};

// Regions centred on random samples of the shape.
std::vector<TrfeCrop> DrawCrops(const TrfeShape& shape, const TrfeCropOptions& options,
                                std::mt19937_64& rng);

// ---- Sample selection
// ---------------------------------------------------------------------------- Up to `wanted`
// distinct sample indices, uniformly at random among the samples visible from a viewpoint (every
// sample when `viewpoints` is empty) and outside every crop; in random order. Samples are tested
// lazily in random order, so only about wanted / (kept fraction) are ray-cast.
std::vector<int> SelectSamples(const TrfeShape& shape,
                               const std::vector<Eigen::Vector3d>& viewpoints,
                               const TrfeVisibilityOptions& visibility,
                               const std::vector<TrfeCrop>& crops, int wanted,
                               std::mt19937_64& rng);

// ---- Deformations ------------------------------------------------------------------------------
struct TrfeArticulationOptions {
  bool enabled = true;
  double max_angle_deg = 45.0;  // each wing turned by an angle uniform in [-max, max]
  // Where the wings may turn independently (every symmetry keeps +Y), the share of clouds in
  // which both take the same angle, as sun-tracking arrays on one drive axis do (Hubble's,
  // Landsat's): their panels then tilt the cloud's dominant surface normal by the full angle.
  double same_angle_share = 0.5;
};

// Angles (radians) about +Y of the +Y wing ([0]) and the -Y wing ([1]), tied so that the
// symmetries still hold: independent (or, in the share `same_angle_share`, equal) when every
// symmetry keeps +Y; opposite when one maps +Y to -Y (two-fold: the half turns about X and Z swap
// the wings and reverse the angle); zero when one moves Y off its axis (axial, cube).
Eigen::Vector2d DrawPanelAngles(const std::vector<SE3>& symmetries,
                                const TrfeArticulationOptions& options, std::mt19937_64& rng);
// Turns each wing's panel samples (and normals) by its angle about the axis parallel to body Y
// through the wing's panel centroid; other samples are left as they are.
void ArticulatePanels(const std::array<Eigen::Vector3d, 2>& panel_centroids,
                      const Eigen::Vector2d& angles, TrfeSamples* samples);

struct TrfeScalingOptions {
  bool enabled = true;
  double min_factor = 0.8;  // per body axis, log-uniform in [min, max]
  double max_factor = 1.25;
};

// Factors along body X, Y, Z; axes that a symmetry swaps (Y and Z for axial shapes) share one
// factor, so that the symmetries still hold.
Eigen::Vector3d DrawScaleFactors(const std::vector<SE3>& symmetries,
                                 const TrfeScalingOptions& options, std::mt19937_64& rng);
// p <- S p, n <- normalise(S^-1 n) with S = diag(factors): normals stay orthogonal to the surface.
void ScaleAnisotropic(const Eigen::Vector3d& factors, TrfeSamples* samples);

struct TrfeJitterOptions {
  bool enabled = true;
  double sigma = 0.005;           // Gaussian point noise per axis, model radii
  double clip = 3.0;              // noise clipped at this many sigmas
  double normal_sigma_deg = 3.0;  // tangential Gaussian noise of the normals (0: none)
};

void Jitter(const TrfeJitterOptions& options, double radius, std::mt19937_64& rng,
            TrfeSamples* samples);

}  // namespace ncslam::sim
