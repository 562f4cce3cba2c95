// Text forms of a RunEvaluation: the table `ncslam eval` prints (also fit for a run's
// report.txt), a one-line JSON object for scripts, and the warnings to show beside them.
#pragma once

#include <string>
#include <vector>

#include "ncslam/eval/run_evaluation.h"

namespace ncslam::eval {

// A labelled table: inputs, alignment, frames scored / missing / ignored, E_T, E_R (degrees),
// E_P and, when computed, the chamfer distance in cm and relative to the true model's size.
std::string FormatEvaluationTable(const RunEvaluation& evaluation);

// One JSON object on one line, newline-terminated, with keys
//   align, E_T, E_R_deg, E_P, frames, missing, missing_frames, ignored_estimates,
//   reference_frame (first-frame only), and with meshes: chamfer_cm, chamfer_rel,
//   chamfer_spacing_mm (the effective spacing of the true mesh's samples), accuracy_cm,
//   completeness_cm, and with the sequence's depth: observed_fraction, observed_completeness_cm,
//   observed_chamfer_cm, observed_chamfer_rel, observed_floor_cm, observed_floor_rel (chamfer.h),
//   and with the run's TRFE predictions (trf only): trf_predictions, a list of {after_frame,
//   trigger, category, weight, supports, E_R_deg}.
std::string FormatEvaluationJson(const RunEvaluation& evaluation);

// Conditions that make the numbers less comparable: a mesh sampled more coarsely than asked
// because the sample cap was reached.
std::vector<std::string> EvaluationWarnings(const RunEvaluation& evaluation);

}  // namespace ncslam::eval
