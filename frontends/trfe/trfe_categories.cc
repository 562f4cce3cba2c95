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
  return CategoryRotationError(R_pred, R_true, kTwoFold);
}

}  // namespace ncslam::trfe
