#include "ncslam/eval/observed_surface.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace ncslam::eval {

void MarkObservedPoints(const io::PointMatrix& points_obj, const io::PointMatrix& normals_obj,
                        const DepthView& view, const ObservedSurfaceOptions& options,
                        std::vector<std::uint8_t>& observed) {
  if (observed.size() != static_cast<size_t>(points_obj.rows())) {
    throw std::invalid_argument("MarkObservedPoints: one flag per point expected");
  }
  const bool facing = normals_obj.rows() > 0;
  if (facing && normals_obj.rows() != points_obj.rows()) {
    throw std::invalid_argument("MarkObservedPoints: one normal per point expected");
  }
  const size_t pixels = static_cast<size_t>(view.width) * static_cast<size_t>(view.height);
  if (view.width <= 0 || view.height <= 0 || view.depth.size() != pixels ||
      (!view.mask.empty() && view.mask.size() != pixels)) {
    throw std::invalid_argument("MarkObservedPoints: the depth (and mask) must be width x height");
  }
  const Eigen::Matrix3d R = view.T_cam_obj.rotation().toRotationMatrix();
  const Eigen::Vector3d& t = view.T_cam_obj.translation();
  const double fx = view.K(0, 0), fy = view.K(1, 1), cx = view.K(0, 2), cy = view.K(1, 2);
  const double skew = view.K(0, 1);
  // Each thread marks its own rows: no two write the same flag.
  const auto mark = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i) {
      if (observed[static_cast<size_t>(i)] != 0) continue;
      const Eigen::Vector3d p_cam = R * points_obj.row(i).transpose() + t;
      const double z = p_cam.z();
      if (!(z > 0.0)) continue;
      const double u = std::round((fx * p_cam.x() + skew * p_cam.y()) / z + cx);
      const double v = std::round(fy * p_cam.y() / z + cy);
      if (!(u >= 0.0 && v >= 0.0 && u < view.width && v < view.height)) continue;
      const size_t pixel =
          static_cast<size_t>(v) * static_cast<size_t>(view.width) + static_cast<size_t>(u);
      if (!view.mask.empty() && view.mask[pixel] == 0) continue;
      const double measured = view.depth[pixel];
      if (!(measured > 0.0) || !std::isfinite(measured)) continue;
      const double tolerance = std::max(options.tolerance, options.relative_tolerance * z);
      if (!(std::abs(measured - z) <= tolerance)) continue;
      if (facing) {
        const Eigen::Vector3d n_cam = R * normals_obj.row(i).transpose();
        if (!(std::abs(n_cam.dot(p_cam)) >= options.min_incidence_cos * p_cam.norm())) continue;
      }
      observed[static_cast<size_t>(i)] = 1;
    }
  };
  const Eigen::Index n = points_obj.rows();
  int threads = options.num_threads > 0 ? options.num_threads
                                        : static_cast<int>(std::thread::hardware_concurrency());
  threads =
      static_cast<int>(std::clamp<Eigen::Index>(threads, 1, std::max<Eigen::Index>(1, n / 65536)));
  std::vector<std::thread> workers;
  for (int k = 1; k < threads; ++k) {
    workers.emplace_back(mark, n * k / threads, n * (k + 1) / threads);
  }
  mark(0, n / threads);
  for (std::thread& worker : workers) worker.join();
}

}  // namespace ncslam::eval
