// How often a run lost the target and how often it came back (docs/RELIABILITY.md "States"),
// from the per-frame tracking states.
//
// A loss episode is a maximal run of consecutive lost frames (skipped frames, whose files could
// not be read, neither start nor end one). It is recovered when a frame with a pose follows it
// (state relocalised: by features against the whole pool, or by the dense term); an episode
// still open at the end of the sequence is not. The relocalisation success rate is recovered /
// episodes.
#pragma once

#include <vector>

#include "ncslam/frontends/tracker.h"

namespace ncslam {

struct LossSummary {
  int episodes = 0;
  int recovered = 0;
  int longest_lost_run = 0;  // frames
  int lost_frames = 0;
  double mean_frames_to_recover = 0.0;  // over the recovered episodes (0 when none)
  int relocalised_by_features = 0;      // frames in state relocalised, by how
  int relocalised_by_dense = 0;
  // recovered / episodes; 1 when there was no episode.
  double success_rate() const {
    return episodes == 0 ? 1.0 : static_cast<double>(recovered) / episodes;
  }
};

LossSummary SummariseLosses(const std::vector<FrameResult>& frames);

}  // namespace ncslam
