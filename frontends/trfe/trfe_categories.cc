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

}  // namespace ncslam::trfe
