#include "ncslam/recon/tsdf_fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "ncslam/factors/field_cell.h"

namespace ncslam::recon {
namespace {

// Adds the corners of the cells the ray crosses within +-truncation of the measured point.
int AllocateAlongRay(const Eigen::Vector3d& p_obj, const Eigen::Vector3d& ray_obj,
                     VoxelField& field) {
  const double h = field.voxel_size(), band = field.truncation();
  const size_t before = field.size();
  Eigen::Vector3i last(INT32_MIN, INT32_MIN, INT32_MIN);
  for (double t = -band; t <= band + 1e-12; t += 0.5 * h) {
    const Eigen::Vector3i base = factors::CellOf(p_obj + t * ray_obj, h);
    if (base == last) continue;
    last = base;
    for (int c = 0; c < factors::kCellCorners; ++c) {
      field.FindOrAdd(base + factors::CellCornerOffset(c));
    }
  }
  return static_cast<int>(field.size() - before);
}

// The pixel whose tangent plane gives a vertex projected at (u_f, v_f) its distance: the pixel
// it falls in when that one has a depth and a normal; else, when the pixel lies between two
// measured ones (left and right, above and below, or diagonally opposite), the nearer of them:
// a gap inside a measured surface, whose plane a neighbour gives as well. Without that, a lidar
// that returns every other row leaves half the vertices of a surface it measured without
// evidence (and the mesh, which needs every corner of a cell observed, with nothing). A pixel
// beside the silhouette has measured neighbours on one side only and stays empty, so the
// surface does not grow past its edges.
std::optional<std::pair<int, int>> MeasuredPixel(const KeyframeImage& image,
                                                 const std::vector<Eigen::Vector3f>& normals,
                                                 double u_f, double v_f) {
  const int u0 = static_cast<int>(std::lround(u_f)), v0 = static_cast<int>(std::lround(v_f));
  const auto measured = [&](int u, int v) {
    return image.InBounds(u, v) && image.Depth(u, v) > 0.0f &&
           normals[static_cast<size_t>(v) * image.width + u] != Eigen::Vector3f::Zero();
  };
  if (measured(u0, v0)) return std::make_pair(u0, v0);
  std::optional<std::pair<int, int>> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& [du, dv] :
       {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{1, -1}}) {
    if (!measured(u0 + du, v0 + dv) || !measured(u0 - du, v0 - dv)) continue;
    for (const int sign : {1, -1}) {
      const int u = u0 + sign * du, v = v0 + sign * dv;
      const double distance = (u - u_f) * (u - u_f) + (v - v_f) * (v - v_f);
      if (distance < best_distance) {
        best_distance = distance;
        best = std::make_pair(u, v);
      }
    }
  }
  return best;
}

}  // namespace

std::vector<Eigen::Vector3f> DepthNormals(const KeyframeImage& image) {
  std::vector<Eigen::Vector3f> normals(image.depth.size(), Eigen::Vector3f::Zero());
  if (!image.normals.empty()) {
    for (size_t i = 0; i < normals.size(); ++i) normals[i] = image.Normal(i);
    return normals;
  }
  for (int v = 1; v + 1 < image.height; ++v) {
    for (int u = 1; u + 1 < image.width; ++u) {
      const float d = image.Depth(u, v);
      if (d <= 0.0f) continue;
      const float l = image.Depth(u - 1, v), r = image.Depth(u + 1, v);
      const float t = image.Depth(u, v - 1), b = image.Depth(u, v + 1);
      if (l <= 0.0f || r <= 0.0f || t <= 0.0f || b <= 0.0f) continue;
      const Eigen::Vector3d du = image.BackProject(u + 1, v, r) - image.BackProject(u - 1, v, l);
      const Eigen::Vector3d dv = image.BackProject(u, v + 1, b) - image.BackProject(u, v - 1, t);
      Eigen::Vector3d n = du.cross(dv);
      if (!(n.norm() > 0.0)) continue;
      n.normalize();
      if (n.dot(image.BackProject(u, v, 1.0)) > 0.0) n = -n;
      normals[static_cast<size_t>(v) * image.width + u] = n.cast<float>();
    }
  }
  return normals;
}

FusionStats FuseKeyframe(const KeyframeImage& image, const SE3& T_cam_obj, VoxelField& field,
                         const FusionOptions& options) {
  ValidateKeyframeImage(image);
  FusionStats stats;
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  const double h = field.voxel_size(), band = field.truncation();
  const double fx = image.K(0, 0);

  // 1. Allocation. Pixels closer together than half a voxel add nothing new: skip them.
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float d = image.Depth(u, v);
      if (d <= 0.0f) continue;
      const int stride = std::max(1, static_cast<int>(0.5 * h * fx / d));
      if (u % stride != 0 || v % stride != 0) continue;
      const Eigen::Vector3d p_cam = image.BackProject(u, v, d);
      const Eigen::Vector3d ray_obj = T_obj_cam.rotation() * p_cam.normalized();
      stats.allocated += AllocateAlongRay(T_obj_cam * p_cam, ray_obj, field);
      ++stats.pixels;
    }
  }

  // 2. Projective update of every vertex, by its distance to the tangent plane of the pixel it
  // projects to: exact for a planar patch wherever in the pixel the vertex falls (the plain
  // projective distance d - z overestimates it on slanted surfaces by 1 / cos, and errs by
  // the depth change across a pixel); grazing measurements weigh less.
  const std::vector<Eigen::Vector3f> normals = DepthNormals(image);
  for (size_t i = 0; i < field.size(); ++i) {
    FieldVertex& vertex = field.vertex(static_cast<int>(i));
    const Eigen::Vector3d x_cam = T_cam_obj * field.Position(vertex.index);
    if (x_cam.z() <= 0.0) continue;
    const double u_f = image.K(0, 0) * x_cam.x() / x_cam.z() + image.K(0, 2);
    const double v_f = image.K(1, 1) * x_cam.y() / x_cam.z() + image.K(1, 2);
    const auto pixel = MeasuredPixel(image, normals, u_f, v_f);
    if (!pixel) continue;
    const auto [u, v] = *pixel;
    const float d = image.Depth(u, v);
    const Eigen::Vector3d n_cam = normals[static_cast<size_t>(v) * image.width + u].cast<double>();
    const Eigen::Vector3d p_cam = image.BackProject(u, v, d);
    const double cosine = -n_cam.dot(p_cam.normalized());
    if (cosine < options.min_incidence_cos) continue;  // MeasuredPixel: a depth, a normal
    double s = n_cam.dot(x_cam - p_cam);
    if (s < -band) continue;
    s = std::min(s, band);
    // Behind the surface the evidence fades (linearly from one voxel behind to the band's
    // end, as Voxblox does): a vertex a few centimetres behind one face may be outside another
    // (edges and corners), and full-weight negative updates there grow the surface outwards.
    const double behind = s < -h ? (band + s) / (band - h) : 1.0;
    const double w = vertex.weight, w_new = cosine * cosine * behind;
    if (w_new <= 0.0) continue;
    vertex.sdf = static_cast<float>((w * vertex.sdf + w_new * s) / (w + w_new));
    vertex.weight = static_cast<float>(std::min(w + w_new, options.max_weight));
    if (std::abs(s) < 0.5 * band) {
      const double cw = vertex.colour_weight;
      const Eigen::Vector3d rgb = image.Colour(u, v).cast<double>();
      const Eigen::Vector3d mean =
          (cw * vertex.appearance.head<3>().cast<double>() + w_new * rgb) / (cw + w_new);
      vertex.appearance.head<3>() = mean.cast<float>();
      vertex.colour_weight = static_cast<float>(std::min(cw + w_new, options.max_weight));
    }
    ++stats.updated;
  }
  return stats;
}

}  // namespace ncslam::recon
