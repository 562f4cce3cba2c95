#include "ncslam/training/trfe_part_evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "ncslam/frontends/trfe/trfe_inference.h"
#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::trfe {

TrfePartScores EvaluatePartHead(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                                int batch_size) {
  const int64_t parts = net.options().part_classes;
  if (parts <= 0) throw std::invalid_argument("EvaluatePartHead: the network has no part head");
  if (batch_size < 1) throw std::invalid_argument("EvaluatePartHead: batch size must be positive");
  TrfePartScores scores;
  scores.centres.assign(parts, 0);
  scores.right.assign(parts, 0);
  scores.named.assign(parts, 0);
  torch::NoGradGuard no_grad;
  net.eval();
  for (size_t begin = 0; begin < clouds.size(); begin += batch_size) {
    const size_t end = std::min(clouds.size(), begin + batch_size);
    std::vector<CloudMatrix6f> inputs;
    std::vector<sim::TrfeCloud> batch(clouds.begin() + begin, clouds.begin() + end);
    for (const sim::TrfeCloud& c : batch) inputs.push_back(c.points_normals);
    std::vector<Eigen::Matrix3d> R_cloud_input;
    const TrfeNetOutput out =
        net.forward(StackInput(inputs, InputFrameOf(net.options()), &R_cloud_input));
    const auto named = out.part_logits.argmax(1).contiguous();  // (B, S)
    const auto rows = out.centre_index.contiguous();
    const auto n = named.accessor<int64_t, 2>();
    const auto r = rows.accessor<int64_t, 2>();
    for (int64_t b = 0; b < named.size(0); ++b) {
      const std::vector<std::int8_t>& part = batch[b].part;
      for (int64_t s = 0; s < named.size(1); ++s) {
        if (part.empty()) continue;
        const int truth = part[r[b][s]];
        if (truth < 0 || truth >= parts) continue;
        ++scores.centres[truth];
        ++scores.named[n[b][s]];
        if (n[b][s] == truth) ++scores.right[truth];
      }
    }
  }
  return scores;
}

std::string DescribePartScores(const TrfePartScores& s) {
  std::string out;
  for (size_t p = 0; p < s.centres.size(); ++p) {
    if (s.centres[p] == 0 && s.named[p] == 0) continue;
    const std::string name = static_cast<int>(p) < sim::kNumSpacecraftParts
                                 ? sim::SpacecraftPartName(static_cast<sim::SpacecraftPart>(p))
                                 : fmt::format("part {}", p);
    const std::string recall =
        s.centres[p] > 0 ? fmt::format("{:5.1f}%", 100.0 * s.right[p] / s.centres[p]) : "    -";
    const std::string precision =
        s.named[p] > 0 ? fmt::format("{:5.1f}%", 100.0 * s.right[p] / s.named[p]) : "    -";
    out += fmt::format("  {:<15} recall {} of {} centres, precision {}\n", name, recall,
                       s.centres[p], precision);
  }
  return out;
}

}  // namespace ncslam::trfe
