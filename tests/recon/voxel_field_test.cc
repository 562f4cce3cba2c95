#include "ncslam/recon/voxel_field.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ncslam::recon {
namespace {

// A linear field s(x) = n . x - c: trilinear interpolation and its gradient are exact.
TEST(VoxelField, InterpolatesALinearFieldExactlyAndOnlyWhereObserved) {
  VoxelField field(0.02, 0.08);
  const Eigen::Vector3d n = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      for (int k = -3; k <= 3; ++k) {
        FieldVertex& v = field.vertex(field.FindOrAdd({i, j, k}));
        v.sdf = n.dot(field.Position(v.index)) - 0.01;
        v.weight = 1.0;
        v.appearance.head<3>() =
            (Eigen::Vector3d(0.2, 0.4, 0.6) + field.Position(v.index)).cast<float>();
      }
    }
  }
  EXPECT_EQ(field.size(), 343u);
  EXPECT_EQ(field.FindOrAdd({1, 2, 3}), field.Find({1, 2, 3}));  // no duplicate
  EXPECT_EQ(field.size(), 343u);
  const Eigen::Vector3d x(0.013, -0.027, 0.031);
  ASSERT_TRUE(field.Sdf(x));
  // Exact up to the vertices' single-precision storage (about 1e-9 m here).
  EXPECT_NEAR(*field.Sdf(x), n.dot(x) - 0.01, 1e-8);
  ASSERT_TRUE(field.SdfGradient(x));
  EXPECT_LT((*field.SdfGradient(x) - n).norm(), 1e-6);
  ASSERT_TRUE(field.AppearanceAt(x));
  EXPECT_LT((field.AppearanceAt(x)->head<3>() - (Eigen::Vector3d(0.2, 0.4, 0.6) + x)).norm(), 1e-6);
  // Outside the allocated block, and in a cell with an unobserved corner: nothing.
  EXPECT_FALSE(field.Sdf(Eigen::Vector3d(0.2, 0.0, 0.0)));
  field.vertex(field.Find({0, 0, 0})).weight = 0.0;
  EXPECT_FALSE(field.Sdf(Eigen::Vector3d(0.001, 0.001, 0.001)));
  EXPECT_FALSE(field.Sdf(Eigen::Vector3d(std::nan(""), 0.0, 0.0)));
  EXPECT_GT(field.MemoryBytes(), 343 * sizeof(FieldVertex));
}

TEST(VoxelField, RejectsBadSizesAndIndices) {
  EXPECT_THROW(VoxelField(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(VoxelField(0.05, 0.05), std::invalid_argument);
  EXPECT_THROW(VoxelField(std::nan(""), 0.1), std::invalid_argument);
  VoxelField field(0.02, 0.08);
  EXPECT_THROW(field.FindOrAdd({1 << 20, 0, 0}), std::out_of_range);
  EXPECT_EQ(field.Find({1 << 20, 0, 0}), -1);
}

}  // namespace
}  // namespace ncslam::recon
