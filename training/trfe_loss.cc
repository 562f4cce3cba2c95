#include "ncslam/training/trfe_loss.h"

#include <cmath>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"

namespace ncslam::trfe {

torch::Tensor VectorAngle(const torch::Tensor& a, const torch::Tensor& b) {
  // A small epsilon inside the norm keeps the gradient finite at exactly parallel vectors.
  auto cross = torch::cross(a, b, 1);
  auto sine = (cross.pow(2).sum(1) + 1e-12).sqrt();
  return torch::atan2(sine, (a * b).sum(1));
}

torch::Tensor RegressionLoss(const torch::Tensor& R_pred, const TrfeTargets& targets,
                             bool expanded_solution_space, bool up_to_sign) {
  auto x_hat = R_pred.select(2, 0), y_hat = R_pred.select(2, 1);
  auto a_x = VectorAngle(x_hat, targets.x_axis);
  auto a_y = VectorAngle(y_hat, targets.y_axis);
  auto line_x = torch::minimum(a_x, M_PI - a_x), line_y = torch::minimum(a_y, M_PI - a_y);
  auto twofold = line_x + line_y;
  auto nosym = up_to_sign ? twofold : a_x + a_y;
  if (!expanded_solution_space) return nosym;
  auto axial = (up_to_sign ? line_x : a_x) + (y_hat * targets.x_axis).sum(1).abs();
  // Square prism: X's line, and Y on the nearer of the lines of Y and Z (its eight answers).
  auto z_axis = torch::cross(targets.x_axis, targets.y_axis, 1);
  auto a_z = VectorAngle(y_hat, z_axis);
  auto square = line_x + torch::minimum(line_y, torch::minimum(a_z, M_PI - a_z));
  auto category = targets.category;
  return torch::where(
      category == kTwoFold, twofold,
      torch::where(category == kAxial, axial, torch::where(category == kSquare, square, nosym)));
}

torch::Tensor DirectionLoss(const torch::Tensor& R_lines, const torch::Tensor& direction_logits,
                            const TrfeTargets& targets, bool expanded_solution_space) {
  auto lines = R_lines.detach();  // the labels depend on the prediction, not through it
  auto label_x = ((lines.select(2, 0) * targets.x_axis).sum(1) > 0).to(torch::kFloat);
  auto label_y = ((lines.select(2, 1) * targets.y_axis).sum(1) > 0).to(torch::kFloat);
  // Per sample, 1 where its category defines the axis' direction (every axis without the
  // expanded solution space).
  auto use = [&](int axis) {
    std::vector<float> defined;
    for (int c = 0; c < kNumCategories; ++c) {
      defined.push_back(!expanded_solution_space || DefinesDirection(c, axis) ? 1.0f : 0.0f);
    }
    return torch::tensor(defined).index_select(0, targets.category);
  };
  auto use_x = use(0), use_y = use(1);
  namespace F = torch::nn::functional;
  const auto none = F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone);
  auto logits = direction_logits.to(torch::kFloat);
  auto loss = use_x * F::binary_cross_entropy_with_logits(logits.select(1, 0), label_x, none) +
              use_y * F::binary_cross_entropy_with_logits(logits.select(1, 1), label_y, none);
  if (logits.size(1) < 3) return loss;
  // Z's logit: does the true Z point along the canonical sign of the lines' Z = X x Y?
  auto z_line = CanonicalAxisZ(lines);
  auto true_z = torch::cross(targets.x_axis, targets.y_axis, 1);
  auto label_z = ((z_line * true_z).sum(1) > 0).to(torch::kFloat);
  return loss + use(2) * F::binary_cross_entropy_with_logits(logits.select(1, 2), label_z, none);
}

torch::Tensor PartLoss(const torch::Tensor& part_logits, const torch::Tensor& centre_index,
                       const torch::Tensor& part) {
  auto labels = part.gather(1, centre_index);  // (B, S)
  auto known = labels >= 0;
  if (known.sum().item<int64_t>() == 0) return torch::zeros({}, part_logits.options());
  namespace F = torch::nn::functional;
  auto per_centre = F::cross_entropy(part_logits, labels.clamp_min(0),
                                     F::CrossEntropyFuncOptions().reduction(torch::kNone));
  // Each part present in the batch weighs the same: the mean over its centres, then the mean
  // over the parts. (The micro mean over all centres left a part of a few percent, the door,
  // unlearned: recall 0 measured.)
  const int64_t parts = part_logits.size(1);
  auto flat = labels.flatten();
  auto valid = known.flatten();
  auto counts = torch::bincount(flat.masked_select(valid), {}, parts).to(per_centre.dtype());
  const int64_t present = (counts > 0).sum().item<int64_t>();
  auto weight = valid.to(counts.dtype()) / counts.index_select(0, flat.clamp_min(0)).clamp_min(1);
  return (per_centre.flatten() * weight).sum() / static_cast<double>(present);
}

TrfeLoss ComputeTrfeLoss(const TrfeNetImpl& net, const TrfeNetOutput& output,
                         const TrfeTargets& targets, const TrfeLossOptions& options) {
  TrfeLoss loss;
  const bool directions = net.options().direction_head;
  auto chosen = SelectExpert(net, output.raw, targets.category);
  auto R_lines = ExpertAxes(net, chosen);  // the final rotation without the direction head
  loss.per_sample =
      RegressionLoss(R_lines, targets, options.expanded_solution_space, /*up_to_sign=*/directions);
  loss.regression = loss.per_sample.mean();
  loss.direction = directions ? DirectionLoss(R_lines, chosen.slice(1, 6, net.ExpertWidth()),
                                              targets, options.expanded_solution_space)
                                    .mean()
                              : torch::zeros({}, loss.regression.options());
  loss.classification = torch::nn::functional::cross_entropy(output.logits, targets.category);
  loss.part = output.part_logits.defined() && targets.part.defined()
                  ? PartLoss(output.part_logits, output.centre_index, targets.part)
                  : torch::zeros({}, loss.regression.options());
  loss.total = loss.regression + options.direction_weight * loss.direction +
               options.classification_weight * loss.classification +
               options.part_weight * loss.part;
  return loss;
}

}  // namespace ncslam::trfe
