#include "frontends/trfe/trfe_loss.h"

#include <cmath>

#include "frontends/trfe/trfe_categories.h"

namespace ncslam::trfe {

torch::Tensor VectorAngle(const torch::Tensor& a, const torch::Tensor& b) {
  // A small epsilon inside the norm keeps the gradient finite at exactly parallel vectors.
  auto cross = torch::cross(a, b, 1);
  auto sine = (cross.pow(2).sum(1) + 1e-12).sqrt();
  return torch::atan2(sine, (a * b).sum(1));
}

torch::Tensor RegressionLoss(const torch::Tensor& R_pred, const TrfeTargets& targets,
                             bool expanded_solution_space) {
  auto x_hat = R_pred.select(2, 0), y_hat = R_pred.select(2, 1);
  auto a_x = VectorAngle(x_hat, targets.x_axis);
  auto a_y = VectorAngle(y_hat, targets.y_axis);
  auto nosym = a_x + a_y;
  if (!expanded_solution_space) return nosym;
  auto twofold = torch::minimum(a_x, M_PI - a_x) + torch::minimum(a_y, M_PI - a_y);
  auto axial = a_x + (y_hat * targets.x_axis).sum(1).abs();
  auto category = targets.category;
  return torch::where(category == kTwoFold, twofold,
                      torch::where(category == kAxial, axial, nosym));
}

TrfeLoss ComputeTrfeLoss(const TrfeNetImpl& net, const TrfeNetOutput& output,
                         const TrfeTargets& targets, const TrfeLossOptions& options) {
  TrfeLoss loss;
  auto R_pred = ExpertRotations(net, output.raw, targets.category);
  loss.per_sample = RegressionLoss(R_pred, targets, options.expanded_solution_space);
  loss.regression = loss.per_sample.mean();
  loss.classification = torch::nn::functional::cross_entropy(output.logits, targets.category);
  loss.total = loss.regression + options.classification_weight * loss.classification;
  return loss;
}

}  // namespace ncslam::trfe
