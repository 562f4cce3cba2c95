#include "ncslam/core/key.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ncslam
