#include "ncslam/recon/sparse_keyframe_image.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ncslam::recon {
namespace {

KeyframeImage ImageWithATarget(bool normals) {
  KeyframeImage image;
  image.frame = 7;
  image.width = 5;
  image.height = 4;
  image.K << 100, 0, 2, 0, 110, 1.5, 0, 0, 1;
  image.depth.assign(20, 0.0f);
  image.rgb.assign(20, PackedColour::Zero());
  if (normals) image.normals.assign(20, PackedNormal::Zero());
  for (int i : {1, 6, 7, 13, 19}) {
    image.depth[i] = 2.0f + 0.25f * i;
    image.rgb[i] = PackedColour(10 * i, 255 - i, 3);
    if (normals) image.normals[i] = KeyframeImage::PackNormal(Eigen::Vector3f(0.1f * i, 0, -1));
  }
  return image;
}

// Only the target's pixels are held, and unpacking gives back the image exactly.
TEST(SparseKeyframeImage, HoldsOnlyTheTargetsPixelsAndUnpacksToTheSameImage) {
  for (bool normals : {false, true}) {
    const KeyframeImage image = ImageWithATarget(normals);
    const SparseKeyframeImage sparse(image);
    EXPECT_EQ(sparse.frame(), 7);
    EXPECT_EQ(sparse.CountValid(), 5);
    // 4 (position) + 4 (depth) + 3 (colour) [+ 6 (normal)] bytes per target pixel.
    EXPECT_EQ(sparse.MemoryBytes(), 5u * (normals ? 17u : 11u));
    EXPECT_LT(sparse.MemoryBytes(), image.MemoryBytes());
    const KeyframeImage back = sparse.Unpack();
    EXPECT_EQ(back.frame, image.frame);
    EXPECT_EQ(back.width, image.width);
    EXPECT_EQ(back.height, image.height);
    EXPECT_EQ(back.K, image.K);
    EXPECT_EQ(back.depth, image.depth);
    EXPECT_EQ(back.rgb, image.rgb);
    EXPECT_EQ(back.normals, image.normals);
  }
}

TEST(SparseKeyframeImage, RejectsAnInvalidImage) {
  KeyframeImage image = ImageWithATarget(false);
  image.depth[3] = -1.0f;
  EXPECT_THROW(SparseKeyframeImage{image}, std::invalid_argument);
  image = ImageWithATarget(false);
  image.rgb.pop_back();
  EXPECT_THROW(SparseKeyframeImage{image}, std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::recon
