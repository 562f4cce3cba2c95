#include "apps/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace ncslam::apps {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::Update(int done, int total) {
  if (total <= 0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = kWidth * done / total;
    std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d  %.1f/s", label_.c_str(), filled,
                 "==============================", kWidth - filled, "", done, total, rate);
    std::fflush(stderr);
    return;
  }
  const int decile = 10 * done / total;
  if (decile != last_decile_) {
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %d/%d (%d%%), %.1f/s\n", label_.c_str(), done, total, 10 * decile,
                 rate);
  }
}

void ProgressBar::Finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace ncslam::apps
