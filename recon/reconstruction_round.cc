#include "ncslam/recon/reconstruction_round.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/factor_graph.h"
#include "ncslam/core/key.h"
#include "ncslam/factors/field_cell.h"
#include "ncslam/factors/field_curvature_factor.h"
#include "ncslam/factors/field_prior_factor.h"
#include "ncslam/factors/photometric_factor.h"
#include "ncslam/factors/pose_prior_factor.h"
#include "ncslam/factors/sdf_distance_factor.h"
#include "ncslam/factors/sdf_surface_factor.h"
#include "ncslam/recon/tsdf_fusion.h"

namespace ncslam::recon {
namespace {

static_assert(kAppearanceSize == PhotometricFactor::kAppearanceSize,
              "the field stores the photometric factor's appearance");

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

Key ExposureKey(int frame) { return MakeKey(kExposureKey, static_cast<std::uint64_t>(frame)); }

// The round's factor graph over a fused field: vertex variables are made when a factor first
// needs them, and remembered by field position for the write-back.
class RoundGraph {
 public:
  RoundGraph(VoxelField& field, const ReconConfig& config)
      : field_(field), config_(config), h_(field.voxel_size()) {}

  FactorGraph& graph() { return graph_; }

  // `T_tracked` is the tracker's pose of the keyframe: a free keyframe keeps a prior on it, as
  // precise as the field can resolve (a quarter voxel, and the rotation that moves the
  // target's far points by that much), since the tracker's estimate is a measurement too.
  void AddKeyframe(const RoundKeyframe& k, const SE3& T_tracked, double target_radius,
                   bool fix_exposure) {
    const int frame = k.image->frame();
    graph_.AddPose(PoseKey(frame), k.T_cam_srf);
    graph_.SetFixed(PoseKey(frame), !k.free);
    if (k.free && config_.pose_prior_sigma_voxels > 0.0) {
      const double sigma_t = config_.pose_prior_sigma_voxels * h_;
      graph_.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(frame), T_tracked, sigma_t,
                                                         sigma_t / std::max(target_radius, h_)));
    }
    graph_.AddVariable(ExposureKey(frame),
                       std::make_unique<VectorVariable>(Eigen::Vector2d(1.0, 0.0)));
    graph_.SetFixed(ExposureKey(frame), fix_exposure);
  }

  // The observations of one keyframe: surface points, a ray sample per point (alternately in
  // front of and behind the surface), colours.
  void AddObservations(const RoundKeyframe& k, int samples) {
    const KeyframeImage image = k.image->Unpack();
    const SE3 T_srf_cam = k.T_cam_srf.Inverse();
    std::vector<int> pixels;
    for (int i = 0; i < static_cast<int>(image.depth.size()); ++i) {
      if (image.depth[i] > 0.0f) pixels.push_back(i);
    }
    const size_t wanted = static_cast<size_t>(std::max(samples, 1));
    const double step = pixels.size() > wanted ? double(pixels.size()) / wanted : 1.0;
    const NoiseModel geometry = NoiseModel::Isotropic(1, config_.surface_sigma_voxels * h_)
                                    .Robust(RobustKernel::Huber(config_.huber_width));
    const NoiseModel colour = NoiseModel::Isotropic(3, config_.photometric_sigma)
                                  .Robust(RobustKernel::Huber(config_.huber_width));
    const double band = field_.truncation();
    const std::vector<Eigen::Vector3f> normals = DepthNormals(image);
    for (double s = 0.5 * step; s < pixels.size(); s += step) {
      const int i = pixels[static_cast<size_t>(s)];
      const int u = i % image.width, v = i / image.width;
      const Eigen::Vector3d p_cam = image.BackProject(u, v, image.depth[i]);
      const auto cell = Cell(T_srf_cam * p_cam);
      ++samples_tried_;
      if (!cell) continue;
      ++samples_used_;
      graph_.AddFactor(std::make_unique<SdfSurfaceFactor>(PoseKey(image.frame), SdfCorners(*cell),
                                                          *cell, h_, p_cam, geometry));
      MarkSurfaceCell(*cell);
      // Samples along the ray, labelled with their distance to the pixel's tangent plane
      // (the offset along the ray times the incidence cosine): the field holds distances to the
      // surface, which the offset along the ray overstates by 1 / cos on slanted surfaces.
      const double range = p_cam.norm();
      const double cosine = -normals[i].cast<double>().dot(p_cam / range);
      const double offset = (samples_tried_ % 2 == 0 ? -0.5 : 0.5) * band;
      if (config_.distance_terms && cosine >= 0.2) {
        const Eigen::Vector3d p_sample = p_cam * ((range + offset) / range);
        const auto sample_cell = Cell(T_srf_cam * p_sample);
        if (sample_cell) {
          const double label = std::clamp(-offset * cosine, -band, band);
          graph_.AddFactor(
              std::make_unique<SdfDistanceFactor>(PoseKey(image.frame), SdfCorners(*sample_cell),
                                                  *sample_cell, h_, p_sample, label, geometry));
        }
      }
      if (config_.photometric_terms && ColourObserved(*cell)) {
        graph_.AddFactor(std::make_unique<PhotometricFactor>(
            PoseKey(image.frame), ExposureKey(image.frame), ColourCorners(*cell), *cell, h_, p_cam,
            image.Colour(u, v).cast<double>(), colour));
      }
    }
  }

  // Priors towards the fused values on every vertex in the solve, and the SDF's second
  // differences where three vertices in a row are in it.
  void AddRegularisers() {
    for (const auto& [position, key] : sdf_) {
      const FieldVertex& v = field_.vertex(position);
      const double sigma =
          config_.prior_sigma_voxels * h_ / std::sqrt(std::max<double>(v.weight, 1e-3));
      graph_.AddFactor(std::make_unique<FieldPriorFactor>(key, Eigen::VectorXd::Constant(1, v.sdf),
                                                          NoiseModel::Isotropic(1, sigma)));
    }
    for (const auto& [position, key] : colour_) {
      const FieldVertex& v = field_.vertex(position);
      const double sigma = 0.1 / std::sqrt(std::max<double>(v.colour_weight, 1e-3));
      graph_.AddFactor(
          std::make_unique<FieldPriorFactor>(key, Eigen::VectorXd(v.AppearanceValue()),
                                             NoiseModel::Isotropic(kAppearanceSize, sigma)));
    }
    const NoiseModel curvature = NoiseModel::Isotropic(1, config_.curvature_sigma_voxels * h_);
    if (!config_.curvature_terms) return;
    for (int position : surface_vertices_) {
      const Key key = sdf_.at(position);
      const Eigen::Vector3i index = field_.vertex(position).index;
      for (int axis = 0; axis < 3; ++axis) {
        const Eigen::Vector3i e = Eigen::Vector3i::Unit(axis);
        const int minus = field_.Find(index - e), plus = field_.Find(index + e);
        if (minus < 0 || plus < 0 || !sdf_.count(minus) || !sdf_.count(plus)) continue;
        graph_.AddFactor(std::make_unique<FieldCurvatureFactor>(sdf_.at(minus), key, sdf_.at(plus),
                                                                1, curvature));
      }
    }
  }

  // Copies the solved vertex values back into the field.
  void WriteBack() {
    for (const auto& [position, key] : sdf_) {
      field_.vertex(position).sdf = static_cast<float>(graph_.BlockValues(key, 0)[0]);
    }
    for (const auto& [position, key] : colour_) {
      const std::vector<double> values = graph_.BlockValues(key, 0);
      field_.vertex(position).appearance =
          Eigen::Map<const Appearance>(values.data()).cast<float>();
    }
  }

  size_t NumFreeVertices() const { return sdf_.size() + colour_.size(); }
  int samples_tried() const { return samples_tried_; }
  int samples_used() const { return samples_used_; }

 private:
  std::optional<Eigen::Vector3i> Cell(const Eigen::Vector3d& x_srf) const {
    if (!field_.ObservedCell(x_srf)) return std::nullopt;
    return factors::CellOf(x_srf, h_);
  }
  // The corners of a cell that holds an observed surface point: the SDF's second differences
  // are taken there (where the surface is), not across the whole band.
  void MarkSurfaceCell(const Eigen::Vector3i& base) {
    for (int c = 0; c < factors::kCellCorners; ++c) {
      surface_vertices_.insert(field_.Find(base + factors::CellCornerOffset(c)));
    }
  }
  bool ColourObserved(const Eigen::Vector3i& base) const {
    for (int c = 0; c < factors::kCellCorners; ++c) {
      const int p = field_.Find(base + factors::CellCornerOffset(c));
      if (p < 0 || field_.vertex(p).colour_weight <= 0.0) return false;
    }
    return true;
  }
  std::array<Key, 8> SdfCorners(const Eigen::Vector3i& base) {
    return CornerVariables(base, kSdfKey, sdf_, [](const FieldVertex& v) {
      return Eigen::VectorXd::Constant(1, v.sdf);
    });
  }
  std::array<Key, 8> ColourCorners(const Eigen::Vector3i& base) {
    return CornerVariables(base, kColourKey, colour_, [](const FieldVertex& v) {
      return Eigen::VectorXd(v.AppearanceValue());
    });
  }
  // The keys of the cell's corner variables of one kind, each made (from the vertex's current
  // value) the first time a factor needs it.
  template <class InitialValue>
  std::array<Key, 8> CornerVariables(const Eigen::Vector3i& base, char type,
                                     std::unordered_map<int, Key>& made, InitialValue value) {
    std::array<Key, 8> keys;
    for (int c = 0; c < factors::kCellCorners; ++c) {
      const int p = field_.Find(base + factors::CellCornerOffset(c));
      auto it = made.find(p);
      if (it == made.end()) {
        const Eigen::Vector3i& index = field_.vertex(p).index;
        const Key key = VoxelKey(type, index.x(), index.y(), index.z());
        graph_.AddVariable(key, std::make_unique<VectorVariable>(value(field_.vertex(p))));
        it = made.emplace(p, key).first;
      }
      keys[c] = it->second;
    }
    return keys;
  }

  VoxelField& field_;
  const ReconConfig& config_;
  double h_;
  FactorGraph graph_;
  std::unordered_map<int, Key> sdf_;     // field position -> variable
  std::unordered_map<int, Key> colour_;  // field position -> variable
  std::set<int> surface_vertices_;       // field positions, ordered (deterministic factor order)
  int samples_tried_ = 0;
  int samples_used_ = 0;  // with an observed cell
};

}  // namespace

double SurfaceDisplacement(const SE3& T_cam_srf_before, const SE3& T_cam_srf_after, double radius) {
  const SE3 D = T_cam_srf_after.Inverse() * T_cam_srf_before;
  return D.translation().norm() + SO3Log(D.rotation()).norm() * radius;
}

double ChooseVoxelSize(double diagonal, const ReconConfig& config) {
  const double h = std::isfinite(diagonal) && diagonal > 0.0 ? diagonal / config.voxels_per_diagonal
                                                             : config.max_voxel_size;
  return std::clamp(h, config.min_voxel_size, config.max_voxel_size);
}

double KeyframeExtent(const std::vector<RoundKeyframe>& keyframes) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const RoundKeyframe& k : keyframes) {
    const KeyframeImage image = k.image->Unpack();
    const SE3 T_srf_cam = k.T_cam_srf.Inverse();
    for (int v = 0; v < image.height; v += 2) {
      for (int u = 0; u < image.width; u += 2) {
        const float d = image.Depth(u, v);
        if (d <= 0.0f) continue;
        const Eigen::Vector3d p = T_srf_cam * image.BackProject(u, v, d);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  return (hi.array() >= lo.array()).all() ? (hi - lo).norm() : 0.0;
}

namespace {

// Diagonal of the bounding box of the field's observed vertices (metres).
double FieldExtent(const VoxelField& field) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const FieldVertex& v : field.vertices()) {
    if (v.weight <= 0.0) continue;
    lo = lo.cwiseMin(field.Position(v.index));
    hi = hi.cwiseMax(field.Position(v.index));
  }
  return (hi.array() >= lo.array()).all() ? (hi - lo).norm() : 0.0;
}

// The pass's starting field: empty, a copy of the base, or the base itself when `take_base` (the
// round's last pass) and nobody else holds it.
std::shared_ptr<VoxelField> NewField(double voxel_size, const ReconConfig& config,
                                     std::shared_ptr<VoxelField>& base, bool take_base) {
  if (base) {
    if (base->voxel_size() != voxel_size) {
      throw std::invalid_argument("RunReconstructionRound: base field of another voxel size");
    }
    if (take_base && base.use_count() == 1) return std::move(base);
    return std::make_shared<VoxelField>(*base);
  }
  return std::make_shared<VoxelField>(voxel_size, config.truncation_voxels * voxel_size);
}

// One pass: fuse with the current poses, build the factors, solve; the free poses of `keyframes`
// are updated in place when the solve is usable.
void RunPass(std::vector<RoundKeyframe>& keyframes, const std::vector<RoundKeyframe>& tracked,
             double voxel_size, const ReconConfig& config, std::shared_ptr<VoxelField>& base,
             bool last_pass, RoundResult& result) {
  auto start = Clock::now();
  result.field.reset();  // the previous pass's field goes before the next one is made
  result.field = NewField(voxel_size, config, base, last_pass);
  VoxelField& field = *result.field;
  for (const RoundKeyframe& k : keyframes) FuseKeyframe(k.image->Unpack(), k.T_cam_srf, field);
  field.ShrinkToFit();
  result.stats.fusion_s += Seconds(start);
  result.stats.vertices = field.size();

  start = Clock::now();
  RoundGraph round_graph(field, config);
  const double radius = 0.5 * FieldExtent(field);
  bool exposure_fixed = false;
  for (size_t i = 0; i < keyframes.size(); ++i) {
    const RoundKeyframe& k = keyframes[i];
    // One exposure is the reference (gain 1, bias 0): a constant keyframe's when there is one.
    const bool fix = !exposure_fixed && (!k.free || i + 1 == keyframes.size());
    round_graph.AddKeyframe(k, tracked[i].T_cam_srf, radius, fix);
    exposure_fixed = exposure_fixed || fix;
  }
  // The round's sample budget, shared by its keyframes.
  const int per_keyframe =
      std::min(config.samples_per_keyframe,
               config.round_samples / std::max<int>(1, static_cast<int>(keyframes.size())));
  for (const RoundKeyframe& k : keyframes) round_graph.AddObservations(k, per_keyframe);
  round_graph.AddRegularisers();
  result.stats.build_s += Seconds(start);
  result.stats.free_vertices = round_graph.NumFreeVertices();
  result.stats.residuals = round_graph.graph().NumFactors();
  result.stats.samples = round_graph.samples_tried();
  result.stats.samples_in_field = round_graph.samples_used();
  if (round_graph.graph().NumFactors() == 0) {
    result.stats.termination = "NO_SAMPLES";
    return;
  }

  CeresBackendOptions options;
  options.linear_solver = CeresBackendOptions::LinearSolver::kCgnr;
  options.max_iterations = config.iterations;
  options.max_linear_solver_iterations = 100;
  const SolveReport report = CeresBackend(options).Solve(round_graph.graph());
  result.stats.solve_s += report.time_s;
  result.stats.iterations += report.iterations;
  if (result.stats.initial_cost == 0.0) result.stats.initial_cost = report.initial_cost;
  result.stats.final_cost = report.final_cost;
  result.stats.termination = report.termination;
  if (!report.usable) return;
  round_graph.WriteBack();
  for (RoundKeyframe& k : keyframes) {
    if (k.free) k.T_cam_srf = round_graph.graph().PoseValue(PoseKey(k.image->frame()));
  }
}

}  // namespace

RoundResult RunReconstructionRound(const std::vector<RoundKeyframe>& keyframes, double voxel_size,
                                   const ReconConfig& config, int round,
                                   std::shared_ptr<VoxelField> base) {
  const auto start = Clock::now();
  RoundResult result;
  result.stats.round = round;
  result.stats.keyframes = static_cast<int>(keyframes.size());
  for (const RoundKeyframe& k : keyframes) result.stats.free_keyframes += k.free ? 1 : 0;
  const bool solve =
      config.iterations > 0 && config.samples_per_keyframe > 0 && config.round_samples > 0;
  std::vector<RoundKeyframe> current = keyframes;
  if (!solve) {
    result.field = NewField(voxel_size, config, base, /*take_base=*/true);
    for (const RoundKeyframe& k : current) {
      FuseKeyframe(k.image->Unpack(), k.T_cam_srf, *result.field);
    }
    result.field->ShrinkToFit();
    result.stats.fusion_s = Seconds(start);
    result.stats.vertices = result.field->size();
    result.stats.termination = "NOT_RUN";
  } else {
    // Later passes fuse with the poses the earlier ones refined, so the field stops carrying
    // the initial pose errors (the prior holds each pass's field near its fused values).
    const bool free = result.stats.free_keyframes > 0;
    if (free && config.coarse_passes > 0) {
      // Coarse to fine: the round's keyframes alone (the base is at the fine size), a wider
      // band and pose priors as wide as the coarse voxels.
      const auto coarse_start = Clock::now();
      std::shared_ptr<VoxelField> no_base;
      for (int pass = 0; pass < config.coarse_passes; ++pass) {
        RunPass(current, keyframes, config.coarse_factor * voxel_size, config, no_base,
                /*last_pass=*/false, result);
      }
      result.stats.coarse_s = Seconds(coarse_start);
    }
    const int passes = free ? config.passes : 1;
    for (int pass = 0; pass < passes; ++pass) {
      RunPass(current, keyframes, voxel_size, config, base, pass + 1 == passes, result);
    }
  }
  result.target_radius = 0.5 * FieldExtent(*result.field);
  for (size_t i = 0; i < keyframes.size(); ++i) {
    if (!keyframes[i].free || !solve) continue;
    const SE3& T = current[i].T_cam_srf;
    result.refined[keyframes[i].image->frame()] = T;
    result.stats.max_pose_update_m =
        std::max(result.stats.max_pose_update_m,
                 SurfaceDisplacement(keyframes[i].T_cam_srf, T, result.target_radius));
  }
  result.stats.field_bytes = result.field->MemoryBytes();
  result.stats.total_s = Seconds(start);
  return result;
}

}  // namespace ncslam::recon
