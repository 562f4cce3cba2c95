#include "ncslam/core/sliding_window.h"

#include <algorithm>
#include <stdexcept>

#include "ncslam/core/factor_graph.h"

namespace ncslam {

SlidingWindow::SlidingWindow(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("SlidingWindow: capacity must be at least 1");
}

std::vector<Key> SlidingWindow::Push(Key key) {
  auto it = std::find(keys_.begin(), keys_.end(), key);
  if (it != keys_.end()) keys_.erase(it);
  keys_.push_back(key);
  std::vector<Key> evicted;
  size_t free_count = keys_.size() - anchored_.size();
  for (auto k = keys_.begin(); free_count > capacity_ && k != keys_.end();) {
    if (IsAnchored(*k)) {
      ++k;
      continue;
    }
    evicted.push_back(*k);
    k = keys_.erase(k);
    --free_count;
  }
  return evicted;
}

std::vector<Key> SlidingWindow::PushAndPrune(Key key, FactorGraph& graph) {
  std::vector<Key> evicted = Push(key);
  for (Key k : evicted) {
    if (graph.HasVariable(k)) graph.RemoveVariable(k);
  }
  return evicted;
}

void SlidingWindow::Anchor(Key key) {
  if (!Contains(key)) {
    throw std::invalid_argument("SlidingWindow::Anchor: " + KeyString(key) +
                                " is not in the window");
  }
  anchored_.insert(key);
}

bool SlidingWindow::Contains(Key key) const {
  return std::find(keys_.begin(), keys_.end(), key) != keys_.end();
}

}  // namespace ncslam
