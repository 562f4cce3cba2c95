// End-to-end test of `ncslam bench` on a tiny quick suite (6 frames per sequence).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/apps/run_ncslam.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {
namespace fs = std::filesystem;

// Runs `ncslam ARGS` once (the bench is too long to run twice as RunNcslam does).
CommandResult RunOnce(const std::string& args) {
  CommandResult result;
  const std::string command = std::string(NCSLAM_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BenchCommand, TheQuickSuiteRunsEndToEndAndItsReportHasEveryTable) {
  test::TempDir dir;
  const fs::path out = dir.path() / "bench";
  const CommandResult r = RunOnce("bench --suite quick --frames 6 --jobs 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = Read(out / "report.md");
  for (const char* section :
       {"## Table III", "## Per condition", "## ncslam against the peer", "## TRF-aligned",
        "## Fig. 20", "## The worst sequence", "## Every run", "revision:", "machine:"}) {
    EXPECT_NE(report.find(section), std::string::npos) << section << "\n" << report;
  }
  // Every method on every sequence, the peer scored like ncslam: 4 x 6 runs and 1 timing run.
  EXPECT_NE(report.find("25 runs finished."), std::string::npos) << report;
  for (const char* method : {"| full |", "| no-temporal |", "| no-3d-filter |",
                             "| no-recon-pose-opt |", "| opencv-rgbdicp |", "| opencv-rgbd |"}) {
    EXPECT_NE(report.find(method), std::string::npos) << method;
  }
  EXPECT_TRUE(fs::is_regular_file(out / "plots" / "e_r_per_target.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "plots" / "worst_full.png"));

  // The sequences are cached: a second run reuses them and --resume skips the finished jobs.
  const fs::path meta = out / "sequences" / "gaofen_specular_s1_f6_640x480_g1" / "meta.yaml";
  ASSERT_TRUE(fs::is_regular_file(meta));
  const auto written = fs::last_write_time(meta);
  const CommandResult again =
      RunOnce("bench --suite quick --frames 6 --resume --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 of 0 jobs ran"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(meta), written);
}

TEST(BenchCommand, EmittedJobsRunAloneAndCollectBuildsTheReport) {
  test::TempDir dir;
  const fs::path out = dir.path() / "bench";
  const fs::path jobs = dir.path() / "jobs.txt";
  const CommandResult emit = RunOnce("bench --suite quick --frames 4 --seed 2 --out " +
                                     out.string() + " --emit-jobs " + jobs.string());
  ASSERT_EQ(emit.exit_code, 0) << emit.output;
  std::istringstream lines(Read(jobs));
  std::vector<std::string> commands;
  for (std::string line; std::getline(lines, line);) commands.push_back(line);
  ASSERT_EQ(commands.size(), 25u);
  std::string full;
  for (const std::string& c : commands) {
    EXPECT_NE(c.find("--job "), std::string::npos) << c;
    EXPECT_NE(c.find(fs::absolute(out).string()), std::string::npos) << c;
    if (c.find("/full") != std::string::npos && full.empty()) full = c;
  }
  ASSERT_FALSE(full.empty());
  // One job, as a scheduler would run it: a shell line, from another directory.
  ASSERT_EQ(std::system(("cd / && " + full + " > /dev/null 2>&1").c_str()), 0) << full;
  // The suite, frames and seeds come from the directory's suite.yaml.
  const CommandResult collect = RunOnce("bench --collect " + out.string());
  ASSERT_EQ(collect.exit_code, 0) << collect.output;
  const std::string report = Read(out / "report.md");
  EXPECT_NE(report.find("1 runs finished, **24 missing**"), std::string::npos) << report;
  EXPECT_NE(report.find("| full |"), std::string::npos);
}

TEST(BenchCommand, AnUnknownJobIsAnErrorThatSaysHowIdsLook) {
  test::TempDir dir;
  const CommandResult r =
      RunOnce("bench --suite quick --job nope/full --out " + (dir.path() / "b").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no job 'nope/full'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--emit-jobs"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ncslam
