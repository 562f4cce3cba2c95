#include "ncslam/frontends/trfe/trfe_views.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "ncslam/frontends/trfe/trfe_categories.h"

namespace ncslam::trfe {
namespace {

Eigen::Vector3d DominantDirection(const Eigen::Matrix3d& scatter) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  return solver.eigenvectors().col(2);  // eigenvalues ascend
}

// The sum of side * strength over the views, side = which way the answer's axis points along
// `line`.
double Vote(const std::vector<TrfeView>& views, int axis, const Eigen::Vector3d& line, bool open) {
  double vote = 0.0;
  for (const TrfeView& v : views) {
    const Eigen::Matrix3d& R = open ? *v.R_open : v.R_cloud_trf;
    const double side = R.col(axis).dot(line) < 0 ? -1.0 : 1.0;
    vote += side * (open ? v.open_strength[axis] : v.direction_strength[axis]);
  }
  return vote;
}

}  // namespace

TrfeCombinedView CombineViews(const std::vector<TrfeView>& views, int category) {
  if (views.empty()) throw std::invalid_argument("CombineViews: no views");
  bool open_answers = true;
  for (const TrfeView& v : views) open_answers = open_answers && v.R_open.has_value();
  TrfeCombinedView out;
  Eigen::Matrix3d axes;
  // A square prism's Y may come as any of the first view's Y and Z lines: each view's Y is taken
  // as whichever of its own Y and Z lies nearer the first view's Y before the lines are averaged.
  std::vector<TrfeView> snapped;
  if (category == kSquare) {
    snapped = views;
    const Eigen::Vector3d y0 = views.front().R_cloud_trf.col(1);
    for (TrfeView& v : snapped) {
      Eigen::Matrix3d& R = v.R_cloud_trf;
      if (std::abs(R.col(2).dot(y0)) > std::abs(R.col(1).dot(y0))) {
        const Eigen::Vector3d y = R.col(1);
        R.col(1) = R.col(2);
        R.col(2) = -y;  // a quarter turn about X: still a rotation
      }
    }
  }
  const std::vector<TrfeView>& used = category == kSquare ? snapped : views;
  for (int axis = 0; axis < 2; ++axis) {
    // An axial category leaves Y's line open too.
    const bool open_line = open_answers && axis == 1 && IsAxial(category);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const TrfeView& v : used) {
      const Eigen::Vector3d a = (open_line ? *v.R_open : v.R_cloud_trf).col(axis);
      scatter += a * a.transpose();
    }
    if (axis == 1) {  // Y's line orthogonal to the chosen X
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axes.col(0) * axes.col(0).transpose();
      scatter = P * scatter * P;
    }
    Eigen::Vector3d line = DominantDirection(scatter);
    if (axis == 1) {
      line -= line.dot(axes.col(0)) * axes.col(0);
      // Every Y along X (degenerate answers): any line orthogonal to X.
      line = line.norm() > 1e-9 ? line.normalized() : Eigen::Vector3d(axes.col(0).unitOrthogonal());
    }
    const double vote = Vote(used, axis, line, false);
    const bool defined = DefinesDirection(category, axis);
    const double open_vote = !defined && open_answers ? Vote(used, axis, line, true) : 0.0;
    double side = used.front().R_cloud_trf.col(axis).dot(line) < 0 ? -1.0 : 1.0;
    if (defined && vote != 0.0) side = vote < 0 ? -1.0 : 1.0;
    if (!defined && open_vote != 0.0) side = open_vote < 0 ? -1.0 : 1.0;
    axes.col(axis) = side * line;
    out.direction_probability[axis] = 1.0 / (1.0 + std::exp(-std::abs(vote) / double(used.size())));
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  out.R_cloud_trf = axes;
  return out;
}

}  // namespace ncslam::trfe
