#include "ncslam/eval/evaluation_report.h"

#include <fmt/format.h>

#include <cmath>

namespace ncslam::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr size_t kMaxListedFrames = 20;  // the table lists at most this many missing frames

std::string FrameList(const std::vector<int>& frames, size_t max_listed) {
  std::string list;
  for (size_t i = 0; i < frames.size() && i < max_listed; ++i) {
    list += (i == 0 ? "" : ", ") + std::to_string(frames[i]);
  }
  if (frames.size() > max_listed)
    list += fmt::format(", ... ({} more)", frames.size() - max_listed);
  return list;
}

// A JSON number, or null for NaN and infinities (JSON has no such numbers; printing them would
// make the whole output unreadable to a JSON parser).
std::string JsonNumber(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

// A JSON string: quotes, backslashes and control characters escaped (the trigger and category
// names come from run.yaml, which a person may have edited).
std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string FormatEvaluationTable(const RunEvaluation& evaluation) {
  const KpecResult& kpec = evaluation.kpec;
  const size_t num_gt = kpec.frames.size() + kpec.missing_frames.size();
  std::string alignment = AlignmentName(kpec.alignment);
  alignment += kpec.alignment == Alignment::kFirstFrame
                   ? fmt::format(" (estimate frame fixed to the true frame at frame {})",
                                 kpec.reference_frame)
                   : " (estimate scored in the true body frame, best symmetry per frame)";
  std::string out;
  auto row = [&out](const std::string& name, const std::string& value) {
    out += fmt::format("  {:<16}{}\n", name, value);
  };
  out += "ncslam eval\n";
  row("ground truth", evaluation.options.sequence_dir.string());
  row("estimate", evaluation.options.run_dir.string());
  row("alignment", alignment);
  row("frames scored", fmt::format("{} of {} ground-truth frames", kpec.frames.size(), num_gt));
  std::string why;
  for (const auto& [state, count] : evaluation.missing_by_state) {
    why += fmt::format("{}{} {}", why.empty() ? " (" : ", ", state, count);
  }
  if (!why.empty()) why += ")";
  row("frames missing", kpec.missing_frames.empty()
                            ? std::string("0")
                            : fmt::format("{}: {}{}", kpec.missing_frames.size(),
                                          FrameList(kpec.missing_frames, kMaxListedFrames), why));
  if (kpec.num_ignored_estimates > 0) {
    row("ignored",
        fmt::format("{} estimates of frames without ground truth", kpec.num_ignored_estimates));
  }
  row("E_T", fmt::format("{:<13.6f}mean relative translation error (eq. 17)", kpec.e_t));
  row("E_R", fmt::format("{:<13}mean rotation error (eq. 18)",
                         fmt::format("{:.4f} deg", kpec.e_r * kRadToDeg)));
  row("E_P", fmt::format("{:<13.6f}KPEC score: mean of E_R [rad] + E_T (eq. 19)", kpec.e_p));
  if (evaluation.chamfer) {
    const ChamferResult& c = *evaluation.chamfer;
    row("chamfer", fmt::format("{:<13}{:.5f} of the true model's bounding-box diagonal (eq. 20)",
                               fmt::format("{:.4f} cm", 100.0 * c.chamfer), c.relative));
    row("  accuracy", fmt::format("{:<13}mean distance from the estimate to the true model",
                                  fmt::format("{:.4f} cm", 100.0 * c.mean_estimate_to_reference)));
    row("  completeness",
        fmt::format("{:<13}mean distance from the true model to the estimate (unseen parts count)",
                    fmt::format("{:.4f} cm", 100.0 * c.mean_reference_to_estimate)));
    if (c.observed) {
      const ObservedChamfer& o = *c.observed;
      row("observed part",
          fmt::format("{:<13}of the true surface was measured by the sequence's depth",
                      fmt::format("{:.1f}%", 100.0 * o.fraction)));
      row("  completeness",
          fmt::format("{:<13}over the measured part only (what was seen but not built)",
                      fmt::format("{:.4f} cm", 100.0 * o.mean_reference_to_estimate)));
      row("  chamfer",
          fmt::format("{:<13}{:.5f} of the diagonal: accuracy and the measured part's completeness",
                      fmt::format("{:.4f} cm", 100.0 * o.chamfer), o.relative));
      row("  floor",
          fmt::format("{:<13}{:.5f} of the diagonal: eq. 20 of the measured part alone (the best a "
                      "model of what was measured can score)",
                      fmt::format("{:.4f} cm", 100.0 * o.floor), o.floor_relative));
    }
  }
  if (!evaluation.trf_predictions.empty()) {
    out += "  TRFE predictions, each scored as if the run had kept its frame (E_R, mean):\n";
    for (const TrfPredictionScore& p : evaluation.trf_predictions) {
      out += fmt::format("    after frame {:<5} {:<16} {:<8} weight {:<7.3f} {:>9.2f} deg{}\n",
                         p.after_frame, p.trigger, p.category, p.weight, p.e_r * kRadToDeg,
                         p.supports ? "  (supports the fused frame)" : "");
    }
  }
  return out;
}

std::string FormatEvaluationJson(const RunEvaluation& evaluation) {
  const KpecResult& kpec = evaluation.kpec;
  std::string json = fmt::format(
      "{{\"align\": \"{}\", \"E_T\": {}, \"E_R_deg\": {}, \"E_P\": {}, \"frames\": {}, "
      "\"missing\": {}, \"missing_frames\": [{}], \"ignored_estimates\": {}",
      AlignmentName(kpec.alignment), JsonNumber(kpec.e_t), JsonNumber(kpec.e_r * kRadToDeg),
      JsonNumber(kpec.e_p), kpec.frames.size(), kpec.missing_frames.size(),
      FrameList(kpec.missing_frames, kpec.missing_frames.size()), kpec.num_ignored_estimates);
  if (!evaluation.missing_by_state.empty()) {
    std::string by_state;
    for (const auto& [state, count] : evaluation.missing_by_state) {
      by_state += fmt::format("{}\"{}\": {}", by_state.empty() ? "" : ", ", state, count);
    }
    json += ", \"missing_by_state\": {" + by_state + "}";
  }
  if (kpec.alignment == Alignment::kFirstFrame) {
    json += fmt::format(", \"reference_frame\": {}", kpec.reference_frame);
  }
  if (evaluation.chamfer) {
    const ChamferResult& c = *evaluation.chamfer;
    json += fmt::format(
        ", \"chamfer_cm\": {}, \"chamfer_rel\": {}, \"chamfer_spacing_mm\": {}, "
        "\"accuracy_cm\": {}, \"completeness_cm\": {}",
        100.0 * c.chamfer, c.relative, 1000.0 * c.reference_samples.effective_spacing,
        100.0 * c.mean_estimate_to_reference, 100.0 * c.mean_reference_to_estimate);
    if (c.observed) {
      json += fmt::format(
          ", \"observed_fraction\": {}, \"observed_completeness_cm\": {}, "
          "\"observed_chamfer_cm\": {}, \"observed_chamfer_rel\": {}, "
          "\"observed_floor_cm\": {}, \"observed_floor_rel\": {}",
          c.observed->fraction, 100.0 * c.observed->mean_reference_to_estimate,
          100.0 * c.observed->chamfer, c.observed->relative, 100.0 * c.observed->floor,
          c.observed->floor_relative);
    }
  }
  if (!evaluation.trf_predictions.empty()) {
    std::string list;
    for (const TrfPredictionScore& p : evaluation.trf_predictions) {
      list += fmt::format(
          "{}{{\"after_frame\": {}, \"trigger\": {}, \"category\": {}, "
          "\"weight\": {}, \"supports\": {}, \"E_R_deg\": {}}}",
          list.empty() ? "" : ", ", p.after_frame, JsonString(p.trigger), JsonString(p.category),
          JsonNumber(p.weight), p.supports ? "true" : "false", JsonNumber(p.e_r * kRadToDeg));
    }
    json += ", \"trf_predictions\": [" + list + "]";
  }
  return json + "}\n";
}

std::vector<std::string> EvaluationWarnings(const RunEvaluation& evaluation) {
  std::vector<std::string> warnings;
  if (!evaluation.chamfer) return warnings;
  const ChamferResult& c = *evaluation.chamfer;
  const auto& options = evaluation.options;
  const std::pair<const SurfaceSamples*, std::string> meshes[] = {
      {&c.reference_samples, options.gt_mesh ? options.gt_mesh->string() : ""},
      {&c.estimate_samples, options.est_mesh ? options.est_mesh->string() : ""}};
  for (const auto& [samples, name] : meshes) {
    if (!samples->capped) continue;
    warnings.push_back(fmt::format(
        "{}: {:.1f} m^2 of surface needs more than the cap of {} samples at {} mm spacing; "
        "sampled at {:.2f} mm instead, so the chamfer distance is coarser than asked",
        name, samples->area, options.chamfer.sampling.max_samples,
        1000.0 * options.chamfer.sampling.spacing, 1000.0 * samples->effective_spacing));
  }
  return warnings;
}

}  // namespace ncslam::eval
