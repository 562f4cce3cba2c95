#include "ncslam/factors/sdf_cell_cost.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace ncslam::factors {
namespace {

class SdfCellCost : public ceres::SizedCostFunction<1, 4, 3, 1, 1, 1, 1, 1, 1, 1, 1> {
 public:
  explicit SdfCellCost(const SdfCellResidual& residual) : residual_(residual) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* q_cam_obj = parameters[0];
    const double* t_cam_obj = parameters[1];
    const double* const* s = parameters + 2;
    const Eigen::Vector3d u = residual_.CellPoint(q_cam_obj, t_cam_obj);
    residuals[0] = residual_.Value(u, s);
    if (jacobians == nullptr) return true;

    // The trilinear weights w_c (J_r_s_c) and d r / d u = sum_c s_c d w_c / d u together.
    const Eigen::Vector3d one_minus_u = Eigen::Vector3d::Ones() - u;
    Eigen::Vector3d J_r_u = Eigen::Vector3d::Zero();
    for (int c = 0; c < kCellCorners; ++c) {
      const bool dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      const double fx = dx ? u.x() : one_minus_u.x();
      const double fy = dy ? u.y() : one_minus_u.y();
      const double fz = dz ? u.z() : one_minus_u.z();
      const double value = s[c][0];
      const double fyz = fy * fz;
      J_r_u.x() += dx ? value * fyz : -value * fyz;
      J_r_u.y() += dy ? value * fx * fz : -value * fx * fz;
      J_r_u.z() += dz ? value * fx * fy : -value * fx * fy;
      if (jacobians[2 + c] != nullptr) jacobians[2 + c][0] = fx * fyz;
    }
    if (jacobians[0] == nullptr && jacobians[1] == nullptr) return true;

    const Eigen::Vector3d g = J_r_u / residual_.voxel_size;  // J_r_x_obj
    const QuatMap<double> q(q_cam_obj);
    if (jacobians[1] != nullptr) {
      // x_obj = M(q) (p_cam - t) with M^T g = q * g (Eigen's formula, see the header).
      Eigen::Map<Eigen::Vector3d> J_r_t(jacobians[1]);
      J_r_t = -(q * g);
    }
    if (jacobians[0] != nullptr) {
      const Eigen::Vector3d v = q.vec();
      const double w = q.w();
      const Eigen::Vector3d d = residual_.p_cam - Vec3Map<double>(t_cam_obj);
      Eigen::Map<Eigen::Vector3d> J_r_v(jacobians[0]);  // x, y, z of J_r_q
      J_r_v = 2.0 * (w * g.cross(d) + v.dot(d) * g + g.dot(v) * d - 2.0 * g.dot(d) * v);
      jacobians[0][3] = -2.0 * g.dot(v.cross(d));
    }
    return true;
  }

 private:
  SdfCellResidual residual_;
};

}  // namespace

double SdfCellResidualValue(const SdfCellResidual& residual, const Eigen::Quaterniond& q_cam_obj,
                            const Eigen::Vector3d& t_cam_obj,
                            const std::array<double, kCellCorners>& corner_values) {
  std::array<const double*, kCellCorners> s;
  for (int c = 0; c < kCellCorners; ++c) s[c] = &corner_values[c];
  const Eigen::Quaterniond q = q_cam_obj.normalized();
  return residual.Value(residual.CellPoint(q.coeffs().data(), t_cam_obj.data()), s);
}

std::unique_ptr<ceres::CostFunction> MakeSdfCellCost(const SdfCellResidual& residual) {
  return std::make_unique<SdfCellCost>(residual);
}

std::unique_ptr<ceres::CostFunction> MakeSdfCellAutoDiffCost(const SdfCellResidual& residual) {
  return std::make_unique<
      ceres::AutoDiffCostFunction<SdfCellResidual, 1, 4, 3, 1, 1, 1, 1, 1, 1, 1, 1>>(
      new SdfCellResidual(residual));  // Ceres owns the functor
}

std::vector<Key> SdfCellKeys(Key pose, const std::array<Key, kCellCorners>& sdf_corners) {
  std::vector<Key> keys;
  keys.reserve(1 + kCellCorners);
  keys.push_back(pose);
  keys.insert(keys.end(), sdf_corners.begin(), sdf_corners.end());
  return keys;
}

void ValidateSdfCellResidual(const SdfCellResidual& residual, const std::string& type_name) {
  if (!residual.p_cam.allFinite()) {
    throw std::invalid_argument(type_name + ": the camera-frame point is not finite");
  }
  if (!(residual.voxel_size > 0.0) || !std::isfinite(residual.voxel_size)) {
    throw std::invalid_argument(type_name + ": voxel size " + std::to_string(residual.voxel_size) +
                                " must be positive and finite");
  }
  if (!std::isfinite(residual.label)) {
    throw std::invalid_argument(type_name + ": the distance label is not finite");
  }
}

SdfCellResidual MakeSdfCellResidual(const Eigen::Vector3d& p_cam, const Eigen::Vector3i& cell_base,
                                    double voxel_size, double label, const std::string& type_name) {
  SdfCellResidual residual;
  residual.p_cam = p_cam;
  residual.cell_base = cell_base;
  residual.voxel_size = voxel_size;
  residual.label = label;
  ValidateSdfCellResidual(residual, type_name);
  return residual;
}

}  // namespace ncslam::factors
