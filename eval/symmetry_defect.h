// How far a rigid motion is from being a symmetry of a surface: the chamfer distance between the
// mesh and itself moved by S (chamfer.h), in units of the sampling spacing. Two samplings of the
// same surface lie about half a spacing apart, so a symmetry scores about 0.5 or less (the
// generator's tests accept < 0.7), a motion that moves a small part of the surface (an aperture
// door, a small payload) 1-2, one that moves a large part much more. It says how visible the
// difference between an answer and its symmetric twin is: e.g. which way a telescope's wings
// point when only its door tells them (`trfe eval --per-cloud`, docs/TRFE.md).
#pragma once

#include <array>

#include "ncslam/core/se3.h"
#include "ncslam/io/mesh.h"

namespace ncslam::eval {

// The default spacing: the mesh's bounding-box diagonal / 150, at least 2 mm.
double DefaultDefectSpacing(const io::Mesh& mesh);

// chamfer(S * mesh, mesh) / spacing, both sampled every `spacing` metres (at most 200 000
// samples each). Throws std::invalid_argument for a mesh without triangles or a spacing <= 0.
double SymmetryDefect(const io::Mesh& mesh, const SE3& S, double spacing);

// The defects of the half turns about the frame's X, Y and Z axes at DefaultDefectSpacing: how
// visible the difference is between an answer and each of its reversed twins.
std::array<double, 3> HalfTurnDefects(const io::Mesh& mesh);

}  // namespace ncslam::eval
