// How well a TRFE-Net's part head (trfe_net.h, `trfe train --part-weight`) names the part of
// the spacecraft each of its centres lies on, on clouds whose rows carry their parts
// (sim::TrfeCloud::part): per part, the centres of that part and how many of them the head
// named right (its recall), and how many centres it named that part (for its precision).
// Heavy header (Torch): frontends/trfe and apps only.
#pragma once

#include <string>
#include <vector>

#include "ncslam/frontends/trfe/trfe_net.h"
#include "ncslam/sim/trfe_dataset.h"

namespace ncslam::trfe {

struct TrfePartScores {
  // Indexed by part (sim::SpacecraftPart); centres whose part is not known are not counted.
  std::vector<long> centres;  // centres of the part
  std::vector<long> right;    // ... that the head named it
  std::vector<long> named;    // centres of known part that the head named the part
};

// Clouds without parts (rendered ones) count for nothing. Throws std::invalid_argument when the
// network has no part head. The clouds go through the
// network's input frame as in training (one view, no flips), batch_size at a time.
TrfePartScores EvaluatePartHead(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                                int batch_size = 32);

// One line per part with centres or names, e.g.
//   "  aperture_door   recall  41.2% of 3120 centres, precision  63.0%".
std::string DescribePartScores(const TrfePartScores& scores);

}  // namespace ncslam::trfe
