#include "ncslam/pipeline/bench_report.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "ncslam/pipeline/bench_runner.h"
#include "tests/file_test_util.h"

namespace ncslam {
namespace {
namespace fs = std::filesystem;

// A finished job's result.yaml, as bench_runner.cc writes it.
void WriteResult(const fs::path& out, const std::string& preset, const std::string& method,
                 double e_p, double e_r_deg, double hz, const std::string& extra = "") {
  const std::string seq = preset + "_s1_f300_640x480_g1";
  const fs::path dir = out / "runs" / seq / method;
  fs::create_directories(dir);
  test::WriteFile(dir / kBenchResultFile,
                  fmt::format("job: {}/{}\npreset: {}\nseed: 1\nframes: 300\nwidth: 640\n"
                              "height: 480\nmethod: {}\ntracker: ncslam\nframe_rate_hz: {}\n"
                              "wall_seconds: 10\nlost_frames: 0\nmedian_ms:\n  total: 20\n"
                              "first_frame:\n  E_T: 0.001\n  E_R_deg: {}\n  E_P: {}\n"
                              "  frames_missing: 0\n{}",
                              seq, method, preset, method, hz, e_r_deg, e_p, extra));
}

TEST(BenchReport, AveragesPerTargetAndComparesThePeer) {
  test::TempDir dir;
  WriteResult(dir.path(), "hubble_large_motion", "full", 0.002, 0.1, 40, "  chamfer_cm: 1.5\n");
  WriteResult(dir.path(), "cubesat_symmetric", "full", 0.004, 0.3, 60, "  chamfer_cm: 0.5\n");
  WriteResult(dir.path(), "hubble_large_motion", "opencv-rgbdicp", 0.03, 1.0, 20);
  WriteResult(dir.path(), "cubesat_symmetric", "opencv-rgbdicp", 0.05, 2.0, 30);
  WriteResult(dir.path(), "gaofen_specular", "full", 0.9, 50.0, 10);  // not in this suite
  const std::string seq = "_s1_f300_640x480_g1/";
  const std::string report = WriteBenchReport(
      dir.path(), {"hubble_large_motion" + seq + "full", "cubesat_symmetric" + seq + "full",
                   "hubble_large_motion" + seq + "opencv-rgbdicp",
                   "cubesat_symmetric" + seq + "opencv-rgbdicp", "gaofen_partial" + seq + "full"});
  // Averages over the two sequences: E_P (0.002 + 0.004) / 2, E_R 0.2, E_M 1.0 cm.
  EXPECT_NE(
      report.find(
          "| full | 0.0020 | 0.100 | — | — | 0.0040 | 0.300 | **0.0030** | **0.200** | 1.00 |"),
      std::string::npos)
      << report;
  // The peer: E_P 0.04 = 13.3x ncslam's, median rate 25 Hz against 50.
  EXPECT_NE(report.find("| opencv-rgbdicp | 0.0400 | 13.33 | 1.500 | 25.0 | 0.50 | 0 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("opencv-rgbdicp E_P 13.3x ncslam's (≥ 3x: met)"), std::string::npos);
  EXPECT_NE(report.find("ncslam faster: met"), std::string::npos);
  // The job without a result is listed as missing.
  EXPECT_NE(report.find("**1 missing**"), std::string::npos) << report;
  EXPECT_NE(report.find("gaofen_partial_s1_f300_640x480_g1/full"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "report.md"));
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "plots" / "e_r_per_target.png"));
}

TEST(BenchReport, ACorruptResultIsAnErrorNamingTheFile) {
  test::TempDir dir;
  const fs::path bad = dir.path() / "runs" / "x" / "full" / kBenchResultFile;
  fs::create_directories(bad.parent_path());
  test::WriteFile(bad, "job: [unclosed\n");
  try {
    ReadBenchResults(dir.path());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam
