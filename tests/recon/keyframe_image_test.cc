#include "ncslam/recon/keyframe_image.h"

#include <gtest/gtest.h>

namespace ncslam::recon {
namespace {

// Colours keep the sensor's 8 bits exactly; normals keep 1/32767; both clamp what is out of range.
TEST(KeyframeImage, PacksColoursAndNormalsWithoutLosingWhatTheSensorGave) {
  KeyframeImage image;
  image.width = 2;
  image.height = 1;
  image.depth = {1.0f, 2.0f};
  image.rgb = {KeyframeImage::PackColour(Eigen::Vector3f(0.0f, 128.0f / 255.0f, 1.0f)),
               KeyframeImage::PackColour(Eigen::Vector3f(-0.5f, 2.0f, 0.5f))};
  EXPECT_EQ(image.rgb[0], PackedColour(0, 128, 255));
  EXPECT_TRUE(image.Colour(0, 0).isApprox(Eigen::Vector3f(0.0f, 128.0f / 255.0f, 1.0f)));
  EXPECT_EQ(image.rgb[1], PackedColour(0, 255, 128));  // clamped, rounded
  const Eigen::Vector3f n = Eigen::Vector3f(0.3f, -0.4f, -0.866f).normalized();
  image.normals = {KeyframeImage::PackNormal(n), KeyframeImage::PackNormal({0.0f, 0.0f, -3.0f})};
  EXPECT_LT((image.Normal(0) - n).norm(), 1e-4f);
  EXPECT_TRUE(image.Normal(1).isApprox(Eigen::Vector3f(0.0f, 0.0f, -1.0f)));
  // 4 (depth) + 3 (colour) + 6 (normal) bytes per pixel.
  EXPECT_EQ(image.MemoryBytes(), 2u * 13u);
  EXPECT_NO_THROW(ValidateKeyframeImage(image));
  image.normals.pop_back();
  EXPECT_THROW(ValidateKeyframeImage(image), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::recon
