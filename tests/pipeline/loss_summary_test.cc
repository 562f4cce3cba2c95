#include "ncslam/pipeline/loss_summary.h"

#include <gtest/gtest.h>

namespace ncslam {
namespace {

// One FrameResult per letter: i initialised, t tracking, l lost, r relocalised by features,
// d relocalised by the dense term, s skipped, w waiting.
std::vector<FrameResult> Frames(const std::string& states) {
  std::vector<FrameResult> out;
  for (char c : states) {
    FrameResult f;
    f.frame_index = static_cast<int>(out.size());
    f.has_pose = c != 's' && c != 'w';
    switch (c) {
      case 'i':
        f.state = TrackingState::kInitialised;
        break;
      case 't':
        f.state = TrackingState::kTracking;
        break;
      case 'l':
        f.state = TrackingState::kLost;
        break;
      case 'r':
        f.state = TrackingState::kRelocalised;
        f.note = "relocalised after: x";
        break;
      case 'd':
        f.state = TrackingState::kRelocalised;
        f.dense_only = true;
        break;
      case 's':
        f.state = TrackingState::kSkipped;
        break;
      default:
        f.state = TrackingState::kWaiting;
        break;
    }
    out.push_back(f);
  }
  return out;
}

TEST(LossSummary, CountsEpisodesTheirRecoveryAndTheLongestRun) {
  const LossSummary s = SummariseLosses(Frames("witttllltrtlldtttlllll"));
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.recovered, 2);  // the last one is still open at the end
  EXPECT_EQ(s.lost_frames, 10);
  EXPECT_EQ(s.longest_lost_run, 5);
  EXPECT_DOUBLE_EQ(s.mean_frames_to_recover, 2.5);  // 3 and 2 frames
  EXPECT_EQ(s.relocalised_by_features, 1);          // frame 9 (after tracking failed on it)
  EXPECT_EQ(s.relocalised_by_dense, 1);
  EXPECT_DOUBLE_EQ(s.success_rate(), 2.0 / 3.0);
}

TEST(LossSummary, SkippedFramesNeitherStartNorEndAnEpisode) {
  const LossSummary s = SummariseLosses(Frames("itllsslltsst"));
  EXPECT_EQ(s.episodes, 1);
  EXPECT_EQ(s.recovered, 1);
  EXPECT_EQ(s.longest_lost_run, 4);
}

TEST(LossSummary, ARunWithoutLossesHasRateOne) {
  const LossSummary s = SummariseLosses(Frames("itttt"));
  EXPECT_EQ(s.episodes, 0);
  EXPECT_EQ(s.longest_lost_run, 0);
  EXPECT_DOUBLE_EQ(s.success_rate(), 1.0);
  EXPECT_EQ(SummariseLosses({}).episodes, 0);
}

}  // namespace
}  // namespace ncslam
