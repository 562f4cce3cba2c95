#include "ncslam/core/key.h"

#include <gtest/gtest.h>

#include <array>

namespace ncslam {
namespace {

TEST(Key, TypeAndIndexRoundTrip) {
  const Key k = MakeKey('b', 123456789);
  EXPECT_EQ(KeyType(k), 'b');
  EXPECT_EQ(KeyIndex(k), 123456789u);
  EXPECT_NE(MakeKey('x', 5), MakeKey('b', 5));
  EXPECT_EQ(PoseKey(5), MakeKey(kPoseKey, 5));
  EXPECT_EQ(KeyString(PoseKey(12)), "x12");
  EXPECT_EQ(KeyString(7), "#7");
}

TEST(Key, VoxelKeysRoundTripAndStayApartByTypeAndIndex) {
  for (const auto& [i, j, k] : {std::array<int, 3>{0, 0, 0}, std::array<int, 3>{-1, 2, -3},
                                std::array<int, 3>{131071, -131071, 5}}) {
    const Key key = VoxelKey(kSdfKey, i, j, k);
    EXPECT_EQ(KeyType(key), kSdfKey);
    int a = 0, b = 0, c = 0;
    VoxelKeyIndex(key, &a, &b, &c);
    EXPECT_EQ(a, i);
    EXPECT_EQ(b, j);
    EXPECT_EQ(c, k);
  }
  EXPECT_NE(VoxelKey(kSdfKey, 1, 0, 0), VoxelKey(kSdfKey, 0, 1, 0));
  EXPECT_NE(VoxelKey(kSdfKey, -1, 0, 0), VoxelKey(kSdfKey, 0, 0, 0));
  EXPECT_NE(VoxelKey(kSdfKey, 1, 2, 3), VoxelKey(kColourKey, 1, 2, 3));
  EXPECT_THROW(VoxelKey(kSdfKey, 131072, 0, 0), std::out_of_range);
  EXPECT_THROW(VoxelKey(kSdfKey, 0, 0, -131072), std::out_of_range);
}

}  // namespace
}  // namespace ncslam
