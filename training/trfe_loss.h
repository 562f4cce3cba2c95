// TRFE-Net's losses (paper eq. 14-16), on the network's output and the true body axes.
//
//   angle(a, b)   = atan2(|a x b|, a . b)        (the arccos angle, stable near 0 and pi)
//   nosym         L_r = angle(X^, X) + angle(Y^, Y)
//   twofold       L_r = min_{sx,sy in +-1} angle(X^, sx X) + angle(Y^, sy Y)      (eq. 14)
//                     = min(a_x, pi - a_x) + min(a_y, pi - a_y): the signs are independent
//   axial         L_r = angle(X^, X) + |Y^ . X|  (eq. 15: sine of Y^'s angle to the plane _|_ X)
//   total         L   = mean L_r + w * CE(logits, category),  w = classification_weight  (eq. 16)
//
// With the direction head (trfe_net.h) the regressor gives lines, not directions: L_r is taken
// up to the sign of each axis (nosym is then scored like twofold, axial by min(a_x, pi - a_x)
// + |Y^ . X|), and the direction logits add
//   L_d = BCE(logit_X, [X_c . X > 0]) + BCE(logit_Y, [Y_c . Y > 0])     (X_c: canonical sign)
// over the axes whose direction the category defines (nosym X and Y, axial X, twofold none);
//   total         L   = mean L_r + v * mean L_d + w * CE,   v = direction_weight.
// This is not in the paper: a regressor trained on angles alone answers the likelier of X and
// -X with full confidence (measured: 35% of the held-out nosym clouds 130-180 deg off), and the
// angle loss has no useful gradient near the antipode; as a binary decision the direction gets
// a cross-entropy and a probability.
//
// Without the expanded solution space (ablation) every category is scored like nosym against
// the one frame the shape was generated in. The regression loss uses the expert of the true
// category (the classifier picks it at inference).
#pragma once

#include <torch/torch.h>

#include "ncslam/frontends/trfe/trfe_net.h"

namespace ncslam::trfe {

struct TrfeLossOptions {
  double classification_weight = 0.1;  // w of eq. 16
  bool expanded_solution_space = true;
  double direction_weight = 1.0;  // v, used with the direction head
};

struct TrfeTargets {
  torch::Tensor category;  // (B) int64
  torch::Tensor x_axis;    // (B, 3) true body X in the network's input frame
  torch::Tensor y_axis;    // (B, 3)
};

struct TrfeLoss {
  torch::Tensor total, regression, classification;  // scalars
  torch::Tensor direction;                          // scalar, 0 without the direction head
  torch::Tensor per_sample;                         // (B) regression loss, radians-like
};

torch::Tensor VectorAngle(const torch::Tensor& a, const torch::Tensor& b);  // (B, 3) -> (B)

// Regression loss per sample of rotations (B, 3, 3) (columns X^, Y^, Z^); up_to_sign scores
// the lines of X^ and Y^ only (the direction head's regression).
torch::Tensor RegressionLoss(const torch::Tensor& R_pred, const TrfeTargets& targets,
                             bool expanded_solution_space, bool up_to_sign = false);

// L_d per sample (B): R_lines are the expert's axes with canonical signs (ExpertAxes),
// direction_logits (B, 2) its logits for X and Y, or (B, 3) with Z's (z_direction; scored on
// the nosym category only, the one that defines Z's way).
torch::Tensor DirectionLoss(const torch::Tensor& R_lines, const torch::Tensor& direction_logits,
                            const TrfeTargets& targets, bool expanded_solution_space);

TrfeLoss ComputeTrfeLoss(const TrfeNetImpl& net, const TrfeNetOutput& output,
                         const TrfeTargets& targets, const TrfeLossOptions& options);

}  // namespace ncslam::trfe
