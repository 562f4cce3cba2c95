#include "ncslam/factors/photometric_factor.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ncslam {
namespace {

using factors::kCellCorners;
using RowMajor3x3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using RowMajor3x4 = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;
using RowMajor3x2 = Eigen::Matrix<double, 3, 2, Eigen::RowMajor>;
using RowMajor3x6 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;

// J = d (conj(q) * p) / d (q_x, q_y, q_z, q_w) for Eigen's rotation formula, which with
// q = (w, u) reads conj(q) * p = p - 2 w (u x p) + 2 u x (u x p) (exact for a unit q; the
// ambient derivative is what AutoDiff of the same formula gives).
RowMajor3x4 InverseRotationJacobian(const Eigen::Quaterniond& q, const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = q.vec();
  const double w = q.w();
  RowMajor3x4 J;
  J.leftCols<3>() =
      2.0 * w * Hat(p) +
      2.0 * (u * p.transpose() + u.dot(p) * Eigen::Matrix3d::Identity() - 2.0 * p * u.transpose());
  J.col(3) = -2.0 * u.cross(p);
  return J;
}

// Blocks: q (4), t (3), exposure (2), 8 corners (6 each). The residual comes from
// PhotometricResidual; the Jacobians are its chain rule:
//   dC/dA_c = g w_c [I | 1 v^T]      dC/d(g, o) = [a + (b . v) 1 | 1]
//   dC/dx   = g [I | 1 v^T] G        G = dA/dx = sum_c A_c (dw_c/du)^T / h
//   dC/dv   = g 1 b^T
//   dC/dt   = -dC/dx R^T             dC/dq = dC/dx dx/dq + dC/dv dv/dq
class PhotometricCost : public ceres::CostFunction {
 public:
  explicit PhotometricCost(const PhotometricResidual& residual) : residual_(residual) {
    set_num_residuals(3);
    std::vector<int32_t>& sizes = *mutable_parameter_block_sizes();
    sizes = {4, 3, PhotometricFactor::kExposureSize};
    sizes.insert(sizes.end(), kCellCorners, PhotometricFactor::kAppearanceSize);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* const* corners = parameters + 3;
    if (!residual_(parameters[0], parameters[1], parameters[2], corners, residuals)) return false;
    if (jacobians == nullptr) return true;

    const Eigen::Quaterniond q_cam_obj(parameters[0][3], parameters[0][0], parameters[0][1],
                                       parameters[0][2]);
    const Eigen::Map<const Eigen::Vector3d> t_cam_obj(parameters[1]);
    const double gain = parameters[2][0];
    const Eigen::Quaterniond q_obj_cam = q_cam_obj.conjugate();
    const Eigen::Vector3d p_rel = residual_.p_cam - t_cam_obj;
    const Eigen::Vector3d x_obj = q_obj_cam * p_rel;
    const Eigen::Vector3d v_obj = q_obj_cam * residual_.ray_cam;
    const Eigen::Vector3d u =
        factors::CellCoordinates(x_obj, residual_.voxel_size, residual_.cell_base);

    // Weights and their gradients in x: w_c = f_x f_y f_z with f_a = u_a or 1 - u_a.
    std::array<double, kCellCorners> w;
    Eigen::Matrix<double, 6, 1> A = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 3> G = Eigen::Matrix<double, 6, 3>::Zero();
    const double inv_h = 1.0 / residual_.voxel_size;
    for (int c = 0; c < kCellCorners; ++c) {
      const Eigen::Vector3i d = factors::CellCornerOffset(c);
      Eigen::Vector3d f, s;
      for (int a = 0; a < 3; ++a) {
        f[a] = d[a] ? u[a] : 1.0 - u[a];
        s[a] = d[a] ? inv_h : -inv_h;
      }
      w[c] = f.x() * f.y() * f.z();
      const Eigen::Vector3d grad(s.x() * f.y() * f.z(), f.x() * s.y() * f.z(),
                                 f.x() * f.y() * s.z());
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> A_c(corners[c]);
      A += w[c] * A_c;
      G += A_c * grad.transpose();
    }
    const Eigen::Vector3d b = A.tail<3>();
    const double view_term = b.dot(v_obj);

    if (jacobians[0] != nullptr || jacobians[1] != nullptr) {
      // dC/dx = g (G_a + 1 (v^T G_b)), dC/dv = g 1 b^T.
      const Eigen::RowVector3d vG = v_obj.transpose() * G.bottomRows<3>();
      const Eigen::Matrix3d J_C_x = gain * (G.topRows<3>().rowwise() + vG);
      if (jacobians[0] != nullptr) {
        const Eigen::Matrix3d J_C_v = gain * Eigen::Vector3d::Ones() * b.transpose();
        Eigen::Map<RowMajor3x4> J_q(jacobians[0]);
        J_q = J_C_x * InverseRotationJacobian(q_cam_obj, p_rel) +
              J_C_v * InverseRotationJacobian(q_cam_obj, residual_.ray_cam);
      }
      if (jacobians[1] != nullptr) {
        Eigen::Map<RowMajor3x3> J_t(jacobians[1]);
        J_t = -J_C_x * q_obj_cam.toRotationMatrix();
      }
    }
    if (jacobians[2] != nullptr) {
      Eigen::Map<RowMajor3x2> J_e(jacobians[2]);
      J_e.col(0) = A.head<3>().array() + view_term;
      J_e.col(1).setOnes();
    }
    for (int c = 0; c < kCellCorners; ++c) {
      if (jacobians[3 + c] == nullptr) continue;
      Eigen::Map<RowMajor3x6> J_c(jacobians[3 + c]);
      const double gw = gain * w[c];
      J_c.leftCols<3>() = gw * Eigen::Matrix3d::Identity();
      J_c.rightCols<3>().rowwise() = gw * v_obj.transpose();
    }
    return true;
  }

 private:
  PhotometricResidual residual_;
};

PhotometricResidual CheckedResidual(const Eigen::Vector3i& cell_base, double voxel_size,
                                    const Eigen::Vector3d& p_cam,
                                    const Eigen::Vector3d& observed_rgb) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw std::invalid_argument("PhotometricFactor: voxel size " + std::to_string(voxel_size) +
                                " must be positive and finite");
  }
  if (!p_cam.allFinite() || !(p_cam.norm() > 0.0)) {
    throw std::invalid_argument("PhotometricFactor: p_cam must be finite and non-zero");
  }
  if (!observed_rgb.allFinite()) {
    throw std::invalid_argument("PhotometricFactor: the observed colour is not finite");
  }
  return PhotometricResidual{p_cam, p_cam.normalized(), observed_rgb, cell_base, voxel_size};
}

std::vector<Key> FactorKeys(Key pose, Key exposure,
                            const std::array<Key, kCellCorners>& colour_corners) {
  std::vector<Key> keys = {pose, exposure};
  keys.insert(keys.end(), colour_corners.begin(), colour_corners.end());
  return keys;
}

}  // namespace

std::array<Key, kCellCorners> ColourCornerKeys(const Eigen::Vector3i& cell_base) {
  std::array<Key, kCellCorners> keys;
  for (int c = 0; c < kCellCorners; ++c) {
    const Eigen::Vector3i v = cell_base + factors::CellCornerOffset(c);
    keys[c] = VoxelKey(kColourKey, v.x(), v.y(), v.z());
  }
  return keys;
}

PhotometricFactor::PhotometricFactor(Key pose, Key exposure,
                                     const std::array<Key, kCellCorners>& colour_corners,
                                     const Eigen::Vector3i& cell_base, double voxel_size,
                                     const Eigen::Vector3d& p_cam,
                                     const Eigen::Vector3d& observed_rgb, NoiseModel noise)
    : Factor(FactorKeys(pose, exposure, colour_corners),
             RequireDim(std::move(noise), 3, "PhotometricFactor")),
      residual_(CheckedResidual(cell_base, voxel_size, p_cam, observed_rgb)) {}

Eigen::Vector3d PhotometricFactor::Residual(const SE3& T_cam_obj, const Eigen::Vector2d& exposure,
                                            const std::array<Appearance, kCellCorners>& corners,
                                            const Eigen::Vector3i& cell_base, double voxel_size,
                                            const Eigen::Vector3d& p_cam,
                                            const Eigen::Vector3d& observed_rgb) {
  const PhotometricResidual residual = CheckedResidual(cell_base, voxel_size, p_cam, observed_rgb);
  const Eigen::Quaterniond& q = T_cam_obj.rotation();
  const double q_xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
  const double* corner_data[kCellCorners];
  for (int c = 0; c < kCellCorners; ++c) corner_data[c] = corners[c].data();
  Eigen::Vector3d r;
  residual(q_xyzw, T_cam_obj.translation().data(), exposure.data(), corner_data, r.data());
  return r;
}

std::unique_ptr<ceres::CostFunction> PhotometricFactor::CreateResidualCost() const {
  return std::make_unique<PhotometricCost>(residual_);
}

std::unique_ptr<ceres::CostFunction> PhotometricFactor::CreateAutoDiffResidualCost() const {
  return std::make_unique<
      ceres::AutoDiffCostFunction<PhotometricResidual, 3, 4, 3, 2, 6, 6, 6, 6, 6, 6, 6, 6>>(
      new PhotometricResidual(residual_));
}

}  // namespace ncslam
