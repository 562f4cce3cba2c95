#include "frontends/trfe/trfe_views.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "frontends/trfe/trfe_categories.h"

namespace ncslam::trfe {
namespace {

Eigen::Vector3d DominantDirection(const Eigen::Matrix3d& scatter) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  return solver.eigenvectors().col(2);  // eigenvalues ascend
}

}  // namespace

TrfeCombinedView CombineViews(const std::vector<TrfeView>& views, int category) {
  if (views.empty()) throw std::invalid_argument("CombineViews: no views");
  TrfeCombinedView out;
  Eigen::Matrix3d axes;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const TrfeView& v : views) {
      const Eigen::Vector3d a = v.R_cloud_trf.col(axis);
      scatter += a * a.transpose();
    }
    if (axis == 1) {  // Y's line orthogonal to the chosen X
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axes.col(0) * axes.col(0).transpose();
      scatter = P * scatter * P;
    }
    Eigen::Vector3d line = DominantDirection(scatter);
    if (axis == 1) line = (line - line.dot(axes.col(0)) * axes.col(0)).normalized();
    double vote = 0.0;
    for (const TrfeView& v : views) {
      const double side = v.R_cloud_trf.col(axis).dot(line) < 0 ? -1.0 : 1.0;
      vote += side * v.direction_strength[axis];
    }
    const double first_side = views.front().R_cloud_trf.col(axis).dot(line) < 0 ? -1.0 : 1.0;
    const double side =
        DefinesDirection(category, axis) && vote != 0.0 ? (vote < 0 ? -1.0 : 1.0) : first_side;
    axes.col(axis) = side * line;
    out.direction_probability[axis] =
        1.0 / (1.0 + std::exp(-std::abs(vote) / double(views.size())));
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  out.R_cloud_trf = axes;
  return out;
}

}  // namespace ncslam::trfe
