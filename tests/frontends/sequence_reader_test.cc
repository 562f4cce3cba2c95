#include "ncslam/frontends/sequence_reader.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "ncslam/frontends/preprocess.h"
#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::ErrorOf;
using test::TempDir;

TEST(SequenceReaderTest, ReadsFramesInIndexOrderAndScalesDepth) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 3, /*masks=*/true);
  SequenceReader reader(dir.path());
  ASSERT_EQ(reader.NumFrames(), 3);
  EXPECT_TRUE(reader.has_masks());
  EXPECT_EQ(reader.K(), test::TestK());
  for (int k = 0; k < 3; ++k) {
    const RgbdFrame frame = reader.Read(k);
    EXPECT_EQ(frame.index, k);
    ASSERT_EQ(frame.rgb.type(), CV_8UC3);
    ASSERT_EQ(frame.depth.type(), CV_32FC1);
    ASSERT_EQ(frame.mask.type(), CV_8UC1);
    EXPECT_NEAR(frame.depth.at<float>(10, 10), 2.0 + 0.001 * k, 1e-6);
    EXPECT_EQ(frame.mask.at<uchar>(150, 150), 255);  // written as 1: non-zero is the target
    EXPECT_EQ(frame.mask.at<uchar>(10, 10), 0);
    const cv::Mat written =
        cv::imread((dir / "rgb" / ("00000" + std::to_string(k) + ".png")).string());
    EXPECT_EQ(cv::norm(frame.rgb, written, cv::NORM_INF), 0.0);  // BGR, as OpenCV reads it
  }
  EXPECT_THROW(reader.Read(3), std::out_of_range);
  EXPECT_THROW(reader.Read(-1), std::out_of_range);
}

TEST(SequenceReaderTest, FrameIndicesComeFromFileNames) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 1, false);
  for (const char* name : {"7.png", "000012.png"}) {
    fs::copy_file(dir / "rgb" / "000000.png", dir / "rgb" / name);
    fs::copy_file(dir / "depth" / "000000.png", dir / "depth" / name);
  }
  test::WriteFile(dir / "rgb" / "notes.txt", "not a frame");
  test::WriteFile(dir / "rgb" / "left.png", "not a frame either");
  fs::copy_file(dir / "rgb" / "000000.png", dir / "rgb" / "000013.PNG");
  SequenceReader reader(dir.path());
  ASSERT_EQ(reader.NumFrames(), 3);
  EXPECT_EQ(reader.FrameIndex(0), 0);
  EXPECT_EQ(reader.FrameIndex(1), 7);
  EXPECT_EQ(reader.Read(2).index, 12);
  // Nothing passed over without a word: the files that are not frames, the gaps.
  ASSERT_EQ(reader.notes().size(), 2u);
  EXPECT_TRUE(Contains(reader.notes()[0],
                       "3 file(s) ignored, frames are named NNNNNN.png: "
                       "000013.PNG"));
  EXPECT_TRUE(Contains(reader.notes()[1],
                       "10 frame(s) missing from the numbering (first: "
                       "frames 1-6)"));
}

// BundleSDF's own layout has no meta.yaml: depth in millimetres and 30 fps are assumed, and
// said so.
TEST(SequenceReaderTest, WithoutMetaYamlTheBundleSdfDefaultsAreUsedAndSaid) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 2, false);
  const SequenceReader with_meta(dir.path());
  EXPECT_TRUE(with_meta.notes().empty());
  fs::remove(dir / "meta.yaml");
  const SequenceReader reader(dir.path());
  EXPECT_EQ(reader.meta().depth_scale, 0.001);
  EXPECT_EQ(reader.meta().fps, 30.0);
  ASSERT_EQ(reader.notes().size(), 1u);
  EXPECT_TRUE(Contains(reader.notes()[0], (dir / "meta.yaml").string() + ": not found; using "
                                                                         "depth_scale 0.001"));
  EXPECT_EQ(reader.NumFrames(), 2);
}

TEST(SequenceReaderTest, ConvertsGreyAndRgbaColourAndMultiChannelMasks) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 2, true);
  cv::imwrite((dir / "rgb" / "000000.png").string(),
              cv::Mat(test::kHeight, test::kWidth, CV_8UC1, cv::Scalar(77)));
  cv::imwrite((dir / "rgb" / "000001.png").string(),
              cv::Mat(test::kHeight, test::kWidth, CV_8UC4, cv::Scalar(1, 2, 3, 255)));
  cv::Mat mask(test::kHeight, test::kWidth, CV_8UC3, cv::Scalar::all(0));
  mask.at<cv::Vec3b>(5, 6) = cv::Vec3b(0, 0, 9);
  cv::imwrite((dir / "masks" / "000001.png").string(), mask);
  SequenceReader reader(dir.path());
  const RgbdFrame grey = reader.Read(0);
  ASSERT_EQ(grey.rgb.type(), CV_8UC3);
  EXPECT_EQ(grey.rgb.at<cv::Vec3b>(3, 3), cv::Vec3b(77, 77, 77));
  const RgbdFrame rgba = reader.Read(1);
  ASSERT_EQ(rgba.rgb.type(), CV_8UC3);
  EXPECT_EQ(rgba.rgb.at<cv::Vec3b>(3, 3), cv::Vec3b(1, 2, 3));
  ASSERT_EQ(rgba.mask.type(), CV_8UC1);
  EXPECT_EQ(rgba.mask.at<uchar>(5, 6), 255);
  EXPECT_EQ(cv::countNonZero(rgba.mask), 1);
}

TEST(SequenceReaderTest, MasksAreOptional) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 1, /*masks=*/true);
  SequenceReaderConfig config;
  config.use_masks = false;
  EXPECT_TRUE(SequenceReader(dir.path(), config).Read(0).mask.empty());
  fs::remove_all(dir / "masks");
  SequenceReader reader(dir.path());
  EXPECT_FALSE(reader.has_masks());
  EXPECT_TRUE(reader.Read(0).mask.empty());
}

TEST(SequenceReaderTest, OpeningErrorsNameThePath) {
  TempDir dir;
  EXPECT_TRUE(Contains(ErrorOf([&] { SequenceReader reader(dir / "none"); }),
                       (dir / "none").string() + ": sequence directory not found"));
  EXPECT_TRUE(Contains(ErrorOf([&] { SequenceReader reader(dir.path()); }),
                       (dir / "rgb").string() + ": colour image directory not found"));
  test::WriteTestSequence(dir.path(), 1, false);
  fs::remove(dir / "cam_K.txt");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { SequenceReader reader(dir.path()); }), (dir / "cam_K.txt").string()));
  test::WriteTestSequence(dir.path(), 1, false);
  test::WriteFile(dir / "meta.yaml", "depth_scale: -1\n");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { SequenceReader reader(dir.path()); }), (dir / "meta.yaml").string()));
  test::WriteTestSequence(dir.path(), 1, false);
  fs::copy_file(dir / "rgb" / "000000.png", dir / "rgb" / "0.png");
  EXPECT_TRUE(Contains(ErrorOf([&] { SequenceReader reader(dir.path()); }),
                       "0.png and 000000.png are both frame 0"));
  fs::remove_all(dir / "rgb");
  fs::create_directories(dir / "rgb");
  EXPECT_TRUE(Contains(ErrorOf([&] { SequenceReader reader(dir.path()); }), "no frames"));
}

// Each case breaks frame 0 of a fresh sequence and expects Read(0) to name the file.
TEST(SequenceReaderTest, FrameErrorsNameTheFile) {
  struct Case {
    std::string file;  // relative to the sequence
    std::function<void(const fs::path&)> breaker;
    std::string expected;
  };
  const cv::Size size(test::kWidth, test::kHeight);
  const std::vector<Case> cases = {
      {"depth/000000.png", [](const fs::path& p) { fs::remove(p); }, "depth image not found"},
      {"depth/000000.png", [](const fs::path& p) { test::WriteFile(p, "\x89PNG garbage"); },
       "cannot decode the depth image"},
      {"depth/000000.png",
       [&](const fs::path& p) { cv::imwrite(p.string(), cv::Mat(size, CV_8UC1, cv::Scalar(9))); },
       "depth image must be 16-bit single-channel (metres = value * depth_scale), found 8-bit "
       "1-channel"},
      {"depth/000000.png",
       [](const fs::path& p) {
         cv::imwrite(p.string(), cv::Mat(100, 100, CV_16UC1, cv::Scalar(900)));
       },
       "depth image is 100x100, but the colour image is 640x480"},
      {"rgb/000000.png", [](const fs::path& p) { test::WriteFile(p, "not a png"); },
       "cannot decode the colour image (not a PNG file"},
      // A DICOM preamble: OpenCV's DICOM decoder would abort the process on it.
      {"depth/000000.png",
       [](const fs::path& p) { test::WriteFile(p, std::string(128, '\0') + "DICMt\n"); },
       "cannot decode the depth image (not a PNG file"},
      {"rgb/000000.png",
       [&](const fs::path& p) { cv::imwrite(p.string(), cv::Mat(size, CV_16UC3, cv::Scalar(9))); },
       "colour image must be 8-bit grey, RGB or RGBA, found 16-bit 3-channel"},
      {"masks/000000.png", [](const fs::path& p) { fs::remove(p); }, "mask image not found"},
      {"masks/000000.png",
       [](const fs::path& p) { cv::imwrite(p.string(), cv::Mat(50, 60, CV_8UC1, cv::Scalar(1))); },
       "mask image is 60x50"},
      {"masks/000000.png",
       [&](const fs::path& p) { cv::imwrite(p.string(), cv::Mat(size, CV_16UC1, cv::Scalar(1))); },
       "mask image must be 8-bit, found 16-bit"},
  };
  for (const Case& c : cases) {
    TempDir dir;
    test::WriteTestSequence(dir.path(), 1, /*masks=*/true);
    c.breaker(dir / c.file);
    SequenceReader reader(dir.path());
    const std::string error = ErrorOf([&] { reader.Read(0); });
    EXPECT_TRUE(Contains(error, (dir / c.file).string() + ": ")) << c.file;
    EXPECT_TRUE(Contains(error, c.expected)) << c.file;
  }
}

// Found with the fuzz target (tests/fuzz/sequence_reader_fuzzer.cc, out of memory) on a
// hand-made input: a PNG of 100 bytes whose header claims 30000 x 30000 pixels made OpenCV
// allocate the image (2.7 GB in RGB, 7.2 GB in 16-bit RGBA) before finding the data missing.
TEST(SequenceReaderTest, APngHeaderClaimingGigapixelsIsAnErrorBeforeDecoding) {
  const auto crc32 = [](const std::string& bytes) {  // PNG's
    uint32_t crc = 0xffffffffu;
    for (unsigned char byte : bytes) {
      crc ^= byte;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
  };
  // A valid PNG whose header (width, height and its CRC) says width x height.
  const auto claiming = [&](const cv::Mat& image, uint32_t width, uint32_t height) {
    std::vector<uchar> encoded;
    cv::imencode(".png", image, encoded);
    std::string png(encoded.begin(), encoded.end());
    for (int i = 0; i < 4; ++i) {
      png[16 + i] = static_cast<char>(width >> (24 - 8 * i));
      png[20 + i] = static_cast<char>(height >> (24 - 8 * i));
    }
    const uint32_t crc = crc32(png.substr(12, 17));
    for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
    return png;
  };
  const std::pair<std::string, std::string> cases[] = {
      {"rgb/000000.png", claiming(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)), 30000, 30000)},
      {"depth/000000.png", claiming(cv::Mat(4, 4, CV_16UC1, cv::Scalar(900)), 65535, 65535)},
      {"masks/000000.png", claiming(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), 8193, 8192)},
  };
  for (const auto& [file, png] : cases) {
    TempDir dir;
    test::WriteTestSequence(dir.path(), 1, /*masks=*/true);
    test::WriteFile(dir / file, png);
    SequenceReader reader(dir.path());
    const std::string error = ErrorOf([&] { reader.Read(0); });
    EXPECT_TRUE(Contains(error, (dir / file).string() + ": ")) << file;
    EXPECT_TRUE(Contains(error, "larger than any frame (at most 67108864 pixels)")) << error;
  }
}

// No valid depth (target out of range, sensor dropout) is a frame, not an error: the reader
// returns it and preprocessing reports no target.
TEST(SequenceReaderTest, EmptyDepthIsADegradedFrameNotAnError) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 1, false);
  cv::imwrite((dir / "depth" / "000000.png").string(),
              cv::Mat(test::kHeight, test::kWidth, CV_16UC1, cv::Scalar(0)));
  const RgbdFrame frame = SequenceReader(dir.path()).Read(0);
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  EXPECT_EQ(CountValidDepth(frame.depth), 0);
  const PreprocessedFrame pre = Preprocess(frame, PreprocessConfig{});
  EXPECT_EQ(pre.num_points, 0);
  EXPECT_EQ(cv::countNonZero(pre.mask), 0);
}

// 65535 is a saturated or missing return, not a range of 65.5 m (at depth_scale 0.001): a frame
// saturated everywhere has no depth (it used to be tracked as a healthy target at 32.8 m), and
// saturated pixels among good ones are holes.
TEST(SequenceReaderTest, SaturatedDepthIsNoMeasurement) {
  TempDir dir;
  test::WriteTestSequence(dir.path(), 1, false);
  cv::Mat depth = cv::imread((dir / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  const int valid_before = CountValidDepth(SequenceReader(dir.path()).Read(0).depth);
  ASSERT_GT(valid_before, 100);
  depth(cv::Rect(0, 0, 10, 10)).setTo(65535);
  cv::imwrite((dir / "depth" / "000000.png").string(), depth);
  const RgbdFrame partly = SequenceReader(dir.path()).Read(0);
  EXPECT_EQ(cv::countNonZero(partly.depth(cv::Rect(0, 0, 10, 10))), 0);
  cv::imwrite((dir / "depth" / "000000.png").string(),
              cv::Mat(test::kHeight, test::kWidth, CV_16UC1, cv::Scalar(65535)));
  EXPECT_EQ(CountValidDepth(SequenceReader(dir.path()).Read(0).depth), 0);
}

}  // namespace
}  // namespace ncslam
