#include "ncslam/eval/run_evaluation.h"

#include "ncslam/io/run_states.h"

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
