// The shape categories TRFE-Net tells apart (paper Fig. 6) and the answers each accepts. The
// indices match sim::ShapeCategory; every expert regressor serves one category.
//
//   0 nosym    unique X and Y                          accepted: R
//   1 twofold  X or -X, Y or -Y                        accepted: R * {I, Rx(pi), Ry(pi), Rz(pi)}
//   2 axial    X defined, Y anywhere in the plane _|_ X accepted: R * Rx(theta), any theta
//   3 square   a square prism along X (CubeSats): X or -X, Y any of +-Y, +-Z
//                                                      accepted: R * {Rx(k pi/2), Rz(pi) Rx(k
//                                                      pi/2)}
//
// Networks trained before the square category have three classifier outputs; they never predict
// it (the category count is read from the weights).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace ncslam::trfe {

inline constexpr int kNumCategories = 4;
inline constexpr int kNoSymmetry = 0, kTwoFold = 1, kAxial = 2, kSquare = 3;

// "nosym", "twofold", "axial", "square"; throws std::out_of_range for another index.
std::string CategoryName(int category);

// The discrete accepted rotations R_trf_trfsym of a category, identity first ({I} for axial,
// whose continuous freedom about X is flagged by IsAxial).
std::vector<Eigen::Quaterniond> CategorySymmetries(int category);
inline bool IsAxial(int category) { return category == kAxial; }

// Whether the category defines which way body axis `axis` (0: X, 1: Y, 2: Z) points: nosym
// all, axial X only, twofold and square none (X or -X, Y or -Y are accepted). The direction head is
// trained and scored on these axes only.
inline bool DefinesDirection(int category, int axis) {
  return category == kNoSymmetry || (category == kAxial && axis == 0);
}

// The rotation error (radians) of R_pred against R_true, minimised over the category's
// accepted answers; for the axial category it is the angle between the predicted and true X.
double CategoryRotationError(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                             int category);

// The rotation error up to the directions of the axes: CategoryRotationError minimised also
// over X -> -X and Y -> -Y (the two-fold answers); for the axial category the angle between the
// lines of X. What the error would be with every direction decision right: the part of an
// error that is the regressed lines' own.
double LineRotationError(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                         int category);

// Which of the body axes the category defines point the wrong way in R_pred: for each of X, Y,
// Z, 1 reversed, 0 right, -1 where the category does not define the axis's direction
// (DefinesDirection). The prediction is compared with the accepted answer and the half turn
// (none, or about X, Y or Z: what reverses two axes) nearest it, so that an error is read as
// "these axes reversed" on top of a line error; an axial answer's X is reversed when it lies
// more than 90 degrees from the true X. For the per-cloud listing of `trfe eval`.
std::array<int, 3> ReversedAxes(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                                int category);

}  // namespace ncslam::trfe
