#include "ncslam/eval/kpec.h"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

namespace ncslam::eval {

std::string AlignmentName(Alignment alignment) {
  return alignment == Alignment::kTrf ? "trf" : "first-frame";
}

Alignment ParseAlignment(const std::string& name) {
  if (name == "first-frame") return Alignment::kFirstFrame;
  if (name == "trf") return Alignment::kTrf;
  throw std::invalid_argument("unknown alignment '" + name + "' (expected first-frame or trf)");
}

double TranslationError(const Eigen::Vector3d& t, const Eigen::Vector3d& t_gt) {
  const double norm_gt = t_gt.norm();
  if (!(norm_gt > 0.0)) {
    throw std::invalid_argument("E_T is undefined: the true translation is zero");
  }
  return (t - t_gt).norm() / norm_gt;
}

double RotationError(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_gt) {
  return RotationGeodesicDistance(q_gt, q);
}

KpecResult ScoreKpec(const io::PoseMap& T_cam_obj_gt, const io::PoseMap& T_cam_est,
                     const KpecOptions& options) {
  if (T_cam_obj_gt.empty()) throw std::runtime_error("KPEC: no ground-truth poses");
  KpecResult result;
  result.alignment = options.alignment;
  for (const auto& [frame, T] : T_cam_est) {
    if (T_cam_obj_gt.count(frame) == 0) ++result.num_ignored_estimates;
  }
  for (const auto& [frame, T] : T_cam_obj_gt) {
    if (T_cam_est.count(frame) == 0) result.missing_frames.push_back(frame);
  }
  if (result.missing_frames.size() == T_cam_obj_gt.size()) {
    throw std::runtime_error(fmt::format(
        "KPEC: none of the {} ground-truth frames has an estimate ({} estimates, all for other "
        "frames)",
        T_cam_obj_gt.size(), T_cam_est.size()));
  }

  std::vector<SE3> candidates = {SE3::Identity()};
  if (options.alignment == Alignment::kTrf) {
    for (const SE3& S : options.symmetries) {
      if ((S.Matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() > 1e-12) {
        candidates.push_back(S);
      }
    }
  } else {
    for (const auto& [frame, T_cam_srf] : T_cam_est) {
      const auto gt = T_cam_obj_gt.find(frame);
      if (gt == T_cam_obj_gt.end()) continue;
      result.reference_frame = frame;
      result.T_est_obj = T_cam_srf.Inverse() * gt->second;
      break;
    }
  }

  double sum_e_t = 0.0, sum_e_r = 0.0;
  for (const auto& [frame, T_gt] : T_cam_obj_gt) {
    const auto est = T_cam_est.find(frame);
    if (est == T_cam_est.end()) continue;
    const SE3 T_cam_obj = est->second * result.T_est_obj;
    FrameScore score;
    score.frame = frame;
    score.e_r = std::numeric_limits<double>::infinity();
    for (size_t s = 0; s < candidates.size(); ++s) {
      const SE3 T_cam_objsym = T_gt * candidates[s];
      const double e_r = RotationError(T_cam_obj.rotation(), T_cam_objsym.rotation());
      if (e_r < score.e_r) {
        score.e_r = e_r;
        score.symmetry = static_cast<int>(s);
      }
    }
    const SE3 T_cam_objsym = T_gt * candidates[score.symmetry];
    try {
      score.e_t = TranslationError(T_cam_obj.translation(), T_cam_objsym.translation());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("KPEC: ground-truth frame {}: {}", frame, e.what()));
    }
    sum_e_t += score.e_t;
    sum_e_r += score.e_r;
    result.frames.push_back(score);
  }
  const double n = static_cast<double>(result.frames.size());
  result.e_t = sum_e_t / n;
  result.e_r = sum_e_r / n;
  result.e_p = result.e_t + result.e_r;  // the mean of the sums is the sum of the means
  return result;
}

}  // namespace ncslam::eval
