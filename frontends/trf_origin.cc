#include "ncslam/frontends/trf_origin.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "ncslam/frontends/trfe/trfe_categories.h"

namespace ncslam {
namespace {

// Each end of an extent drops this fraction of the points (stray returns, mixed pixels).
constexpr double kExtentTrim = 0.005;

}  // namespace

std::array<bool, 3> CentredAxes(int category) {
  std::vector<Eigen::Quaterniond> group = trfe::CategorySymmetries(category);
  // An axial target turns freely about X; the half turn is enough to centre Y and Z.
  if (trfe::IsAxial(category))
    group.emplace_back(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  std::array<bool, 3> centred{};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Quaterniond& g : group) mean += g * e;
    // Along e the group fixes nothing when some answer moves e (the mean of the orbit then lies
    // strictly inside the unit ball, zero for the finite groups here).
    centred[k] = mean.norm() < 0.5 * static_cast<double>(group.size());
  }
  return centred;
}

Eigen::Vector3d SymmetricOrigin(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Matrix3d& R_srf_trf,
                                const std::array<bool, 3>& centred) {
  if (points.empty()) throw std::invalid_argument("SymmetricOrigin: no points");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  return SymmetricOrigin(points, R_srf_trf, centred, centroid);
}

Eigen::Vector3d SymmetricOrigin(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Matrix3d& R_srf_trf,
                                const std::array<bool, 3>& centred,
                                const Eigen::Vector3d& uncentred) {
  if (points.empty()) throw std::invalid_argument("SymmetricOrigin: no points");
  // The origin in body-axis coordinates (about the SRF origin), axis by axis.
  Eigen::Vector3d body = R_srf_trf.transpose() * uncentred;
  std::vector<double> coordinate(points.size());
  for (int k = 0; k < 3; ++k) {
    if (!centred[k]) continue;
    const Eigen::Vector3d axis = R_srf_trf.col(k);
    for (size_t i = 0; i < points.size(); ++i) coordinate[i] = axis.dot(points[i]);
    const auto quantile = [&](double q) {
      const auto nth =
          coordinate.begin() + static_cast<std::ptrdiff_t>(std::floor(q * (coordinate.size() - 1)));
      std::nth_element(coordinate.begin(), nth, coordinate.end());
      return *nth;
    };
    body[k] = 0.5 * (quantile(kExtentTrim) + quantile(1.0 - kExtentTrim));
  }
  return R_srf_trf * body;
}

}  // namespace ncslam
