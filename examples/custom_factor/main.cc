// A factor of your own next to the library's, solved with CeresBackend.
//
// The scene: a camera looks at a target from two places. Pose 0 (T_cam0_obj) is known well; pose
// 1 (T_cam1_obj) is what we want. The measurements:
//   - 3D points of the target seen from both places (library: PointToPointFactor),
//   - a prior on pose 0 (library: PosePriorFactor),
//   - from place 1, a laser range finder's distance to a marker at a known point of the target
//     (our own RangeFactor, written with MakePoseFactor: a residual on a pose, nothing else).
// The program makes noisy measurements from a known answer, solves, prints the recovered pose
// and exits with 1 when it is not close to the answer.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/factor_graph.h"
#include "ncslam/factors/point_to_point_factor.h"
#include "ncslam/factors/pose_factor.h"
#include "ncslam/factors/pose_prior_factor.h"

using namespace ncslam;

// Our factor's residual: measured range minus predicted range (metres, 1 row). The pose arrives
// as a PoseT<T>; T is double or a Ceres jet (automatic differentiation), so every number in the
// computation is a T. T_cam_obj * point works with a double point.
struct RangeToMarker {
  template <class T>
  bool operator()(const PoseT<T>& T_cam_obj, T* residual) const {
    const Eigen::Matrix<T, 3, 1> marker_cam = T_cam_obj * marker_obj;
    residual[0] = marker_cam.norm() - T(measured_range);
    return true;
  }
  Eigen::Vector3d marker_obj;  // where the marker is on the target (object frame, metres)
  double measured_range;       // metres
};

int main() {
  std::mt19937 rng(1);
  std::normal_distribution<double> point_noise(0.0, 0.002), range_noise(0.0, 0.003);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);

  // 1. The answer we will try to recover, and the first pose.
  const SE3 T_cam0_obj(SO3Exp(Eigen::Vector3d(0.1, -0.2, 0.05)), Eigen::Vector3d(0.0, 0.1, 4.0));
  const SE3 T_cam1_obj(SO3Exp(Eigen::Vector3d(0.3, 0.4, -0.1)), Eigen::Vector3d(0.5, -0.2, 3.5));

  // 2. The graph's variables: one pose per camera place. Pose 1 starts from a wrong guess.
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_cam0_obj);
  graph.AddPose(PoseKey(1), SE3(SO3Exp(Eigen::Vector3d(0.2, 0.2, 0.0)), Eigen::Vector3d(0, 0, 3)));

  // 3. Library factors. The prior holds pose 0 (1 mm, 1 mrad): it fixes where the solution sits.
  graph.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(0), T_cam0_obj, 0.001, 0.001));
  // Matched points: p_i in camera 0 and p_j in camera 1 are the same point of the target. Every
  // fifth match is wrong by up to 30 cm; a Huber width of 1 cm keeps those from pulling hard.
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d p_obj(uniform(rng), uniform(rng), 0.5 * uniform(rng));
    Eigen::Vector3d p_cam0 = T_cam0_obj * p_obj, p_cam1 = T_cam1_obj * p_obj;
    for (int a = 0; a < 3; ++a) {
      p_cam0[a] += point_noise(rng);
      p_cam1[a] += point_noise(rng);
    }
    if (k % 5 == 0) p_cam1 += 0.3 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
    graph.AddFactor(std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_cam0, p_cam1,
                                                         /*huber_width=*/0.01));
  }

  // 4. Our own factor, three markers' ranges from place 1. Its noise model says how much a
  // range is worth: 3 mm standard deviation; the solver weighs the residual by 1 / 3 mm.
  const Eigen::Vector3d markers_obj[3] = {{0.8, 0.0, 0.2}, {-0.6, 0.7, 0.0}, {0.0, -0.9, -0.3}};
  for (const Eigen::Vector3d& marker_obj : markers_obj) {
    const double range = (T_cam1_obj * marker_obj).norm() + range_noise(rng);
    graph.AddFactor(MakePoseFactor</*kResiduals=*/1>(PoseKey(1), NoiseModel::Isotropic(1, 0.003),
                                                     RangeToMarker{marker_obj, range},
                                                     "RangeToMarker"));
  }

  // 5. Solve every variable of the graph, then read the result.
  const SolveReport report = CeresBackend().Solve(graph);
  std::printf("solve: %s\n", report.Brief().c_str());
  const SE3 T = graph.Get<PoseVariable>(PoseKey(1)).value();
  const double rotation_error = RotationGeodesicDistance(T.rotation(), T_cam1_obj.rotation());
  const double translation_error = (T.translation() - T_cam1_obj.translation()).norm();
  const Eigen::Vector3d phi = SO3Log(T.rotation());
  std::printf(
      "recovered T_cam1_obj: t = (%.4f, %.4f, %.4f) m, rotation vector = (%.4f, %.4f, %.4f)\n",
      T.translation().x(), T.translation().y(), T.translation().z(), phi.x(), phi.y(), phi.z());
  std::printf("error: %.3f degrees, %.1f mm\n", rotation_error * 180.0 / M_PI,
              translation_error * 1e3);

  // 6. The check: within 0.5 degrees and 1 cm of the answer.
  const bool ok = report.usable && rotation_error < 0.5 * M_PI / 180.0 && translation_error < 0.01;
  std::printf("custom_factor: %s\n", ok ? "OK" : "WRONG");
  return ok ? 0 : 1;
}
