// Field curvature: a smoothness regulariser for the reconstruction's explicit grid. Three
// consecutive vertices along one grid axis, (i - 1, i, i + 1) in x, y or z, hold the same field
// quantity (the SDF value, or the appearance vector); the residual is its second difference
//
//   r = v_minus - 2 v_centre + v_plus       (dim residuals, in the variable's own units)
//
// i.e. h^2 times the second derivative of the field along that axis (h the voxel size).
//
// Why second and not first differences: a first difference v_plus - v_centre penalises the
// field's gradient, and a signed distance field has |grad| = 1 everywhere, so such a term pulls
// every SDF towards a constant: it flattens and shrinks the surface, biased even for a perfect
// plane. The second difference is zero for any field that is linear along the axis (the SDF of a
// plane, and of any smooth surface to first order over a voxel; an albedo or shading ramp), so
// it leaves a correct field alone and penalises only curvature and noise, which is what the
// field's observations cannot pin down.
//
// Noise model: dim-D on r, e.g. NoiseModel::Isotropic(1, sigma) in metres for SDF vertices; a
// robust kernel (on the whitened residual) lets sharp edges and corners of the shape through.
// The residual is linear with constant Jacobians I, -2 I, I, so the cost is analytic.
// Keys: (minus, centre, plus), three distinct VectorVariables of size dim.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "ncslam/core/factor.h"

namespace ncslam {

class FieldCurvatureFactor : public Factor {
 public:
  // Throws std::invalid_argument for dim < 1, keys that are not distinct, or a noise model whose
  // dimension is not dim.
  FieldCurvatureFactor(Key minus, Key centre, Key plus, int dim, NoiseModel noise);

  // The unwhitened residual r above (the three sizes must agree: std::invalid_argument
  // otherwise).
  static Eigen::VectorXd Residual(const Eigen::VectorXd& minus, const Eigen::VectorXd& centre,
                                  const Eigen::VectorXd& plus);

  std::string TypeName() const override { return "FieldCurvature"; }
  int ResidualSize() const override { return dim_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  int dim_;
};

}  // namespace ncslam
