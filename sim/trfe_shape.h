// One shape instance of the TRFE-Net data (trfe_dataset.h), precomputed once so that clouds of
// it are cheap: dense area-uniform surface samples in the body frame (TRF) with unit outward
// normals, which solar-array wing each sample lies on, the symmetry candidates, and the Embree
// BVH of the mesh for visibility queries.
//
// Samples: exactly num_samples by systematic sampling along the cumulative triangle area (each
// sample uniform in its triangle), normal = the triangle's counter-clockwise normal. With
// remove_hidden, samples that no ray from outside reaches (faces inside the bus, under mounted
// parts) are dropped: a sample is kept when one of hidden_test_rays random directions in its
// outward hemisphere escapes the model. With back_faces, each sample is also tested on its
// triangle's back side (normal reversed, its own rays): where that side is reachable too (the
// inside of an open tube seen through its aperture, a sheet open at both sides), the sample is
// kept a second time with the reversed normal, as a sensor sees both sides of an open surface
// and the tracker's normals face the camera. Closed surfaces' back sides face their inside and
// are never reachable, so closed models get no extra rows.
//
// Wings: the solar-cell triangles (SurfaceKind::kSolarCell) are grouped into parts by welding
// vertices at equal positions; a part is a deployed panel of the +Y (-Y) wing when all of it
// lies at y > 0 (y < 0) and it is not thinnest along Y. Body-mounted cells (thin along Y on the
// +-Y faces, or across y = 0) are thus not panels.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/mesh.h"
#include "ncslam/sim/embree_scene.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

// Oriented points with a wing label and a part label per row.
struct TrfeSamples {
  io::PointMatrix points;   // N x 3, metres
  io::PointMatrix normals;  // N x 3, unit, outward
  // +1: on a deployed solar panel of the +Y wing, -1: of the -Y wing, 0: not on a panel.
  std::vector<std::int8_t> wing;
  // The SpacecraftPart of the triangle each row was sampled on; -1 where it is not known (a
  // model from a mesh file, an outlier of the sensor model).
  std::vector<std::int8_t> part;

  int size() const { return static_cast<int>(points.rows()); }
  // The rows `indices` (repetitions allowed), in that order.
  TrfeSamples Rows(const std::vector<int>& indices) const;
};

struct TrfeShapeOptions {
  int num_samples = 8192;           // area-uniform samples, before hidden ones are dropped
  bool remove_hidden = true;        // drop samples that no outside ray reaches
  int hidden_test_rays = 32;        // rays per sample over its outward hemisphere
  double ray_offset = 1e-4;         // ray origins lifted along the normal, in model radii
  std::uint64_t sampling_seed = 0;  // seed of the sample positions and hidden-test rays
  // Keep the back sides that are reachable from outside too (only with remove_hidden; see
  // above). Their tests draw their own rays, so the front samples do not depend on it.
  bool back_faces = false;
};

struct TrfeShape {
  std::string name;
  ShapeCategory category = ShapeCategory::kNoSymmetry;
  TrfeSamples samples;  // body frame (TRF)
  double radius = 0.0;  // largest vertex distance from the TRF origin, metres
  // Area-weighted centroid of the panels of the +Y wing ([0]) and the -Y wing ([1]); zero when
  // the wing is absent.
  std::array<Eigen::Vector3d, 2> panel_centroids{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::vector<SE3> symmetries;               // T_trf_trfsym, identity first
  std::shared_ptr<const EmbreeScene> scene;  // the mesh, body frame
  int num_hidden = 0;                        // samples dropped by remove_hidden
  int num_back_faces = 0;                    // rows added by back_faces
};

// From MakeRandomSpacecraft(category, seed).
TrfeShape MakeTrfeShape(ShapeCategory category, unsigned seed, const TrfeShapeOptions& options);
// From any model (e.g. MakeProceduralModel("hubble")), labelled with `category`. Throws
// std::invalid_argument for an invalid model, a model without area or with nothing visible, or
// bad options.
TrfeShape MakeTrfeShape(const SpacecraftModel& model, ShapeCategory category,
                        const TrfeShapeOptions& options);

}  // namespace ncslam::sim
