#include "ncslam/frontends/tracker_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "tests/file_test_util.h"

#ifndef NCSLAM_SOURCE_DIR
#error "NCSLAM_SOURCE_DIR must be defined by the build"
#endif

namespace ncslam {
namespace {

std::vector<std::string> ParameterNames() {
  TrackerConfig config;
  std::vector<std::string> names;
  VisitTrackerConfig(config,
                     [&](const std::string& name, auto&, const char*) { names.push_back(name); });
  return names;
}

TEST(TrackerConfig, YamlOverridesOnlyWhatItNames) {
  test::TempDir dir;
  test::WriteFile(dir / "c.yaml",
                  "tracking:\n  memory_frames: 4\n  temporal: false\nfeatures:\n  detector: akaze\n"
                  "ransac:\n  inlier_threshold: 0.02\n  seed: 9\n");
  const TrackerConfig c = LoadTrackerConfig(dir / "c.yaml");
  EXPECT_EQ(c.tracking.memory_frames, 4);
  EXPECT_FALSE(c.tracking.temporal);
  EXPECT_EQ(c.features.detector, FeatureDetector::kAkaze);
  EXPECT_DOUBLE_EQ(c.ransac.inlier_threshold, 0.02);
  EXPECT_EQ(c.ransac.seed, 9u);
  EXPECT_EQ(c.graph.max_iterations, TrackerConfig{}.graph.max_iterations);  // untouched
  test::WriteFile(dir / "empty.yaml", "");
  EXPECT_EQ(LoadTrackerConfig(dir / "empty.yaml").tracking.memory_frames, 10);
}

TEST(TrackerConfig, PrintedYamlReadsBackToTheSameValues) {
  TrackerConfig c;
  c.tracking.memory_frames = 7;
  c.graph.huber_width = 0.0125;
  c.features.detector = FeatureDetector::kSift;
  c.tracking.use_3d_filter = false;
  test::TempDir dir;
  test::WriteFile(dir / "c.yaml", TrackerConfigYaml(c, true));
  const TrackerConfig back = LoadTrackerConfig(dir / "c.yaml");
  EXPECT_EQ(TrackerConfigYaml(back, false), TrackerConfigYaml(c, false));
  EXPECT_EQ(back.tracking.memory_frames, 7);
  EXPECT_DOUBLE_EQ(back.graph.huber_width, 0.0125);
}

TEST(TrackerConfig, ErrorsNameTheFileAndTheKey) {
  test::TempDir dir;
  test::WriteFile(dir / "typo.yaml", "tracking:\n  memory_frame: 4\n");
  std::string e = test::ErrorOf([&] { LoadTrackerConfig(dir / "typo.yaml"); });
  EXPECT_NE(e.find("typo.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("tracking.memory_frame"), std::string::npos) << e;
  test::WriteFile(dir / "type.yaml", "ransac:\n  max_iterations: lots\n");
  e = test::ErrorOf([&] { LoadTrackerConfig(dir / "type.yaml"); });
  EXPECT_NE(e.find("ransac.max_iterations"), std::string::npos) << e;
  EXPECT_NE(e.find("an integer"), std::string::npos) << e;
  test::WriteFile(dir / "range.yaml", "graph:\n  huber_width: -1\n");
  e = test::ErrorOf([&] { LoadTrackerConfig(dir / "range.yaml"); });
  EXPECT_NE(e.find("graph.huber_width"), std::string::npos) << e;
  test::WriteFile(dir / "detector.yaml", "features:\n  detector: harris\n");
  e = test::ErrorOf([&] { LoadTrackerConfig(dir / "detector.yaml"); });
  EXPECT_NE(e.find("harris"), std::string::npos) << e;
  test::WriteFile(dir / "bad.yaml", "tracking: [1, 2\n");
  e = test::ErrorOf([&] { LoadTrackerConfig(dir / "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  e = test::ErrorOf([&] { LoadTrackerConfig(dir / "missing.yaml"); });
  EXPECT_NE(e.find("missing.yaml"), std::string::npos) << e;
}

// Found by fuzzing (tests/fuzz/tracker_config_fuzzer.cc): a mapping as a key threw yaml-cpp's
// bad conversion, which names no file. Then with the fuzz target on hand-made inputs: an alias
// cycle recursed until the stack overflowed, and aliases of aliases of mappings were flattened
// to 10^7 entries.
TEST(TrackerConfig, KeysThatAreNotNamesAndAliasLoopsAreErrorsNamingTheFile) {
  test::TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"features:\n  ? {detector: akaze}\n  : orb\n",
       "'features' has a key that is not a parameter name"},
      {"? [tracking]\n: 1\n", "the file has a key that is not a parameter name"},
      {"tracking: &a {memory_frames: 3, again: *a}\n", "is nested deeper than any parameter"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const auto path = dir / ("keys" + std::to_string(i++) + ".yaml");
    test::WriteFile(path, text);
    EXPECT_THROW(LoadTrackerConfig(path), std::runtime_error);
    const std::string e = test::ErrorOf([&] { LoadTrackerConfig(path); });
    EXPECT_NE(e.find(path.string() + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  }
}

TEST(TrackerConfig, AliasesRepeatingAMappingAreBounded) {
  test::TempDir dir;
  std::string text = "l0: &l0 {memory_frames: 1}\n";  // 10^7 entries once expanded
  for (int level = 1; level < 8; ++level) {
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " {";
    for (int k = 0; k < 10; ++k) {
      text += (k > 0 ? ", k" : "k") + std::to_string(k) + ": *l" + std::to_string(level - 1);
    }
    text += "}\n";
  }
  test::WriteFile(dir / "laughs.yaml", text + "tracking: *l7\n");
  const std::string e = test::ErrorOf([&] { LoadTrackerConfig(dir / "laughs.yaml"); });
  EXPECT_NE(e.find((dir / "laughs.yaml").string() + ": more than 10000 entries"), std::string::npos)
      << e;
}

TEST(TrackerConfig, NamesAreUniqueAndAllDocumented) {
  const std::vector<std::string> names = ParameterNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  const std::string docs = test::ReadFile(std::string(NCSLAM_SOURCE_DIR) + "/docs/CONFIG.md");
  ASSERT_FALSE(docs.empty()) << "docs/CONFIG.md is missing";
  for (const std::string& name : names) {
    EXPECT_NE(docs.find("`" + name + "`"), std::string::npos) << name << " is not in CONFIG.md";
  }
}

}  // namespace
}  // namespace ncslam
