#include "ncslam/pipeline/sequence_depth_views.h"

#include <map>
#include <memory>
#include <stdexcept>

#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/dataset_layout.h"

namespace ncslam {

std::function<bool(int, eval::DepthView&)> SequenceDepthViews(
    const std::filesystem::path& sequence_dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(sequence_dir / io::kDepthDir, ec)) return {};
  auto reader = std::make_shared<const SequenceReader>(sequence_dir);
  auto position = std::make_shared<std::map<int, int>>();  // frame index -> reader position
  for (int k = 0; k < reader->NumFrames(); ++k) (*position)[reader->FrameIndex(k)] = k;
  return [reader, position](int frame_index, eval::DepthView& view) {
    const auto it = position->find(frame_index);
    if (it == position->end()) return false;
    RgbdFrame frame;
    try {
      frame = reader->Read(it->second);
    } catch (const std::runtime_error&) {
      return false;  // unreadable (the tracker skipped it too): no depth to count
    }
    if (!frame.depth.isContinuous()) frame.depth = frame.depth.clone();
    if (!frame.mask.empty() && !frame.mask.isContinuous()) frame.mask = frame.mask.clone();
    view.K = frame.K;
    view.width = frame.depth.cols;
    view.height = frame.depth.rows;
    const auto* depth = frame.depth.ptr<float>(0);
    view.depth.assign(depth, depth + frame.depth.total());
    view.mask.clear();
    if (!frame.mask.empty()) {
      const auto* mask = frame.mask.ptr<std::uint8_t>(0);
      view.mask.assign(mask, mask + frame.mask.total());
    }
    return true;
  };
}

}  // namespace ncslam
