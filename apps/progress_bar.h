// A one-line progress bar on stderr for long jobs: redrawn in place on a terminal, printed every
// 10% otherwise (logs, CI), so that output stays readable in both.
#pragma once

#include <chrono>
#include <string>

namespace ncslam::apps {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void Update(int done, int total);
  void Finish();

 private:
  std::string label_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ncslam::apps
