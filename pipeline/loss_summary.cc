#include "ncslam/pipeline/loss_summary.h"

#include <algorithm>

namespace ncslam {

LossSummary SummariseLosses(const std::vector<FrameResult>& frames) {
  LossSummary s;
  int run = 0;  // lost frames in the open episode
  long recover_sum = 0;
  for (const FrameResult& f : frames) {
    switch (f.state) {
      case TrackingState::kSkipped:
        break;
      case TrackingState::kLost:
        if (run == 0) ++s.episodes;
        ++run;
        ++s.lost_frames;
        s.longest_lost_run = std::max(s.longest_lost_run, run);
        break;
      default:
        if (f.state == TrackingState::kRelocalised) {
          ++(f.dense_only ? s.relocalised_by_dense : s.relocalised_by_features);
        }
        if (run > 0 && f.has_pose) {
          ++s.recovered;
          recover_sum += run;
        }
        run = 0;
        break;
    }
  }
  if (s.recovered > 0) s.mean_frames_to_recover = static_cast<double>(recover_sum) / s.recovered;
  return s;
}

}  // namespace ncslam
