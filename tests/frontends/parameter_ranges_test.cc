#include "ncslam/frontends/parameter_ranges.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/file_test_util.h"

namespace ncslam {
namespace {

struct NameCollector {
  std::set<std::string> numeric;
  template <class T>
  void operator()(const std::string& name, T&, const char*) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) numeric.insert(name);
  }
};

// Every numeric parameter has a range and its default lies in it; a parameter added without a
// range fails here (and in ValidateTrackerConfig) rather than going unchecked.
TEST(ParameterRanges, EveryNumericParameterHasARangeHoldingItsDefault) {
  TrackerConfig defaults;
  NameCollector names;
  VisitTrackerConfig(defaults, names);
  EXPECT_GT(names.numeric.size(), 60u);
  for (const std::string& name : names.numeric) {
    EXPECT_NE(FindParameterRange(name), nullptr) << name;
  }
  EXPECT_NO_THROW(CheckParameterRanges(defaults));
  EXPECT_NO_THROW(ValidateTrackerConfig(defaults));
}

TEST(ParameterRanges, OpenAndClosedBoundsAndNaN) {
  const ParameterRange r{0.0, 1.0, true, false};
  EXPECT_FALSE(r.Contains(0.0));
  EXPECT_TRUE(r.Contains(1.0));
  EXPECT_FALSE(r.Contains(std::nan("")));
  EXPECT_EQ(r.ToString(), "(0, 1]");
}

// The values that used to pass validation and fail later (a segfault after 42 s at 5.4 GB, raw
// std::vector or OpenCV messages) are errors naming the file, the parameter and its range.
TEST(ParameterRanges, OutOfRangeValuesInAConfigFileAreErrorsNamingTheParameter) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"preprocess:\n  denoise:\n    radius: 100000\n",
       "preprocess.denoise.radius must be in [1, 15] (got 100000)"},
      {"features:\n  max_features: 2000000000\n",
       "features.max_features must be in [1, 100000] (got 2e+09)"},
      {"features:\n  orb_levels: 1000\n", "features.orb_levels must be in [1, 16] (got 1000)"},
      {"ransac:\n  min_inliers: 0\n", "ransac.min_inliers must be in [3, 10000] (got 0)"},
      {"preprocess:\n  mask_close_pixels: 100000\n", "preprocess.mask_close_pixels must be in"},
      {"features:\n  mask_erosion_pixels: 100000\n", "features.mask_erosion_pixels must be in"},
      {"graph:\n  huber_width: .nan\n", "graph.huber_width must be in (0, 100] (got nan)"},
  };
  for (const auto& [yaml, expected] : cases) {
    const auto file = dir / "c.yaml";
    test::WriteFile(file, yaml);
    const std::string e = test::ErrorOf([&] { LoadTrackerConfig(file); });
    EXPECT_TRUE(test::Contains(e, expected)) << e;
    EXPECT_TRUE(test::Contains(e, file.string())) << e;
  }
}

}  // namespace
}  // namespace ncslam
