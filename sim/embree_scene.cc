#include "ncslam/sim/embree_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ncslam::sim {
namespace {

struct TrianglePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, counter-clockwise; 0: degenerate
  double offset = 0.0;                               // normal . p for every point p of the plane
};

void SetRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, RTCRay* ray) {
  ray->org_x = static_cast<float>(origin.x());
  ray->org_y = static_cast<float>(origin.y());
  ray->org_z = static_cast<float>(origin.z());
  ray->dir_x = static_cast<float>(direction.x());
  ray->dir_y = static_cast<float>(direction.y());
  ray->dir_z = static_cast<float>(direction.z());
  ray->tnear = 0.0f;
  ray->tfar = std::numeric_limits<float>::infinity();
  ray->time = 0.0f;
  ray->mask = ~0u;
  ray->id = 0;
  ray->flags = 0;
}

// One Embree device for the whole process, shared by every scene: a device per scene holds its
// own resources, and the TRFE training's 1000+ shapes (one scene each) ran out of them
// (rtcNewDevice failed with RTC_ERROR_UNKNOWN). Embree devices may create scenes from several
// threads at once.
RTCDevice SharedDevice() {
  static const RTCDevice device = rtcNewDevice(nullptr);
  if (device == nullptr) {
    throw std::runtime_error("EmbreeScene: cannot create the Embree device (error " +
                             std::to_string(rtcGetDeviceError(nullptr)) + ")");
  }
  return device;
}

}  // namespace

struct EmbreeScene::Impl {
  RTCScene scene = nullptr;
  std::vector<TrianglePlane> planes;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }
};

EmbreeScene::EmbreeScene(const io::Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->planes.resize(mesh.NumTriangles());
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    const Eigen::Vector3d p0 = mesh.vertices.row(mesh.triangles(i, 0)).transpose();
    const Eigen::Vector3d p1 = mesh.vertices.row(mesh.triangles(i, 1)).transpose();
    const Eigen::Vector3d p2 = mesh.vertices.row(mesh.triangles(i, 2)).transpose();
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() > 0.0) {
      impl_->planes[i].normal = n.normalized();
      impl_->planes[i].offset = impl_->planes[i].normal.dot(p0);
    }
  }

  RTCDevice device = SharedDevice();
  RTCScene scene = impl_->scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  if (mesh.NumTriangles() > 0) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.NumVertices()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.NumTriangles()));
    if (vertices == nullptr || indices == nullptr) {
      rtcReleaseGeometry(geometry);
      throw std::runtime_error("EmbreeScene: Embree cannot allocate the mesh buffers");
    }
    for (int i = 0; i < mesh.NumVertices(); ++i) {
      for (int c = 0; c < 3; ++c) vertices[3 * i + c] = static_cast<float>(mesh.vertices(i, c));
    }
    for (int i = 0; i < mesh.NumTriangles(); ++i) {
      for (int c = 0; c < 3; ++c) indices[3 * i + c] = static_cast<unsigned>(mesh.triangles(i, c));
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene);
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error("EmbreeScene: Embree failed to build the BVH (error " +
                             std::to_string(error) + ")");
  }
}

EmbreeScene::~EmbreeScene() = default;

bool EmbreeScene::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            RayHit* hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit ray_hit;
  SetRay(origin, direction, &ray_hit.ray);
  ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  ray_hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &ray_hit);
  if (ray_hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  hit->triangle = static_cast<int>(ray_hit.hit.primID);
  hit->barycentric_u = ray_hit.hit.u;
  hit->barycentric_v = ray_hit.hit.v;
  hit->t = ray_hit.ray.tfar;
  const TrianglePlane& plane = impl_->planes[hit->triangle];
  const double n_dot_d = plane.normal.dot(direction);
  if (n_dot_d != 0.0) {
    const double t = (plane.offset - plane.normal.dot(origin)) / n_dot_d;
    if (std::isfinite(t) && t > 0.0) hit->t = t;
    hit->normal = plane.normal;
  } else {  // degenerate triangle, or seen exactly edge-on: Embree's own normal
    hit->normal = Eigen::Vector3d(ray_hit.hit.Ng_x, ray_hit.hit.Ng_y, ray_hit.hit.Ng_z);
    hit->normal.normalize();
  }
  return true;
}

bool EmbreeScene::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  SetRay(origin, direction, &ray);
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf when something is hit
}

}  // namespace ncslam::sim
