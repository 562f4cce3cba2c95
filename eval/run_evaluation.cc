#include "ncslam/eval/run_evaluation.h"

#include "ncslam/io/run_states.h"
#include "ncslam/io/run_trf.h"

#include <fmt/format.h>

#include <stdexcept>

#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/symmetry_io.h"

namespace ncslam::eval {
namespace {

io::PoseMap ReadPoses(const std::filesystem::path& dir, const char* role) {
  const std::filesystem::path pose_dir = dir / io::kPoseDir;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(fmt::format("{}: {} directory not found", dir.string(), role));
  }
  if (!std::filesystem::is_directory(pose_dir, ec)) {
    throw std::runtime_error(fmt::format(
        "{}: no {}/ directory in the {} directory (expected one 4x4 T_cam_obj file per frame)",
        pose_dir.string(), io::kPoseDir, role));
  }
  io::PoseMap poses = io::ReadPoseDirectory(pose_dir);
  if (poses.empty()) {
    throw std::runtime_error(fmt::format("{}: no pose files (000000.txt, ...)", pose_dir.string()));
  }
  return poses;
}

// Meshes larger than this are not a spacecraft in metres (a units error, or garbage); sampling
// them every 5 mm would take the run hours.
constexpr double kMaxMeshDiagonal = 1e4;

io::Mesh ReadTargetMesh(const std::filesystem::path& path) {
  io::Mesh mesh = io::ReadMesh(path);
  const double diagonal = io::BoundingBoxDiagonal(mesh);
  if (!(diagonal <= kMaxMeshDiagonal)) {
    throw std::runtime_error(fmt::format(
        "{}: the mesh's bounding box is {:g} m across, beyond {:g} m (meshes are in metres)",
        path.string(), diagonal, kMaxMeshDiagonal));
  }
  return mesh;
}

ChamferResult ScoreMeshes(const RunEvaluationOptions& options, const SE3& T_est_obj,
                          const io::PoseMap& T_cam_obj_gt) {
  const io::Mesh gt_mesh_obj = ReadTargetMesh(*options.gt_mesh);
  const io::Mesh est_mesh_est = ReadTargetMesh(*options.est_mesh);
  const io::Mesh est_mesh_obj = io::TransformMesh(T_est_obj.Inverse(), est_mesh_est);
  ChamferOptions chamfer = options.chamfer;
  if (options.read_depth && !chamfer.mark_observed) {
    chamfer.mark_observed = [&](const io::PointMatrix& points_obj,
                                const io::PointMatrix& normals_obj) {
      const auto& cache = options.observed_cache;
      if (cache && cache->size() == static_cast<size_t>(points_obj.rows())) return *cache;
      std::vector<std::uint8_t> observed(static_cast<size_t>(points_obj.rows()), 0);
      for (const auto& [frame, T_cam_obj] : T_cam_obj_gt) {
        DepthView view;
        if (!options.read_depth(frame, view)) continue;
        view.T_cam_obj = T_cam_obj;
        MarkObservedPoints(points_obj, normals_obj, view, options.observed, observed);
      }
      if (cache) *cache = observed;
      return observed;
    };
  }
  try {
    return ComputeChamfer(est_mesh_obj, gt_mesh_obj, chamfer);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("chamfer of {} against {}: {}", options.est_mesh->string(),
                                         options.gt_mesh->string(), e.what()));
  }
}

// Each prediction re-scored: the run's poses turned from the fused rotation to the
// prediction's, the origin kept (T_cam_trf_i = T_cam_trf * T_srf_trf^-1 * (R_i, t_srf_trf)).
std::vector<TrfPredictionScore> ScoreTrfPredictions(const io::RunTrf& trf,
                                                    const io::PoseMap& T_cam_obj_gt,
                                                    const io::PoseMap& T_cam_est,
                                                    const KpecOptions& options) {
  std::vector<TrfPredictionScore> scores;
  const SE3 T_trf_srf = trf.T_srf_trf.Inverse();
  for (const io::RunTrfPrediction& p : trf.predictions) {
    const SE3 T_srf_trf_i(p.q_srf_trf, trf.T_srf_trf.translation());
    io::PoseMap turned;
    for (const auto& [frame, T] : T_cam_est) turned[frame] = T * T_trf_srf * T_srf_trf_i;
    TrfPredictionScore score;
    score.after_frame = p.after_frame;
    score.trigger = p.trigger;
    score.category = p.category;
    score.weight = p.weight;
    score.supports = p.supports;
    score.e_r = ScoreKpec(T_cam_obj_gt, turned, options).e_r;
    scores.push_back(std::move(score));
  }
  return scores;
}

}  // namespace

bool UseRunModelIfPresent(RunEvaluationOptions& options) {
  if (options.gt_mesh || options.est_mesh) return false;
  const std::filesystem::path gt = options.sequence_dir / io::kModelDir / io::kModelMeshFile;
  const std::filesystem::path est = options.run_dir / io::kModelPlyFile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(gt, ec) || !std::filesystem::is_regular_file(est, ec)) {
    return false;
  }
  options.gt_mesh = gt;
  options.est_mesh = est;
  return true;
}

RunEvaluation EvaluateRun(const RunEvaluationOptions& options) {
  if (options.gt_mesh.has_value() != options.est_mesh.has_value()) {
    throw std::runtime_error("the chamfer distance needs both meshes (ground truth and estimate)");
  }
  RunEvaluation evaluation;
  evaluation.options = options;
  const io::PoseMap T_cam_obj_gt = ReadPoses(options.sequence_dir, "sequence (ground truth)");
  const io::PoseMap T_cam_est = ReadPoses(options.run_dir, "run (estimate)");
  KpecOptions kpec_options;
  kpec_options.alignment = options.alignment;
  if (options.alignment == Alignment::kTrf) {
    kpec_options.symmetries = io::ReadSequenceSymmetries(options.sequence_dir);
  }
  evaluation.kpec = ScoreKpec(T_cam_obj_gt, T_cam_est, kpec_options);
  if (options.alignment == Alignment::kTrf) {
    if (const auto trf = io::ReadRunTrf(options.run_dir / io::kRunYamlFile)) {
      evaluation.trf_predictions = ScoreTrfPredictions(*trf, T_cam_obj_gt, T_cam_est, kpec_options);
    }
  }
  const std::map<int, std::string> states =
      io::ReadRunFrameStates(options.run_dir / io::kRunYamlFile);
  if (!states.empty()) {
    for (int frame : evaluation.kpec.missing_frames) {
      const auto it = states.find(frame);
      ++evaluation.missing_by_state[it == states.end() ? "not in the run" : it->second];
    }
  }
  if (options.gt_mesh) {
    evaluation.chamfer = ScoreMeshes(options, evaluation.kpec.T_est_obj, T_cam_obj_gt);
  }
  return evaluation;
}

}  // namespace ncslam::eval
