// A library of procedural spacecraft, each built in its body frame by the TRF convention
// (+X payload / boresight, +Y solar-wing axis, origin at the surface centroid; metres) with its
// symmetry candidates:
//
//   cubesat_1u, cubesat_3u, cubesat_6u   CubeSats with body-mounted cells (strongly symmetric)
//   cubesat_3u_panels                    3U with two deployed panels along +-Y
//   hubble                               Hubble-like telescope: tube, aperture door, two wings,
//                                        two high-gain antennas on booms (thin structures)
//   gaofen                               Gaofen-like Earth observer: gold-MLI box bus, one large
//                                        wing along +Y, camera payload along +X, dish on -Z
//   random_<category>_<seed>             a random spacecraft of a shape category (below)
//
// The random generator is what the TRFE training data reuses: per shape category it draws a bus
// shape, wings (count, panels per wing, sizes) and payloads, all deterministic from the seed.
#pragma once

#include <string>
#include <vector>

#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

enum class ShapeCategory {
  kNoSymmetry,  // unique X and Y
  kTwoFold,     // X or -X, Y or -Y accepted (symmetries {I, Rx180, Ry180, Rz180})
  kAxial,       // X defined, Y anywhere in the plane orthogonal to X (sampled every degree)
  kSquare,      // a square prism along X (CubeSats): X or -X, Y any of +-Y, +-Z (8 answers)
};

std::string ShapeCategoryName(ShapeCategory category);  // "nosym", "twofold", "axial", "square"
// Every category, in index order.
std::vector<ShapeCategory> AllShapeCategories();

struct CubeSatSpec {
  int units = 3;  // 1, 3 or 6
  bool deployable_panels = false;
};

SpacecraftModel MakeCubeSat(const CubeSatSpec& spec);
SpacecraftModel MakeHubbleLike();
SpacecraftModel MakeGaofenLike();
SpacecraftModel MakeRandomSpacecraft(ShapeCategory category, unsigned seed);
// The shape families of MakeRandomSpacecraft (SpacecraftModel::family), by category:
//   nosym    telescope (a third of the seeds), box_bus, hex_bus (a box or hexagonal-prism bus
//            with one wing or two unequal ones, a payload on +X and a dish on -Z)
//   twofold  box_bus, hex_bus (two equal wings), bare_box (no wings, a box bus only)
//   axial    cylinder (a docking ring at +X, sometimes an engine bell at -X)
//   square   square_prism (longer along X than across), square_slab (shorter along X)
// A family can be held out of the training data (trfe train --hold-out-family) and scored
// alone (trfe eval --family).
std::vector<std::string> RandomSpacecraftFamilies();
// Those of one category, in the order above.
std::vector<std::string> RandomSpacecraftFamilies(ShapeCategory category);
// Whether MakeRandomSpacecraft(category, seed) is a telescope (tube, aperture door, wings): a
// third of the `nosym` seeds (seed % 3 == 0), no other category.
bool IsRandomTelescope(ShapeCategory category, unsigned seed);

// The built-in names above (random ones as a pattern); MakeProceduralModel throws
// std::invalid_argument for an unknown name, listing the valid ones.
std::vector<std::string> ProceduralModelNames();
SpacecraftModel MakeProceduralModel(const std::string& name);

}  // namespace ncslam::sim
