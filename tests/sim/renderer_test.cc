#include "ncslam/sim/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncslam/eval/primitive_meshes.h"
#include "tests/sim/sim_test_util.h"

namespace ncslam::sim {
namespace {

using test::DegToRad;
using test::MakeModel;
using test::MakeQuad;
using test::QuietSettings;

constexpr double kDepthTol = 1e-4;  // metres

Eigen::Vector3d PixelRay(const PinholeCamera& camera, int u, int v) {
  return camera.K.inverse() * Eigen::Vector3d(u, v, 1.0);
}

double Grey(const RenderedFrame& frame, int u, int v) {
  const std::size_t i = 3 * (static_cast<std::size_t>(v) * frame.width + u);
  return (frame.rgb[i] + frame.rgb[i + 1] + frame.rgb[i + 2]) / 3.0;
}

// The pixel nearest to the projection of p_cam.
Eigen::Vector2i Project(const PinholeCamera& camera, const Eigen::Vector3d& p_cam) {
  const Eigen::Vector3d uvw = camera.K * p_cam;
  return Eigen::Vector2i(static_cast<int>(std::lround(uvw.x() / uvw.z())),
                         static_cast<int>(std::lround(uvw.y() / uvw.z())));
}

bool InImage(const PinholeCamera& camera, const Eigen::Vector2i& px) {
  return px.x() >= 0 && px.y() >= 0 && px.x() < camera.width && px.y() < camera.height;
}

TEST(PinholeCamera, FromFovPutsThePrincipalPointAtTheImageCentre) {
  const PinholeCamera camera = PinholeCamera::FromFov(640, 480, DegToRad(60.0));
  EXPECT_NEAR(camera.K(0, 0), 320.0 / std::tan(DegToRad(30.0)), 1e-9);
  EXPECT_DOUBLE_EQ(camera.K(1, 1), camera.K(0, 0));
  EXPECT_DOUBLE_EQ(camera.K(0, 2), 319.5);
  EXPECT_DOUBLE_EQ(camera.K(1, 2), 239.5);
  EXPECT_EQ(camera.width, 640);
  EXPECT_EQ(camera.height, 480);
  EXPECT_THROW(PinholeCamera::FromFov(0, 480, 1.0), std::invalid_argument);
  EXPECT_THROW(PinholeCamera::FromFov(640, 480, M_PI), std::invalid_argument);
}

TEST(Renderer, FrontoParallelPlaneDepthIsItsDistance) {
  const Renderer renderer(MakeModel(MakeQuad(10.0)));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, DegToRad(60.0));
  const double z = 3.0;
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, z}), QuietSettings());
  ASSERT_EQ(frame.depth.size(), 160u * 120u);
  EXPECT_TRUE(frame.K.isApprox(camera.K));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
      ASSERT_EQ(frame.mask[i], 255) << u << ", " << v;
      ASSERT_NEAR(frame.depth[i], z, kDepthTol) << u << ", " << v;  // z, not the range
      ASSERT_NEAR(frame.incidence_cos[i], 1.0 / PixelRay(camera, u, v).norm(), 1e-5);
    }
  }
}

TEST(Renderer, TiltedPlaneDepthMatchesTheRayPlaneIntersection) {
  const double h = 20.0;
  const Renderer renderer(MakeModel(MakeQuad(h)));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, DegToRad(60.0));
  const Eigen::Matrix3d R_cam_obj = (Eigen::AngleAxisd(DegToRad(20.0), Eigen::Vector3d::UnitX()) *
                                     Eigen::AngleAxisd(DegToRad(35.0), Eigen::Vector3d::UnitY()))
                                        .toRotationMatrix();
  const SE3 T_cam_obj(R_cam_obj, {0.2, -0.1, 4.0});
  const RenderedFrame frame = renderer.Render(camera, T_cam_obj, QuietSettings());
  const Eigen::Vector3d n_cam = R_cam_obj.col(2);
  const Eigen::Vector3d p0_cam = T_cam_obj.translation();
  int checked = 0;
  for (int v = 0; v < camera.height; v += 3) {
    for (int u = 0; u < camera.width; u += 3) {
      const Eigen::Vector3d ray = PixelRay(camera, u, v);
      const double t = n_cam.dot(p0_cam) / n_cam.dot(ray);
      const Eigen::Vector3d p_obj = T_cam_obj.Inverse() * (t * ray);
      const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
      if (t <= 0.0 || std::abs(p_obj.x()) > 0.99 * h || std::abs(p_obj.y()) > 0.99 * h) continue;
      ASSERT_EQ(frame.mask[i], 255) << u << ", " << v;
      ASSERT_NEAR(frame.depth[i], t * ray.z(), kDepthTol) << u << ", " << v;
      ASSERT_NEAR(frame.incidence_cos[i], std::abs(n_cam.dot(ray.normalized())), 1e-5);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
}

TEST(Renderer, BoxDepthMatchesTheRaySlabIntersection) {
  const Eigen::Vector3d size(1.2, 0.8, 0.5);
  const Renderer renderer(MakeModel(eval::MakeBox(size)));
  const PinholeCamera camera = PinholeCamera::FromFov(200, 150, DegToRad(40.0));
  const Eigen::Matrix3d R_cam_obj =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const SE3 T_cam_obj(R_cam_obj, {0.1, 0.05, 5.0});
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  const RenderedFrame frame = renderer.Render(camera, T_cam_obj, QuietSettings());
  const Eigen::Vector3d h = 0.5 * size;
  int hits = 0, mask_mismatches = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray_cam = PixelRay(camera, u, v);
      const Eigen::Vector3d o = T_obj_cam.translation();
      const Eigen::Vector3d d = T_obj_cam.RotationMatrix() * ray_cam;
      double t_near = -1e30, t_far = 1e30;
      for (int a = 0; a < 3; ++a) {
        const double t0 = (-h[a] - o[a]) / d[a], t1 = (h[a] - o[a]) / d[a];
        t_near = std::max(t_near, std::min(t0, t1));
        t_far = std::min(t_far, std::max(t0, t1));
      }
      const bool analytic_hit = t_near <= t_far && t_near > 0.0;
      const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
      if (analytic_hit != (frame.mask[i] == 255)) {
        ++mask_mismatches;  // only a ray grazing an edge may fall either way
        continue;
      }
      if (!analytic_hit) continue;
      ++hits;
      ASSERT_NEAR(frame.depth[i], t_near * ray_cam.z(), kDepthTol) << u << ", " << v;
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_LE(mask_mismatches, hits / 500);
}

TEST(Renderer, ProjectedSurfacePointsLandOnTheMaskWithTheirDepth) {
  const io::Mesh sphere = eval::MakeIcosphere(0.8, 3);
  const Renderer renderer(MakeModel(sphere));
  const PinholeCamera camera = PinholeCamera::FromFov(640, 480, DegToRad(50.0));
  const SE3 T_cam_obj(
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1.0, 0.4).normalized()).toRotationMatrix(),
      {0.6, -0.3, 4.0});
  const RenderedFrame frame = renderer.Render(camera, T_cam_obj, QuietSettings());
  const double fx = camera.K(0, 0);
  int checked = 0;
  auto check = [&](const Eigen::Vector3d& p_obj, const Eigen::Vector3d& n_obj) {
    const Eigen::Vector3d p_cam = T_cam_obj * p_obj;
    const Eigen::Vector3d n_cam = T_cam_obj.rotation() * n_obj;
    const double facing = -n_cam.dot(p_cam.normalized());
    if (facing < 0.5) return;  // the back of the sphere, or too oblique for a tight bound
    const Eigen::Vector2i px = Project(camera, p_cam);
    ASSERT_TRUE(InImage(camera, px));
    const std::size_t i = static_cast<std::size_t>(px.y()) * camera.width + px.x();
    ASSERT_EQ(frame.mask[i], 255) << p_obj.transpose();
    // The pixel centre is up to 0.71 px from the projection; on a surface tilted by at most
    // 60 degrees that moves the depth by at most 0.71 * tan(60) pixel footprints.
    const double tolerance = 0.71 * std::sqrt(3.0) * p_cam.z() / fx + kDepthTol;
    ASSERT_NEAR(frame.depth[i], p_cam.z(), tolerance) << p_obj.transpose();
    ++checked;
  };
  for (int k = 0; k < sphere.NumTriangles(); ++k) {
    const Eigen::Vector3d a = sphere.vertices.row(sphere.triangles(k, 0)).transpose();
    const Eigen::Vector3d b = sphere.vertices.row(sphere.triangles(k, 1)).transpose();
    const Eigen::Vector3d c = sphere.vertices.row(sphere.triangles(k, 2)).transpose();
    check((a + b + c) / 3.0, (b - a).cross(c - a).normalized());
  }
  for (int k = 0; k < sphere.NumVertices(); ++k) {
    const Eigen::Vector3d p = sphere.vertices.row(k).transpose();
    check(p, p.normalized());
  }
  EXPECT_GT(checked, 250);
  // Far from the sphere's image there is nothing.
  const Eigen::Vector2i centre = Project(camera, T_cam_obj.translation());
  const int u_far = centre.x() > camera.width / 2 ? 5 : camera.width - 5;
  EXPECT_EQ(frame.mask[static_cast<std::size_t>(centre.y()) * camera.width + u_far], 0);
}

TEST(Renderer, NothingIsRenderedBehindOrOutsideTheCamera) {
  const Renderer renderer(MakeModel(eval::MakeBox({1.0, 1.0, 1.0})));
  const PinholeCamera camera = PinholeCamera::FromFov(120, 90, DegToRad(60.0));
  for (const Eigen::Vector3d& t : {Eigen::Vector3d(0.0, 0.0, -5.0), Eigen::Vector3d(30.0, 0.0, 5.0),
                                   Eigen::Vector3d(0.0, -40.0, 5.0)}) {
    const RenderedFrame frame =
        renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), t), QuietSettings());
    EXPECT_EQ(std::count(frame.mask.begin(), frame.mask.end(), 255), 0) << t.transpose();
    EXPECT_EQ(*std::max_element(frame.depth.begin(), frame.depth.end()), 0.0f);
    EXPECT_EQ(*std::max_element(frame.rgb.begin(), frame.rgb.end()), 0);
  }
  // The same box in front of the camera is seen (the test above can fail).
  const RenderedFrame seen =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 5.0}), QuietSettings());
  EXPECT_GT(std::count(seen.mask.begin(), seen.mask.end(), 255), 100);
}

TEST(Renderer, ACameraInsideTheModelSeesItsInnerFaces) {
  // The model surrounds the camera (no bounded image rectangle): every ray hits a back face.
  const Renderer renderer(MakeModel(eval::MakeBox({10.0, 10.0, 10.0})));
  const PinholeCamera camera = PinholeCamera::FromFov(80, 60, DegToRad(60.0));
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 0.0}), QuietSettings());
  for (std::size_t i = 0; i < frame.mask.size(); ++i) {
    ASSERT_EQ(frame.mask[i], 255) << i;
    ASSERT_NEAR(frame.depth[i], 5.0, kDepthTol) << i;  // the far face z = 5 fills the view
  }
  EXPECT_GT(frame.rgb[3 * (30 * 80 + 40)], 0);
}

TEST(Renderer, RenderingIntoAReusedFrameOverwritesEverything) {
  const Renderer renderer(MakeModel(eval::MakeIcosphere(0.8, 2)));
  const PinholeCamera camera = PinholeCamera::FromFov(120, 90, DegToRad(50.0));
  RenderSettings settings = QuietSettings();
  settings.star_field = true;
  const SE3 near(Eigen::Matrix3d::Identity(), {0.0, 0.0, 2.0});
  const SE3 far(Eigen::Matrix3d::Identity(), {0.5, 0.2, 6.0});
  RenderedFrame reused = renderer.Render(camera, near, settings);
  renderer.Render(camera, far, settings, &reused);
  const RenderedFrame fresh = renderer.Render(camera, far, settings);
  EXPECT_EQ(reused.rgb, fresh.rgb);
  EXPECT_EQ(reused.depth, fresh.depth);
  EXPECT_EQ(reused.mask, fresh.mask);
  EXPECT_EQ(reused.incidence_cos, fresh.incidence_cos);
}

TEST(Renderer, ImagesAreIdenticalForTheSameSettingsAndAnyThreadCount) {
  io::Mesh mesh = eval::MakeIcosphere(0.7, 3);
  test::AppendMesh(test::Translated(eval::MakeBox({0.3, 2.0, 0.05}), {0.0, 0.0, -0.9}), &mesh);
  const Renderer renderer(MakeModel(mesh));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, DegToRad(50.0));
  const SE3 T_cam_obj(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                      {0.1, 0.0, 3.5});
  RenderSettings settings;
  settings.samples_per_pixel = 4;
  settings.star_field = true;
  settings.sun_direction_cam = {0.6, -0.3, -0.5};
  settings.num_threads = 1;
  const RenderedFrame reference = renderer.Render(camera, T_cam_obj, settings);
  for (int threads : {1, 2, 3, 0}) {
    settings.num_threads = threads;
    const RenderedFrame frame = renderer.Render(camera, T_cam_obj, settings);
    EXPECT_EQ(frame.rgb, reference.rgb) << threads << " threads";
    EXPECT_EQ(frame.depth, reference.depth) << threads << " threads";
    EXPECT_EQ(frame.mask, reference.mask) << threads << " threads";
    EXPECT_EQ(frame.incidence_cos, reference.incidence_cos) << threads << " threads";
  }
}

TEST(Renderer, TheSunSideIsBrighterThanTheShadowedSide) {
  const Renderer renderer(MakeModel(eval::MakeIcosphere(1.0, 3)));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, DegToRad(50.0));
  RenderSettings settings = QuietSettings();
  settings.sun_direction_cam = {1.0, 0.0, 0.0};  // the sun to the right of the camera
  settings.earthshine = 0.0;
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 4.0}), settings);
  double lit = 0.0, dark = 0.0;
  int num_lit = 0, num_dark = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      if (frame.mask[static_cast<std::size_t>(v) * camera.width + u] != 255) continue;
      if (u > camera.width / 2 + 10) lit += Grey(frame, u, v), ++num_lit;
      if (u < camera.width / 2 - 10) dark += Grey(frame, u, v), ++num_dark;
    }
  }
  ASSERT_GT(num_lit, 200);
  ASSERT_GT(num_dark, 200);
  EXPECT_GT(lit / num_lit, dark / num_dark + 80.0);
  EXPECT_GT(dark / num_dark, 0.0);  // ambient still shows the night side
}

TEST(Renderer, AnOccluderCastsAHardShadowOnTheSurfaceBehindIt) {
  // A back-facing wall (normal +z, away from the camera: shaded with the flipped normal) at
  // z = 5 and a small box in front of it at z = 4; the sun is up-left behind the camera.
  io::Mesh mesh = MakeQuad(4.0);
  const Eigen::Vector3d box_centre(-0.3, 0.0, -1.0);  // object frame = camera frame - (0,0,5)
  test::AppendMesh(test::Translated(eval::MakeBox({0.3, 0.3, 0.3}), box_centre), &mesh);
  const Renderer renderer(MakeModel(mesh));
  const PinholeCamera camera = PinholeCamera::FromFov(320, 240, DegToRad(50.0));
  const SE3 T_cam_obj(Eigen::Matrix3d::Identity(), {0.0, 0.0, 5.0});
  RenderSettings settings = QuietSettings();
  settings.sun_direction_cam = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized();
  settings.earthshine = 0.0;
  const RenderedFrame frame = renderer.Render(camera, T_cam_obj, settings);
  // The shadow of the box centre on the wall: move from it away from the sun to z = 5.
  const Eigen::Vector3d box_cam = T_cam_obj * box_centre;
  const Eigen::Vector3d to_wall = -settings.sun_direction_cam.normalized();
  const Eigen::Vector3d shadow_cam = box_cam + (5.0 - box_cam.z()) / to_wall.z() * to_wall;
  const Eigen::Vector2i shadow_px = Project(camera, shadow_cam);
  const Eigen::Vector2i lit_px = Project(camera, {-shadow_cam.x(), shadow_cam.y(), 5.0});
  ASSERT_TRUE(InImage(camera, shadow_px));
  ASSERT_TRUE(InImage(camera, lit_px));
  EXPECT_NEAR(frame.depth[static_cast<std::size_t>(shadow_px.y()) * camera.width + shadow_px.x()],
              5.0, kDepthTol);  // the wall, not the box
  const double shadow = Grey(frame, shadow_px.x(), shadow_px.y());
  const double lit = Grey(frame, lit_px.x(), lit_px.y());
  EXPECT_GT(lit, 150.0);
  EXPECT_LT(shadow, 60.0);
  // Just outside the shadow's edge (box half-size 0.15 m), the wall is lit again.
  const Eigen::Vector2i beside_px = Project(camera, shadow_cam + Eigen::Vector3d(0.0, 0.3, 0.0));
  EXPECT_NEAR(Grey(frame, beside_px.x(), beside_px.y()), lit, 3.0);
}

TEST(Renderer, EarthshineFillsTheSideFacingTheEarth) {
  const Renderer renderer(MakeModel(eval::MakeIcosphere(1.0, 3)));
  const PinholeCamera camera = PinholeCamera::FromFov(120, 90, DegToRad(50.0));
  RenderSettings settings = QuietSettings();
  settings.sun_irradiance = 0.0;
  settings.earth_direction_cam = {0.0, 1.0, 0.0};  // below the camera (y down)
  settings.earthshine = 0.3;
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 4.0}), settings);
  const int u = camera.width / 2;
  const int top = camera.height / 2 - 15, bottom = camera.height / 2 + 15;
  ASSERT_EQ(frame.mask[static_cast<std::size_t>(top) * camera.width + u], 255);
  ASSERT_EQ(frame.mask[static_cast<std::size_t>(bottom) * camera.width + u], 255);
  EXPECT_GT(Grey(frame, u, bottom), Grey(frame, u, top) + 40.0);
}

TEST(Renderer, StarsAppearOnlyOnTheBackground) {
  const Renderer renderer(MakeModel(eval::MakeBox({2.0, 1.5, 1.0})));
  const PinholeCamera camera = PinholeCamera::FromFov(320, 240, DegToRad(50.0));
  const SE3 T_cam_obj(Eigen::Matrix3d::Identity(), {0.0, 0.0, 4.0});
  RenderSettings settings = QuietSettings();
  settings.star_density = 0.01;
  const RenderedFrame dark = renderer.Render(camera, T_cam_obj, settings);
  settings.star_field = true;
  const RenderedFrame stars = renderer.Render(camera, T_cam_obj, settings);
  settings.star_seed = 2;
  const RenderedFrame other_stars = renderer.Render(camera, T_cam_obj, settings);
  int num_stars = 0, num_target = 0;
  for (std::size_t i = 0; i < dark.mask.size(); ++i) {
    const bool changed = stars.rgb[3 * i] != dark.rgb[3 * i] ||
                         stars.rgb[3 * i + 1] != dark.rgb[3 * i + 1] ||
                         stars.rgb[3 * i + 2] != dark.rgb[3 * i + 2];
    if (dark.mask[i] == 255) {
      ++num_target;
      EXPECT_FALSE(changed) << "star on target pixel " << i;
    } else if (changed) {
      ++num_stars;
    }
  }
  ASSERT_GT(num_target, 5000);
  const double background = static_cast<double>(dark.mask.size() - num_target);
  EXPECT_GT(num_stars, 0.5 * settings.star_density * background);
  EXPECT_LE(num_stars, 1.0 * settings.star_density * dark.mask.size());
  EXPECT_NE(stars.rgb, other_stars.rgb);
  EXPECT_EQ(stars.mask, dark.mask);
}

TEST(Renderer, SupersamplingSmoothsColourButKeepsDepthAndMaskFromTheCentreRay) {
  const Renderer renderer(MakeModel(eval::MakeIcosphere(0.8, 3)));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, DegToRad(50.0));
  const SE3 T_cam_obj(Eigen::Matrix3d::Identity(), {0.0, 0.0, 3.0});
  RenderSettings settings = QuietSettings();
  const RenderedFrame single = renderer.Render(camera, T_cam_obj, settings);
  settings.samples_per_pixel = 4;
  const RenderedFrame super = renderer.Render(camera, T_cam_obj, settings);
  EXPECT_EQ(single.depth, super.depth);
  EXPECT_EQ(single.mask, super.mask);
  // Anti-aliased silhouette: some background pixels (centre ray missed) get partial colour.
  int partial = 0;
  for (std::size_t i = 0; i < single.mask.size(); ++i) {
    if (single.mask[i] == 0 && super.rgb[3 * i] > 0) ++partial;
  }
  EXPECT_GT(partial, 20);
}

TEST(Renderer, PlainMaterialsTakeTheVertexColours) {
  io::Mesh quad = MakeQuad(5.0);
  quad.colors.resize(4, 3);
  quad.colors.rowwise() = Eigen::Matrix<std::uint8_t, 1, 3>(255, 0, 0);
  const Renderer renderer(MakeModel(quad));
  const PinholeCamera camera = PinholeCamera::FromFov(40, 30, DegToRad(50.0));
  RenderSettings settings = QuietSettings();
  settings.sun_direction_cam = {0.0, 0.0, -1.0};
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 3.0}), settings);
  const std::size_t i = 3 * (15 * 40 + 20);
  EXPECT_GT(frame.rgb[i], 200);
  EXPECT_LT(frame.rgb[i + 1], 120);  // only the weak white specular highlight
  EXPECT_EQ(frame.rgb[i + 1], frame.rgb[i + 2]);
}

TEST(Renderer, InvalidSettingsAreRejected) {
  const Renderer renderer(MakeModel(eval::MakeBox({1.0, 1.0, 1.0})));
  const PinholeCamera camera = PinholeCamera::FromFov(40, 30, 1.0);
  const SE3 T_cam_obj(Eigen::Matrix3d::Identity(), {0.0, 0.0, 3.0});
  RenderSettings settings = QuietSettings();
  settings.samples_per_pixel = 2;
  EXPECT_THROW(renderer.Render(camera, T_cam_obj, settings), std::invalid_argument);
  settings = QuietSettings();
  settings.num_threads = -1;
  EXPECT_THROW(renderer.Render(camera, T_cam_obj, settings), std::invalid_argument);
  PinholeCamera empty = camera;
  empty.width = 0;
  EXPECT_THROW(renderer.Render(empty, T_cam_obj, QuietSettings()), std::invalid_argument);
}

TEST(Renderer, AnEmptyModelRendersNothing) {
  const Renderer renderer(MakeModel(io::Mesh()));
  const RenderedFrame frame =
      renderer.Render(PinholeCamera::FromFov(40, 30, 1.0),
                      SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 3.0}), QuietSettings());
  EXPECT_EQ(std::count(frame.mask.begin(), frame.mask.end(), 255), 0);
}

}  // namespace
}  // namespace ncslam::sim
