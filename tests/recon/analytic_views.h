// Keyframe images of analytic shapes (a sphere, a box; ray casting), for the reconstruction's
// tests.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ncslam/core/se3.h"
#include "ncslam/recon/keyframe_image.h"

namespace ncslam::test {

struct Sphere {
  Eigen::Vector3d centre_obj = Eigen::Vector3d(0.1, -0.05, 0.02);
  double radius = 0.5;
  double Distance(const Eigen::Vector3d& x_obj) const {
    return (x_obj - centre_obj).norm() - radius;
  }
  // Colour varies smoothly with position (so the photometric terms see structure).
  Eigen::Vector3f Colour(const Eigen::Vector3d& x_obj) const {
    const Eigen::Vector3d n = (x_obj - centre_obj).normalized();
    return Eigen::Vector3f(0.5f + 0.4f * static_cast<float>(n.x()),
                           0.5f + 0.4f * static_cast<float>(n.y()),
                           0.5f + 0.4f * static_cast<float>(n.z()));
  }
};

// A camera at `range` metres from the object origin, looking at it from direction `from_obj`.
inline SE3 LookAtOrigin(const Eigen::Vector3d& from_obj, double range) {
  const Eigen::Vector3d z = (-from_obj).normalized();  // optical axis towards the origin
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_obj_cam;
  R_obj_cam << x, y, z;
  const SE3 T_obj_cam(Eigen::Quaterniond(R_obj_cam), range * from_obj.normalized());
  return T_obj_cam.Inverse();
}

// A width x height pinhole image with nothing in it (principal point at the centre).
inline recon::KeyframeImage EmptyImage(int frame, int width, int height, double focal) {
  recon::KeyframeImage image;
  image.frame = frame;
  image.width = width;
  image.height = height;
  image.K << focal, 0, 0.5 * (width - 1), 0, focal, 0.5 * (height - 1), 0, 0, 1;
  image.depth.assign(static_cast<size_t>(width) * height, 0.0f);
  image.rgb.assign(static_cast<size_t>(width) * height, recon::PackedColour::Zero());
  return image;
}

// The sphere seen by a width x height pinhole camera at T_cam_obj.
inline recon::KeyframeImage RenderSphere(const Sphere& sphere, const SE3& T_cam_obj, int frame,
                                         int width = 160, int height = 120, double focal = 150.0) {
  recon::KeyframeImage image = EmptyImage(frame, width, height, focal);
  const Eigen::Vector3d c_cam = T_cam_obj * sphere.centre_obj;
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray = image.BackProject(u, v, 1.0);  // z = 1
      const double a = ray.squaredNorm(), b = -2.0 * ray.dot(c_cam);
      const double c = c_cam.squaredNorm() - sphere.radius * sphere.radius;
      const double disc = b * b - 4 * a * c;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      if (t <= 0) continue;
      const size_t i = static_cast<size_t>(v) * width + u;
      image.depth[i] = static_cast<float>(t);
      image.rgb[i] = recon::KeyframeImage::PackColour(sphere.Colour(T_obj_cam * (t * ray)));
    }
  }
  return image;
}

// An axis-aligned box with a smooth colour pattern (so colour also constrains motion along faces).
struct Box {
  Eigen::Vector3d centre_obj = Eigen::Vector3d(0.05, -0.03, 0.02);
  Eigen::Vector3d half = Eigen::Vector3d(0.5, 0.3, 0.2);
  double Distance(const Eigen::Vector3d& x_obj) const {
    const Eigen::Vector3d q = (x_obj - centre_obj).cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
  Eigen::Vector3f Colour(const Eigen::Vector3d& x_obj) const {
    const Eigen::Vector3d p = x_obj - centre_obj;
    return Eigen::Vector3f(0.5f + 0.3f * static_cast<float>(std::sin(12.0 * p.x())),
                           0.5f + 0.3f * static_cast<float>(std::sin(12.0 * p.y())),
                           0.5f + 0.3f * static_cast<float>(std::sin(12.0 * p.z())));
  }
};

// The box seen by a width x height pinhole camera at T_cam_obj (slab ray casting).
inline recon::KeyframeImage RenderBox(const Box& box, const SE3& T_cam_obj, int frame,
                                      int width = 160, int height = 120, double focal = 150.0) {
  recon::KeyframeImage image = EmptyImage(frame, width, height, focal);
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  const Eigen::Vector3d origin = T_obj_cam.translation() - box.centre_obj;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray_cam = image.BackProject(u, v, 1.0);  // z = 1
      const Eigen::Vector3d dir = T_obj_cam.rotation() * ray_cam;
      double t_near = -1e18, t_far = 1e18;
      for (int a = 0; a < 3; ++a) {
        const double t1 = (-box.half[a] - origin[a]) / dir[a];
        const double t2 = (box.half[a] - origin[a]) / dir[a];
        t_near = std::max(t_near, std::min(t1, t2));
        t_far = std::min(t_far, std::max(t1, t2));
      }
      if (t_near > t_far || t_near <= 0) continue;
      const size_t i = static_cast<size_t>(v) * width + u;
      image.depth[i] = static_cast<float>(t_near);  // z, since ray_cam has z = 1
      image.rgb[i] = recon::KeyframeImage::PackColour(box.Colour(T_obj_cam * (t_near * ray_cam)));
    }
  }
  return image;
}

// How far the estimate moves the target's surface: the largest displacement of the box's
// corners between the two poses (object space; a camera-centre distance would mostly measure
// the 3 m lever arm of a rotation).
inline double BoxPoseError(const SE3& T_cam_obj_estimate, const SE3& T_cam_obj_truth,
                           const Box& box = Box()) {
  const SE3 T_delta = T_cam_obj_estimate.Inverse() * T_cam_obj_truth;
  double worst = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d x = box.centre_obj + box.half.cwiseProduct(Eigen::Vector3d(
                                                   c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
    worst = std::max(worst, (T_delta * x - x).norm());
  }
  return worst;
}

}  // namespace ncslam::test
