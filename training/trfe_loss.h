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
// With the part head (trfe_net.h), the part loss over the centres whose part is known
//   L_p = mean over the parts present of (mean over their centres of CE(part_logits, part))
// (each part weighs the same whatever its share of the centres: an aperture door is a few
// percent of them)
// adds u * L_p, u = part_weight (also to the classification pre-training's objective: it
// trains the encoder). A batch without a known part has L_p = 0.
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
  double part_weight = 0.5;       // u, used with the part head
};

struct TrfeTargets {
  torch::Tensor category;  // (B) int64
  torch::Tensor x_axis;    // (B, 3) true body X in the network's input frame
  torch::Tensor y_axis;    // (B, 3)
  // (B, N) int64: the sim::SpacecraftPart of each input row, -1 where not known; undefined
  // when no cloud of the batch has parts.
  torch::Tensor part;
};

struct TrfeLoss {
  torch::Tensor total, regression, classification;  // scalars
  torch::Tensor direction;                          // scalar, 0 without the direction head
  torch::Tensor part;                               // scalar, 0 without the part head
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

// L_p: the cross-entropy of part_logits (B, P, S) against the parts (B, N) of the rows
// centre_index (B, S) names, over the centres whose part is known (>= 0), averaged per part and
// then over the parts present in the batch; 0 when no part is known.
torch::Tensor PartLoss(const torch::Tensor& part_logits, const torch::Tensor& centre_index,
                       const torch::Tensor& part);

TrfeLoss ComputeTrfeLoss(const TrfeNetImpl& net, const TrfeNetOutput& output,
                         const TrfeTargets& targets, const TrfeLossOptions& options);

}  // namespace ncslam::trfe
