#include "ncslam/frontends/trfe/area_uniform_points.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ncslam {
namespace {

TEST(AreaUniformCentroid, CountsEachOccupiedVoxelOnce) {
  // 1000 points piled at x = 0 and one at x = 1: per voxel, the centroid is halfway.
  trfe::CloudMatrix6f cloud = trfe::CloudMatrix6f::Zero(1001, 6);
  cloud(1000, 0) = 1.0f;
  EXPECT_NEAR(AreaUniformCentroid(cloud, 0.1).x(), 0.5, 1e-6);
  EXPECT_EQ(AreaUniformPoints(cloud, 0.1).size(), 2u);
  EXPECT_THROW(AreaUniformCentroid(cloud, 0.0), std::invalid_argument);
  EXPECT_THROW(AreaUniformCentroid(trfe::CloudMatrix6f(0, 6), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
