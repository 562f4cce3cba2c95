#include "ncslam/io/sequence_meta.h"

#include <gtest/gtest.h>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

TEST(SequenceMetaTest, DefaultsForMissingKeysAndEmptyFile) {
  TempDir dir;
  WriteFile(dir / "meta.yaml", "");
  SequenceMeta meta = ReadSequenceMeta(dir / "meta.yaml");
  EXPECT_EQ(meta.depth_scale, 0.001);
  EXPECT_EQ(meta.fps, 30.0);
  EXPECT_FALSE(meta.object || meta.preset || meta.seed || meta.sensor);

  WriteFile(dir / "meta.yaml", "fps: 15  # a comment\n");
  meta = ReadSequenceMeta(dir / "meta.yaml");
  EXPECT_EQ(meta.fps, 15.0);
  EXPECT_EQ(meta.depth_scale, 0.001);
}

TEST(SequenceMetaTest, RoundTripWithEveryField) {
  TempDir dir;
  SequenceMeta meta;
  meta.depth_scale = 0.0001;
  meta.fps = 29.97;
  meta.object = "hubble";
  meta.preset = "tumbling: fast";  // needs quoting in YAML
  meta.seed = 18446744073709551615ull;
  meta.sensor = "kinect-noise";
  WriteSequenceMeta(dir / "meta.yaml", meta);
  const SequenceMeta back = ReadSequenceMeta(dir / "meta.yaml");
  EXPECT_EQ(back.depth_scale, meta.depth_scale);
  EXPECT_EQ(back.fps, meta.fps);
  EXPECT_EQ(back.object, meta.object);
  EXPECT_EQ(back.preset, meta.preset);
  EXPECT_EQ(back.seed, meta.seed);
  EXPECT_EQ(back.sensor, meta.sensor);

  WriteSequenceMeta(dir / "plain.yaml", SequenceMeta());
  const std::string text = test::ReadFile(dir / "plain.yaml");
  EXPECT_TRUE(Contains(text, "depth_scale: 0.001"));
  EXPECT_FALSE(Contains(text, "object"));
}

TEST(SequenceMetaTest, BadFilesNameTheFileAndKey) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"depth_scale: -1\n", "'depth_scale' must be a positive number"},
      {"depth_scale: abc\n", "'depth_scale' must be a positive number"},
      {"fps: 0\n", "'fps' must be a positive number"},
      {"fps: .nan\n", "'fps' must be a positive number"},
      {"seed: -3\n", "'seed' must be a non-negative integer"},
      {"seed: 1.5\n", "'seed' must be a non-negative integer"},
      {"object: [a, b]\n", "'object' must be a string"},
      {"depth_scal: 0.001\n", "unknown key 'depth_scal'"},
      {"- 1\n- 2\n", "expected a mapping"},
      {"fps: [1, 2\n", "not valid YAML"},
  };
  for (const auto& [text, expected] : cases) {
    WriteFile(dir / "meta.yaml", text);
    const std::string error = ErrorOf([&] { ReadSequenceMeta(dir / "meta.yaml"); });
    EXPECT_TRUE(Contains(error, (dir / "meta.yaml").string()));
    EXPECT_TRUE(Contains(error, expected));
  }
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSequenceMeta(dir / "none.yaml"); }), "not found"));
}

// Found with the sequence reader's fuzz target (tests/fuzz/sequence_reader_fuzzer.cc): a
// depth_scale of 1e300 made every depth pixel inf, and the pixels without a measurement NaN
// (0 * inf); 1e-300 made them all 0; an fps of 1e-300 made the frame times inf.
TEST(SequenceMetaTest, DepthScaleAndFpsOutsideTheirRangesAreErrors) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"depth_scale: 1e300\n",
       "'depth_scale' must be in [1e-06, 1] (metres per unit), found 1e+300"},
      {"depth_scale: 1e-300\n", "'depth_scale' must be in [1e-06, 1]"},
      {"fps: 1e-300\n", "'fps' must be in [0.001, 1e+06] (frames per second), found 1e-300"},
      {"fps: 1e7\n", "'fps' must be in [0.001, 1e+06]"},
  };
  for (const auto& [text, expected] : cases) {
    WriteFile(dir / "meta.yaml", text);
    const std::string error = ErrorOf([&] { ReadSequenceMeta(dir / "meta.yaml"); });
    EXPECT_TRUE(Contains(error, (dir / "meta.yaml").string()));
    EXPECT_TRUE(Contains(error, expected));
  }
  WriteFile(dir / "meta.yaml", "depth_scale: 1\nfps: 0.001\n");  // the bounds are accepted
  EXPECT_EQ(ReadSequenceMeta(dir / "meta.yaml").depth_scale, 1.0);
  WriteFile(dir / "meta.yaml", "depth_scale: 1e-6\nfps: 1e6\n");
  EXPECT_EQ(ReadSequenceMeta(dir / "meta.yaml").fps, 1e6);
}

}  // namespace
}  // namespace ncslam::io
