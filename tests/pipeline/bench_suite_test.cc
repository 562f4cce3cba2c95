#include "ncslam/pipeline/bench_suite.h"

#include <gtest/gtest.h>

#include <set>

#include "ncslam/sim/presets.h"

namespace ncslam {
namespace {

TEST(BenchSuite, ThePaperSuiteIsThreeTargetsTimesFourConditionsTimesThreeSeeds) {
  const BenchSuite suite = MakeBenchSuite("paper");
  ASSERT_EQ(suite.methods.size(), 6u);
  // 12 sequences x 3 seeds x 6 methods, and the two Fig. 20 timing runs.
  EXPECT_EQ(suite.jobs.size(), 12u * 3u * 6u + 2u);
  std::set<std::string> ids, targets, conditions;
  for (const BenchJob& job : suite.jobs) {
    EXPECT_TRUE(ids.insert(job.Id()).second) << "duplicate " << job.Id();
    EXPECT_NO_THROW(sim::FindPreset(job.sequence.preset));
    if (job.method.timing_only) continue;
    EXPECT_EQ(job.sequence.frames, 300);
    targets.insert(PresetTarget(job.sequence.preset));
    conditions.insert(PresetCondition(job.sequence.preset));
  }
  EXPECT_EQ(targets, (std::set<std::string>{"Hubble", "Gaofen", "CubeSat"}));
  EXPECT_EQ(conditions, (std::set<std::string>{"large motion", "specular", "symmetry", "partial"}));
  bool paper_size = false;
  for (const BenchJob& job : suite.jobs) {
    paper_size |=
        job.method.timing_only && job.sequence.width == 1440 && job.sequence.height == 1080;
  }
  EXPECT_TRUE(paper_size) << "Fig. 20 needs the paper's 1440x1080";
}

TEST(BenchSuite, FramesAndSeedsCanBeReplacedAndJobsFoundByTheirId) {
  const BenchSuite suite = MakeBenchSuite("quick", 8, {4, 5});
  ASSERT_FALSE(suite.jobs.empty());
  std::set<unsigned> seeds;
  for (const BenchJob& job : suite.jobs) {
    EXPECT_EQ(job.sequence.frames, 8);
    seeds.insert(job.sequence.seed);
    EXPECT_EQ(&FindBenchJob(suite, job.Id()), &job);
  }
  EXPECT_EQ(seeds, (std::set<unsigned>{4, 5}));
  // The id names everything the cache depends on, the generator's version included.
  const BenchJob& j = suite.jobs.front();
  EXPECT_EQ(j.Id(), j.sequence.preset + "_s4_f8_640x480_g1/" + j.method.name);
}

TEST(BenchSuite, RejectsUnknownSuitesJobsAndSizes) {
  EXPECT_THROW(MakeBenchSuite("tiny"), std::invalid_argument);
  EXPECT_THROW(MakeBenchSuite("quick", 1), std::invalid_argument);
  const BenchSuite suite = MakeBenchSuite("quick");
  try {
    FindBenchJob(suite, "nope/full");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nope/full"), std::string::npos) << e.what();
  }
}

TEST(BenchSuite, PresetsNameTheirTargetAndCondition) {
  EXPECT_EQ(PresetCondition("hubble_large_motion"), "large motion");
  EXPECT_EQ(PresetCondition("cubesat_symmetric"), "symmetry");
  EXPECT_EQ(PresetCondition("gaofen_approach"), "");
  EXPECT_EQ(PresetTarget("cubesat_partial"), "CubeSat");
  EXPECT_EQ(PresetTarget("gaofen_specular"), "Gaofen");
}

}  // namespace
}  // namespace ncslam
