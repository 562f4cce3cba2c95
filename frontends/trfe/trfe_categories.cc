#include "ncslam/frontends/trfe/trfe_categories.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncslam/core/se3.h"

namespace ncslam::trfe {

std::string CategoryName(int category) {
  switch (category) {
    case kNoSymmetry:
      return "nosym";
    case kTwoFold:
      return "twofold";
    case kAxial:
      return "axial";
    case kSquare:
      return "square";
  }
  throw std::out_of_range("TRFE: unknown shape category " + std::to_string(category));
}

std::vector<Eigen::Quaterniond> CategorySymmetries(int category) {
  CategoryName(category);  // validates
  std::vector<Eigen::Quaterniond> out = {Eigen::Quaterniond::Identity()};
  if (category == kTwoFold) {
    for (const Eigen::Vector3d axis :
         {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
      out.emplace_back(Eigen::AngleAxisd(M_PI, axis));
    }
  }
  if (category == kSquare) {
    // The eight rotations of a square prism along X (as sim::SquarePrismSymmetries).
    out.clear();
    for (int flip = 0; flip < 2; ++flip) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Quaterniond spin(Eigen::AngleAxisd(M_PI / 2 * k, Eigen::Vector3d::UnitX()));
        out.push_back(flip ? Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())) *
                                 spin
                           : spin);
      }
    }
  }
  return out;
}

double CategoryRotationError(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                             int category) {
  if (IsAxial(category)) {
    const Eigen::Vector3d a = R_pred.col(0), b = R_true.col(0);
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }
  double best = M_PI;
  for (const Eigen::Quaterniond& s : CategorySymmetries(category)) {
    best = std::min(best, RotationGeodesicDistance(Eigen::Quaterniond(R_pred),
                                                   Eigen::Quaterniond(R_true * s.matrix())));
  }
  return best;
}

double LineRotationError(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                         int category) {
  if (IsAxial(category)) {
    const double e = CategoryRotationError(R_pred, R_true, category);
    return std::min(e, M_PI - e);
  }
  // A square prism's answers already hold both directions of every axis.
  if (category == kSquare) return CategoryRotationError(R_pred, R_true, kSquare);
  return CategoryRotationError(R_pred, R_true, kTwoFold);
}

std::array<int, 3> ReversedAxes(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_true,
                                int category) {
  std::array<int, 3> out;
  for (int axis = 0; axis < 3; ++axis) out[axis] = DefinesDirection(category, axis) ? 0 : -1;
  if (IsAxial(category)) {
    out[0] = R_pred.col(0).dot(R_true.col(0)) < 0.0 ? 1 : 0;
    return out;
  }
  if (out == std::array<int, 3>{-1, -1, -1}) return out;  // no direction to get wrong
  // The half turn h (index 0: none, 1 + k: about axis k) of the nearest R_true * s * h.
  double best = 4.0 * M_PI;
  int best_turn = 0;
  for (const Eigen::Quaterniond& s : CategorySymmetries(category)) {
    for (int turn = 0; turn < 4; ++turn) {
      Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
      if (turn > 0) h = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(turn - 1)).toRotationMatrix();
      const double d = RotationGeodesicDistance(Eigen::Quaterniond(R_pred),
                                                Eigen::Quaterniond(R_true * s.matrix() * h));
      if (d < best - 1e-12) best = d, best_turn = turn;
    }
  }
  // A half turn about axis k reverses the two other axes.
  for (int axis = 0; axis < 3; ++axis) {
    if (out[axis] == 0 && best_turn > 0 && axis != best_turn - 1) out[axis] = 1;
  }
  return out;
}

}  // namespace ncslam::trfe
