#include "ncslam/sim/procedural_spacecraft.h"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "ncslam/sim/mesh_builder.h"

namespace ncslam::sim {
namespace {

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(),
                      kZ = Eigen::Vector3d::UnitZ();

SE3 At(const Eigen::Vector3d& t) { return SE3(Eigen::Quaterniond::Identity(), t); }
SE3 At(const Eigen::Vector3d& t, const Eigen::Vector3d& axis, double angle) {
  return SE3(SO3Exp(angle * axis), t);
}

// A wing of `panels` panels along direction +Y (sign = +1) or -Y, in the XY plane (normal Z),
// starting `root` metres from the X axis at abscissa x, with a yoke (bare-metal rod) from the
// bus.
void AddWing(MeshBuilder& b, double sign, double root, double yoke, int panels,
             const Eigen::Vector2d& panel_size, int cells, int metal, double x = 0.0) {
  // The yoke runs along Y: a cylinder built along X, turned by +-90 degrees about Z.
  b.AddCylinder(At(Eigen::Vector3d(x, sign * root, 0), kZ, sign * M_PI / 2), 0.03, yoke, 8, metal);
  const double gap = 0.05;
  const SpacecraftPart before = b.part();
  b.SetPart(SpacecraftPart::kSolarPanel);
  for (int p = 0; p < panels; ++p) {
    const double y = root + yoke + (p + 0.5) * panel_size.y() + p * gap;
    b.AddBox(At(Eigen::Vector3d(x, sign * y, 0)),
             Eigen::Vector3d(panel_size.x(), panel_size.y(), 0.03), cells);
  }
  b.SetPart(before);
}

// Adds what `add` builds as `part`, then goes back to the body.
template <typename Add>
void AddPart(MeshBuilder& b, SpacecraftPart part, const Add& add) {
  b.SetPart(part);
  add();
  b.SetPart(SpacecraftPart::kBody);
}

}  // namespace

std::string ShapeCategoryName(ShapeCategory category) {
  switch (category) {
    case ShapeCategory::kNoSymmetry:
      return "nosym";
    case ShapeCategory::kTwoFold:
      return "twofold";
    case ShapeCategory::kAxial:
      return "axial";
    case ShapeCategory::kSquare:
      return "square";
  }
  return "unknown";
}

std::vector<ShapeCategory> AllShapeCategories() {
  return {ShapeCategory::kNoSymmetry, ShapeCategory::kTwoFold, ShapeCategory::kAxial,
          ShapeCategory::kSquare};
}

SpacecraftModel MakeCubeSat(const CubeSatSpec& spec) {
  Eigen::Vector3d size;  // X is the long axis
  if (spec.units == 1) {
    size = {0.1135, 0.1, 0.1};
  } else if (spec.units == 3) {
    size = {0.3405, 0.1, 0.1};
  } else if (spec.units == 6) {
    size = {0.366, 0.226, 0.1};
  } else {
    throw std::invalid_argument("MakeCubeSat: units must be 1, 3 or 6, not " +
                                std::to_string(spec.units));
  }
  MeshBuilder b;
  const int metal = b.AddMaterial(Material::Of(SurfaceKind::kBareMetal));
  const int cells = b.AddMaterial(Material::Of(SurfaceKind::kSolarCell));
  const int black = b.AddMaterial(Material::Of(SurfaceKind::kBlack));
  b.AddBox(SE3(), size, black);
  // Body-mounted cells: thin plates on the four long faces, inset from the rails.
  const double rail = 0.0085, t = 0.002;
  for (int axis : {1, 2}) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero(), plate = size;
      centre[axis] = sign * (0.5 * size[axis] + 0.5 * t);
      plate[axis] = t;
      const int other = axis == 1 ? 2 : 1;
      plate[other] -= 2 * rail;
      plate[0] -= 2 * rail;
      b.AddBox(At(centre), plate, cells);
    }
  }
  // Rails along the four long edges and end plates.
  for (double sy : {1.0, -1.0}) {
    for (double sz : {1.0, -1.0}) {
      b.AddBox(At(Eigen::Vector3d(0, sy * (0.5 * size.y() - 0.5 * rail + 0.001),
                                  sz * (0.5 * size.z() - 0.5 * rail + 0.001))),
               Eigen::Vector3d(size.x() + 0.013, rail, rail), metal);
    }
  }
  for (double sx : {1.0, -1.0}) {
    b.AddBox(At(Eigen::Vector3d(sx * (0.5 * size.x() + 0.001), 0, 0)),
             Eigen::Vector3d(0.002, size.y() - 2 * rail, size.z() - 2 * rail), metal);
  }
  std::vector<SE3> symmetries;
  if (spec.deployable_panels) {
    // Two panels hinged at the +-Y long edges, deployed flat in the XY plane.
    b.SetPart(SpacecraftPart::kSolarPanel);
    for (double sign : {1.0, -1.0}) {
      b.AddBox(At(Eigen::Vector3d(0, sign * (0.5 * size.y() + 0.005 + 0.5 * 0.2), 0)),
               Eigen::Vector3d(size.x() - 0.01, 0.2, 0.003), cells);
    }
    b.SetPart(SpacecraftPart::kBody);
    symmetries = TwoFoldSymmetries();
  } else if (spec.units == 6) {
    symmetries = TwoFoldSymmetries();
  } else {
    symmetries = SquarePrismSymmetries();
  }
  std::string name = "cubesat_" + std::to_string(spec.units) + "u";
  if (spec.deployable_panels) name += "_panels";
  return b.Build(name, symmetries);
}

SpacecraftModel MakeHubbleLike() {
  MeshBuilder b;
  const int silver = b.AddMaterial(Material::Of(SurfaceKind::kSilverMli));
  const int white = b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint));
  const int metal = b.AddMaterial(Material::Of(SurfaceKind::kBareMetal));
  const int cells = b.AddMaterial(Material::Of(SurfaceKind::kSolarCell));
  const int black = b.AddMaterial(Material::Of(SurfaceKind::kBlack));
  // Aft shroud (x in [-6.6, -2.6]) and forward tube (x in [-2.6, 6.6]), aperture at +X.
  AddPart(b, SpacecraftPart::kAftEnd,
          [&] { b.AddCylinder(At(Eigen::Vector3d(-6.6, 0, 0)), 2.2, 4.0, 48, white); });
  b.AddCylinder(At(Eigen::Vector3d(-2.6, 0, 0)), 2.1, 9.2, 48, silver, false, false);
  AddPart(b, SpacecraftPart::kAperture, [&] {
    b.AddCylinder(At(Eigen::Vector3d(-2.0, 0, 0)), 2.0, 8.55, 48, black, true, false);  // baffle
  });
  // Aperture door hinged at the +Z rim, opened to 100 degrees.
  AddPart(b, SpacecraftPart::kApertureDoor, [&] {
    b.AddCylinder(
        At(Eigen::Vector3d(6.6, 0, 2.1), kY, -(M_PI / 2 + 0.17)) * At(Eigen::Vector3d(0, 0, -2.1)),
        2.1, 0.12, 48, white);
  });
  // Two wings along +-Y at the aft end, on masts from the shroud.
  for (double sign : {1.0, -1.0}) {
    AddWing(b, sign, 2.2, 0.6, 1, Eigen::Vector2d(2.5, 12.0), cells, metal, -4.6);
  }
  // High-gain antennas on booms along +-Z, dishes facing +X.
  b.SetPart(SpacecraftPart::kAntenna);
  for (double sign : {1.0, -1.0}) {
    b.AddCylinder(At(Eigen::Vector3d(-1.0, 0, sign * 2.1), kY, -sign * M_PI / 2), 0.06, 3.0, 8,
                  metal);
    b.AddDish(At(Eigen::Vector3d(-1.0, 0, sign * 5.2)), 0.6, 0.25, 24, 3, white);
  }
  return b.Build("hubble", {SE3()});
}

SpacecraftModel MakeGaofenLike() {
  MeshBuilder b;
  const int gold = b.AddMaterial(Material::Of(SurfaceKind::kGoldMli));
  const int white = b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint));
  const int metal = b.AddMaterial(Material::Of(SurfaceKind::kBareMetal));
  const int cells = b.AddMaterial(Material::Of(SurfaceKind::kSolarCell));
  const int black = b.AddMaterial(Material::Of(SurfaceKind::kBlack));
  const Eigen::Vector3d bus(1.8, 2.0, 2.2);
  b.AddBox(SE3(), bus, gold);
  b.AddBox(At(Eigen::Vector3d(0, 0, 1.11)), Eigen::Vector3d(1.7, 1.9, 0.02), white);  // radiator
  // Camera payload along +X: barrel, sunshade, black aperture.
  AddPart(b, SpacecraftPart::kPayload, [&] {
    b.AddCylinder(At(Eigen::Vector3d(0.9, 0.2, 0.3)), 0.45, 1.1, 32, white);
    b.AddCylinder(At(Eigen::Vector3d(2.0, 0.2, 0.3)), 0.5, 0.35, 32, metal, false, false);
  });
  AddPart(b, SpacecraftPart::kAperture,
          [&] { b.AddCylinder(At(Eigen::Vector3d(2.0, 0.2, 0.3)), 0.4, 0.02, 32, black); });
  // Star trackers on the -Y/+Z edge.
  b.AddBox(At(Eigen::Vector3d(-0.5, -0.9, 1.2), kX, 0.5), Eigen::Vector3d(0.2, 0.2, 0.3), black);
  b.AddBox(At(Eigen::Vector3d(0.3, -0.9, 1.2), kX, 0.5), Eigen::Vector3d(0.2, 0.2, 0.3), black);
  // One large wing along +Y: three panels.
  AddWing(b, 1.0, 1.0, 1.0, 3, Eigen::Vector2d(1.6, 2.2), cells, metal);
  // Data-downlink dish on -Z, facing -Z.
  b.SetPart(SpacecraftPart::kAntenna);
  b.AddCylinder(At(Eigen::Vector3d(-0.4, -0.4, -1.1), kY, M_PI / 2), 0.05, 0.5, 8, metal);
  b.AddDish(At(Eigen::Vector3d(-0.4, -0.4, -1.6), kY, M_PI / 2), 0.45, 0.15, 24, 3, white);
  return b.Build("gaofen", {SE3()});
}

std::vector<std::string> RandomSpacecraftFamilies(ShapeCategory category) {
  switch (category) {
    case ShapeCategory::kNoSymmetry:
      return {"telescope", "box_bus", "hex_bus"};
    case ShapeCategory::kTwoFold:
      return {"box_bus", "hex_bus", "bare_box"};
    case ShapeCategory::kAxial:
      return {"cylinder"};
    case ShapeCategory::kSquare:
      return {"square_prism", "square_slab"};
  }
  return {};
}

std::vector<std::string> RandomSpacecraftFamilies() {
  std::vector<std::string> all;
  for (ShapeCategory category : AllShapeCategories()) {
    for (const std::string& family : RandomSpacecraftFamilies(category)) {
      if (std::find(all.begin(), all.end(), family) == all.end()) all.push_back(family);
    }
  }
  return all;
}

bool IsRandomTelescope(ShapeCategory category, unsigned seed) {
  return category == ShapeCategory::kNoSymmetry && seed % 3 == 0;
}

SpacecraftModel MakeRandomSpacecraft(ShapeCategory category, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto range = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  MeshBuilder b;
  const SurfaceKind skins[] = {SurfaceKind::kGoldMli, SurfaceKind::kSilverMli,
                               SurfaceKind::kWhitePaint, SurfaceKind::kBareMetal};
  const int skin = b.AddMaterial(Material::Of(skins[rng() % 4]));
  const int white = b.AddMaterial(Material::Of(SurfaceKind::kWhitePaint));
  const int metal = b.AddMaterial(Material::Of(SurfaceKind::kBareMetal));
  const int cells = b.AddMaterial(Material::Of(SurfaceKind::kSolarCell));
  const int black = b.AddMaterial(Material::Of(SurfaceKind::kBlack));
  const std::string name = "random_" + ShapeCategoryName(category) + "_" + std::to_string(seed);
  const auto build = [&](const char* family, const std::vector<SE3>& symmetries) {
    SpacecraftModel model = b.Build(name, symmetries);
    model.family = family;
    return model;
  };

  if (category == ShapeCategory::kSquare) {
    // A CubeSat-like square prism along X: rails on the four long edges, the same body-mounted
    // cells on the four long faces and end plates, so that the eight rotations of the square
    // prism map it onto itself. Long (2U-4U-like) or, one in five, a flat slab whose X is the
    // short axis; never near a cube (whose symmetry is larger).
    const double side = range(0.1, 1.2);
    const double ratio = u(rng) < 0.8 ? range(1.3, 4.0) : range(0.3, 0.75);
    const Eigen::Vector3d size(ratio * side, side, side);
    b.AddBox(SE3(), size, u(rng) < 0.5 ? black : skin);
    const double rail = range(0.05, 0.1) * side, t = 0.02 * side;
    const bool body_cells = u(rng) < 0.8;
    for (int axis : {1, 2}) {
      for (double sign : {1.0, -1.0}) {
        if (!body_cells) break;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero(), plate = size;
        centre[axis] = sign * (0.5 * size[axis] + 0.5 * t);
        plate[axis] = t;
        plate[axis == 1 ? 2 : 1] -= 2 * rail;
        plate[0] -= 2 * rail;
        b.AddBox(At(centre), plate, cells);
      }
    }
    for (double sy : {1.0, -1.0}) {
      for (double sz : {1.0, -1.0}) {
        b.AddBox(At(Eigen::Vector3d(0, sy * (0.5 * size.y() - 0.4 * rail),
                                    sz * (0.5 * size.z() - 0.4 * rail))),
                 Eigen::Vector3d(size.x() + 0.1 * side, rail, rail), metal);
      }
    }
    for (double sx : {1.0, -1.0}) {
      b.AddBox(At(Eigen::Vector3d(sx * (0.5 * size.x() + 0.01 * side), 0, 0)),
               Eigen::Vector3d(0.02 * side, size.y() - 2 * rail, size.z() - 2 * rail), metal);
    }
    return build(ratio > 1.0 ? "square_prism" : "square_slab", SquarePrismSymmetries());
  }

  if (IsRandomTelescope(category, seed)) {
    // A telescope (Hubble-like; a third of the nosym shapes, by seed so that the others keep
    // their draws): an open tube along X with its aperture at +X, the aperture door hinged at
    // the +Z rim (what tells +Z, hence Y, apart), an aft shroud, two wings along +-Y (equal or
    // not), sometimes high-gain antennas on booms along +-Z and, sometimes, a docking fixture
    // (a neck and a ring) on the aft bulkhead. The proportions span those of real telescopes:
    // up to 8 radii long (Hubble: 6.3), an aft shroud up to 1.45 times the tube's radius
    // (Hubble: 1.4), wings up to 6.5 radii long (Hubble: 5.8) mounted anywhere along the tube
    // (Hubble's are near the middle): where the wings sit must not tell the aperture's end (a
    // network trained on wings always near the aft end took it for its cue and reversed a
    // Hubble whose wings are a little forward of the middle); the open tube and its door must.
    const double radius = range(0.5, 2.2), length = range(2.5, 8.0) * radius;
    const double x0 = -0.5 * length, x1 = 0.5 * length;
    const double aft = range(0.2, 0.4) * length;
    const double shroud = range(1.0, 1.45) * radius;
    AddPart(b, SpacecraftPart::kAftEnd,
            [&] { b.AddCylinder(At(Eigen::Vector3d(x0, 0, 0)), shroud, aft, 48, white); });
    b.AddCylinder(At(Eigen::Vector3d(x0 + aft, 0, 0)), radius, length - aft, 48, skin, false,
                  false);
    AddPart(b, SpacecraftPart::kAperture, [&] {
      b.AddCylinder(At(Eigen::Vector3d(x0 + aft + 0.05 * length, 0, 0)), 0.95 * radius,
                    0.9 * (length - aft), 48, black, true, false);  // baffle
    });
    const double door = range(60.0, 120.0) * M_PI / 180.0;
    AddPart(b, SpacecraftPart::kApertureDoor, [&] {
      b.AddCylinder(
          At(Eigen::Vector3d(x1, 0, radius), kY, -(door)) * At(Eigen::Vector3d(0, 0, -radius)),
          radius, 0.05 * radius, 48, white);
    });
    const Eigen::Vector2d panel(range(0.4, 1.2) * aft, range(2.0, 6.5) * radius);
    // One draw, as before, uniform over the span that keeps the panels on the tube (it was
    // x0 + (0.3..0.7) * aft, always aft).
    const double wing_x = x0 + 0.5 * panel.x() + range(0.0, 1.0) * (length - panel.x());
    const double yoke = range(0.1, 0.4) * radius;
    const int panels = 1 + static_cast<int>(rng() % 2);
    AddWing(b, 1.0, radius, yoke, panels, panel, cells, metal, wing_x);
    const bool equal = u(rng) < 0.7;
    AddWing(b, -1.0, radius, yoke, equal ? panels : std::max(1, panels - 1),
            equal ? panel : Eigen::Vector2d(panel.x(), range(0.5, 1.0) * panel.y()), cells, metal,
            wing_x);
    if (u(rng) < 0.6) {
      const double boom = range(0.8, 1.6) * radius, dish = range(0.15, 0.35) * radius;
      const double ax = range(-0.3, 0.1) * length;
      b.SetPart(SpacecraftPart::kAntenna);
      for (double sign : {1.0, -1.0}) {
        b.AddCylinder(At(Eigen::Vector3d(ax, 0, sign * radius), kY, -sign * M_PI / 2),
                      0.03 * radius, boom, 8, metal);
        b.AddDish(At(Eigen::Vector3d(ax, 0, sign * (radius + boom))), dish, 0.4 * dish, 24, 3,
                  white);
      }
      b.SetPart(SpacecraftPart::kBody);
    }
    if (u(rng) < 0.4) {
      // A docking fixture on the aft bulkhead (Hubble's soft-capture ring): a narrow neck and a
      // ring wider than it, along -X. Drawn last, so the draws above keep their values.
      const double neck = range(0.25, 0.5) * radius, neck_length = range(0.15, 1.5) * radius;
      b.SetPart(SpacecraftPart::kAftEnd);
      b.AddCylinder(At(Eigen::Vector3d(x0 - neck_length, 0, 0)), neck, neck_length, 24, metal);
      b.AddCylinder(At(Eigen::Vector3d(x0 - neck_length - 0.05 * radius, 0, 0)),
                    range(1.3, 1.9) * neck, 0.05 * radius, 24, metal);
      b.SetPart(SpacecraftPart::kBody);
    }
    return build("telescope", {SE3()});
  }

  if (category == ShapeCategory::kAxial) {
    // A cylindrical bus along X; +X told apart from -X by a docking ring or an engine bell.
    const double radius = range(0.5, 1.5), length = range(1.5, 5.0);
    b.AddCylinder(At(Eigen::Vector3d(-0.5 * length, 0, 0)), radius, length, 72, skin);
    const double ring = range(0.1, 0.4);
    AddPart(b, SpacecraftPart::kPayload, [&] {
      b.AddCylinder(At(Eigen::Vector3d(0.5 * length, 0, 0)), 0.6 * radius, ring, 72,
                    metal);  // docking ring at +X
    });
    if (u(rng) < 0.6) {
      AddPart(b, SpacecraftPart::kAftEnd, [&] {
        b.AddDish(At(Eigen::Vector3d(-0.5 * length, 0, 0), kY, M_PI), 0.5 * radius, 0.6 * radius,
                  72, 3, black);  // engine bell at -X
      });
    }
    return build("cylinder", AxialSymmetries(360));
  }

  // A box or hexagonal-prism bus. (The draws keep their order: a seed gives the same shape as
  // before the wingless-box convention below.)
  Eigen::Vector3d bus(range(0.8, 2.5), range(0.8, 2.5), range(0.8, 2.5));
  const bool hexagonal = u(rng) < 0.3;
  const int panels = 1 + static_cast<int>(rng() % 4);
  const Eigen::Vector2d panel(range(0.6, 1.0) * bus.x(), range(0.8, 2.0));
  const double yoke = range(0.2, 1.0);
  // A two-fold hexagonal prism always has its wings: bare, its section is six-fold (Y would be
  // any of three vertex directions, not one of the four two-fold answers).
  const bool wings = category != ShapeCategory::kTwoFold || u(rng) < 0.8 || hexagonal;
  if (!wings) {
    // A bare box has no feature that tells its axes apart but their lengths: its body frame is
    // set by them, Y along the longest edge and X along the second (the principal-axes
    // convention), else X and Y would be an arbitrary pair of the box's axes. The edges are kept
    // at least kBareBoxEdgeRatio apart: a near-cubic box has more than two-fold symmetry.
    constexpr double kBareBoxEdgeRatio = 1.25;
    std::sort(bus.data(), bus.data() + 3);
    bus[1] = std::max(bus[1], kBareBoxEdgeRatio * bus[0]);
    bus[2] = std::max(bus[2], kBareBoxEdgeRatio * bus[1]);
    bus = Eigen::Vector3d(bus[1], bus[2], bus[0]);
  }
  if (hexagonal) {
    b.AddCylinder(At(Eigen::Vector3d(-0.5 * bus.x(), 0, 0)), 0.5 * bus.y(), bus.x(), 6, skin);
  } else {
    b.AddBox(SE3(), bus, skin);
  }
  const double half_y = 0.5 * bus.y();
  if (category == ShapeCategory::kTwoFold) {
    // Two equal wings (or none) and nothing else: the shape is symmetric under D2. A hexagonal
    // prism along X is too (its vertices lie on +-Y).
    if (wings) {
      for (double sign : {1.0, -1.0}) AddWing(b, sign, half_y, yoke, panels, panel, cells, metal);
    }
    return build(!wings ? "bare_box" : hexagonal ? "hex_bus" : "box_bus", TwoFoldSymmetries());
  }
  // No symmetry: one wing along +Y, or two unequal ones, and a payload on +X.
  AddWing(b, 1.0, half_y, yoke, panels, panel, cells, metal);
  if (u(rng) < 0.4) AddWing(b, -1.0, half_y, yoke, std::max(1, panels - 1), panel, cells, metal);
  const double r = range(0.15, 0.35) * std::min(bus.y(), bus.z());
  // (In this order: the draws were once arguments of one call, which GCC evaluates right to
  // left; the seeds keep their shapes.)
  const double payload_length = range(0.3, 1.0);
  const double payload_y = range(-0.2, 0.2) * bus.y();
  AddPart(b, SpacecraftPart::kPayload, [&] {
    b.AddCylinder(At(Eigen::Vector3d(0.5 * bus.x(), payload_y, 0.2 * bus.z())), r, payload_length,
                  24, white);
  });
  const double dish = range(0.3, 0.6);
  AddPart(b, SpacecraftPart::kAntenna, [&] {
    b.AddDish(At(Eigen::Vector3d(0.0, 0.0, -0.5 * bus.z() - 0.3), kY, M_PI / 2), dish, 0.15, 24, 3,
              white);
  });
  return build(hexagonal ? "hex_bus" : "box_bus", {SE3()});
}

std::vector<std::string> ProceduralModelNames() {
  return {"cubesat_1u",
          "cubesat_3u",
          "cubesat_6u",
          "cubesat_3u_panels",
          "hubble",
          "gaofen",
          "random_nosym_<seed>",
          "random_twofold_<seed>",
          "random_axial_<seed>",
          "random_square_<seed>"};
}

SpacecraftModel MakeProceduralModel(const std::string& name) {
  if (name == "cubesat_1u") return MakeCubeSat({1, false});
  if (name == "cubesat_3u") return MakeCubeSat({3, false});
  if (name == "cubesat_6u") return MakeCubeSat({6, false});
  if (name == "cubesat_3u_panels") return MakeCubeSat({3, true});
  if (name == "hubble") return MakeHubbleLike();
  if (name == "gaofen") return MakeGaofenLike();
  for (ShapeCategory c : AllShapeCategories()) {
    const std::string prefix = "random_" + ShapeCategoryName(c) + "_";
    if (name.rfind(prefix, 0) == 0) {
      const std::string digits = name.substr(prefix.size());
      if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos) {
        return MakeRandomSpacecraft(c, static_cast<unsigned>(std::stoul(digits)));
      }
    }
  }
  std::string valid;
  for (const std::string& n : ProceduralModelNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown spacecraft model '" + name + "'; valid: " + valid);
}

}  // namespace ncslam::sim
