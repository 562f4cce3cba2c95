#include "ncslam/eval/observed_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ncslam::eval {
namespace {

// A 64 x 48 camera with f = 50 looking along +z of the object frame, the object 5 m ahead,
// measuring `depth` everywhere.
DepthView FlatView(float depth) {
  DepthView view;
  view.T_cam_obj = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 5.0));
  view.K << 50.0, 0.0, 31.5, 0.0, 50.0, 23.5, 0.0, 0.0, 1.0;
  view.width = 64;
  view.height = 48;
  view.depth.assign(64 * 48, depth);
  return view;
}

io::PointMatrix Points(std::initializer_list<Eigen::Vector3d> points) {
  io::PointMatrix m(static_cast<Eigen::Index>(points.size()), 3);
  Eigen::Index i = 0;
  for (const Eigen::Vector3d& p : points) m.row(i++) = p.transpose();
  return m;
}

std::vector<std::uint8_t> Mark(const io::PointMatrix& points, const DepthView& view,
                               const ObservedSurfaceOptions& options = {}) {
  std::vector<std::uint8_t> observed(static_cast<size_t>(points.rows()), 0);
  MarkObservedPoints(points, io::PointMatrix(), view, options, observed);
  return observed;
}

TEST(ObservedSurface, APointOnTheMeasuredSurfaceIsObservedOneBehindItIsNot) {
  // On the surface (5 m), 4 cm off it (within 1% of 5 m), 50 cm behind it (hidden), on the
  // camera's axis but behind the camera (z < 0), and outside the image.
  const io::PointMatrix points =
      Points({Eigen::Vector3d(0.1, 0.2, 0.0), Eigen::Vector3d(0.0, 0.0, 0.04),
              Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d(0.0, 0.0, -6.0),
              Eigen::Vector3d(10.0, 0.0, 0.0)});
  EXPECT_EQ(Mark(points, FlatView(5.0f)), (std::vector<std::uint8_t>{1, 1, 0, 0, 0}));
}

TEST(ObservedSurface, TheToleranceGrowsWithTheRange) {
  // At 20 m the relative part (1%: 20 cm) is larger than the absolute one (1 cm).
  DepthView view = FlatView(20.0f);
  view.T_cam_obj = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 20.0));
  const io::PointMatrix points =
      Points({Eigen::Vector3d(0.0, 0.0, 0.15), Eigen::Vector3d(0.0, 0.0, 0.25)});
  EXPECT_EQ(Mark(points, view), (std::vector<std::uint8_t>{1, 0}));
  ObservedSurfaceOptions strict;
  strict.relative_tolerance = 0.0;
  EXPECT_EQ(Mark(points, view, strict), (std::vector<std::uint8_t>{0, 0}));
}

TEST(ObservedSurface, NoReturnAndOutsideTheMaskAreNotObserved) {
  const io::PointMatrix points = Points({Eigen::Vector3d(0.0, 0.0, 0.0)});
  EXPECT_EQ(Mark(points, FlatView(0.0f)), std::vector<std::uint8_t>{0});
  EXPECT_EQ(Mark(points, FlatView(std::numeric_limits<float>::quiet_NaN())),
            std::vector<std::uint8_t>{0});
  DepthView masked = FlatView(5.0f);
  masked.mask.assign(64 * 48, 0);
  EXPECT_EQ(Mark(points, masked), std::vector<std::uint8_t>{0});
  masked.mask[24 * 64 + 32] = 255;  // the pixel (32, 24) the point projects to (31.5 + 0.5)
  EXPECT_EQ(Mark(points, masked), std::vector<std::uint8_t>{1});
}

TEST(ObservedSurface, MarksAccumulateOverViews) {
  const io::PointMatrix points =
      Points({Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.5)});
  std::vector<std::uint8_t> observed(2, 0);
  MarkObservedPoints(points, io::PointMatrix(), FlatView(5.0f), {}, observed);
  MarkObservedPoints(points, io::PointMatrix(), FlatView(5.5f), {},
                     observed);  // the second view sees the far one
  EXPECT_EQ(observed, (std::vector<std::uint8_t>{1, 1}));
}

// A panel edge-on to the camera: its depth is measured along a line, but its faces are not.
// Normals along the view (either side) count; one at 84 degrees does not, one at 72 does.
TEST(ObservedSurface, WithNormalsOnlySurfacesFacingTheViewAreObserved) {
  const io::PointMatrix points =
      Points({Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.0),
              Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.0),
              Eigen::Vector3d(0.0, 0.0, 0.0)});
  const double deg = M_PI / 180.0;
  const io::PointMatrix normals =
      Points({Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::Vector3d(0.0, 0.0, 1.0),
              Eigen::Vector3d(1.0, 0.0, 0.0),
              Eigen::Vector3d(std::sin(84.0 * deg), 0.0, -std::cos(84.0 * deg)),
              Eigen::Vector3d(std::sin(72.0 * deg), 0.0, -std::cos(72.0 * deg))});
  std::vector<std::uint8_t> observed(5, 0);
  MarkObservedPoints(points, normals, FlatView(5.0f), {}, observed);
  EXPECT_EQ(observed, (std::vector<std::uint8_t>{1, 1, 0, 0, 1}));
  ObservedSurfaceOptions any_angle;
  any_angle.min_incidence_cos = 0.0;
  std::fill(observed.begin(), observed.end(), 0);
  MarkObservedPoints(points, normals, FlatView(5.0f), any_angle, observed);
  EXPECT_EQ(observed, (std::vector<std::uint8_t>(5, 1)));
}

TEST(ObservedSurface, WrongSizesAreErrors) {
  const io::PointMatrix points = Points({Eigen::Vector3d(0.0, 0.0, 0.0)});
  std::vector<std::uint8_t> wrong(3, 0);
  EXPECT_THROW(MarkObservedPoints(points, io::PointMatrix(), FlatView(5.0f), {}, wrong),
               std::invalid_argument);
  std::vector<std::uint8_t> one(1, 0);
  EXPECT_THROW(MarkObservedPoints(points, io::PointMatrix::Zero(2, 3), FlatView(5.0f), {}, one),
               std::invalid_argument);
  DepthView short_depth = FlatView(5.0f);
  short_depth.depth.pop_back();
  EXPECT_THROW(Mark(points, short_depth), std::invalid_argument);
  DepthView short_mask = FlatView(5.0f);
  short_mask.mask.assign(10, 1);
  EXPECT_THROW(Mark(points, short_mask), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
