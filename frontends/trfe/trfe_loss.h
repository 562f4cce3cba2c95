// TRFE-Net's losses (paper eq. 14-16), on the network's output and the true body axes.
//
//   angle(a, b)   = atan2(|a x b|, a . b)        (the arccos angle, stable near 0 and pi)
//   nosym         L_r = angle(X^, X) + angle(Y^, Y)
//   twofold       L_r = min_{sx,sy in +-1} angle(X^, sx X) + angle(Y^, sy Y)      (eq. 14)
//                     = min(a_x, pi - a_x) + min(a_y, pi - a_y): the signs are independent
//   axial         L_r = angle(X^, X) + |Y^ . X|  (eq. 15: sine of Y^'s angle to the plane _|_ X)
//   total         L   = mean L_r + w * CE(logits, category),  w = classification_weight  (eq. 16)
//
// Without the expanded solution space (ablation) every category is scored like nosym against
// the one frame the shape was generated in. The regression loss uses the expert of the true
// category (the classifier picks it at inference).
#pragma once

#include <torch/torch.h>

#include "frontends/trfe/trfe_net.h"

namespace ncslam::trfe {

struct TrfeLossOptions {
  double classification_weight = 0.1;  // w of eq. 16
  bool expanded_solution_space = true;
};

struct TrfeTargets {
  torch::Tensor category;  // (B) int64
  torch::Tensor x_axis;    // (B, 3) true body X in the network's input frame
  torch::Tensor y_axis;    // (B, 3)
};

struct TrfeLoss {
  torch::Tensor total, regression, classification;  // scalars
  torch::Tensor per_sample;                         // (B) regression loss, radians-like
};

torch::Tensor VectorAngle(const torch::Tensor& a, const torch::Tensor& b);  // (B, 3) -> (B)

// Regression loss per sample of rotations (B, 3, 3) (columns X^, Y^, Z^).
torch::Tensor RegressionLoss(const torch::Tensor& R_pred, const TrfeTargets& targets,
                             bool expanded_solution_space);

TrfeLoss ComputeTrfeLoss(const TrfeNetImpl& net, const TrfeNetOutput& output,
                         const TrfeTargets& targets, const TrfeLossOptions& options);

}  // namespace ncslam::trfe
