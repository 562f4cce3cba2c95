// Runs the built `ncslam` binary (NCSLAM_BINARY, set by tests/apps/CMakeLists.txt) as a user
// would, for the end-to-end tests of the subcommands.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

#include "tests/file_test_util.h"

namespace ncslam {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
  std::string stdout_only;
};

// Runs `ncslam ARGS` twice: once with stderr merged into `output`, once for stdout alone.
inline CommandResult RunNcslam(const std::string& args) {
  CommandResult result;
  for (const bool merge : {true, false}) {
    const std::string command =
        std::string(NCSLAM_BINARY) + " " + args + (merge ? " 2>&1" : " 2>/dev/null");
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return result;
    std::string output;
    std::array<char, 4096> buffer;
    size_t n = 0;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
    const int status = pclose(pipe);
    (merge ? result.output : result.stdout_only) = output;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return result;
}

// The value of a numeric key of a one-line JSON object (a test failure and NaN when absent).
inline double JsonNumber(const std::string& json, const std::string& key) {
  std::smatch match;
  const std::regex pattern("\"" + key + "\": (-?[0-9.eE+-]+)");
  if (!std::regex_search(json, match, pattern)) {
    ADD_FAILURE() << "no key " << key << " in " << json;
    return NAN;
  }
  return std::stod(match[1].str());
}

// A suite of tests sharing one generated `demo` sequence of kFrames frames (Seq()), made once.
template <int kFrames>
class DemoSequenceSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    const CommandResult r =
        RunNcslam("generate --preset demo --frames " + std::to_string(kFrames) + " --out " + Seq());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Seq() { return (dir_->path() / "seq").string(); }
  static inline test::TempDir* dir_ = nullptr;
};

}  // namespace ncslam
