// Bookkeeping for a sliding window of keys (keyframes): the newest `capacity` keys are kept,
// anchored keys (frame 0, which defines the SRF) are never evicted and do not count against
// the capacity. Push returns what fell out, for the caller to remove from (or fix in) the graph.
#pragma once

#include <cstddef>
#include <deque>
#include <set>
#include <vector>

#include "ncslam/core/key.h"

namespace ncslam {

class FactorGraph;

class SlidingWindow {
 public:
  explicit SlidingWindow(size_t capacity);

  // Adds key as the newest; returns the evicted keys, oldest first. Pushing a key that is
  // already in the window moves it to the newest position.
  std::vector<Key> Push(Key key);
  // Push, then remove the evicted keys (and their factors) from the graph.
  std::vector<Key> PushAndPrune(Key key, FactorGraph& graph);
  void Anchor(Key key);  // the key must be in the window

  bool Contains(Key key) const;
  bool IsAnchored(Key key) const { return anchored_.count(key) != 0; }
  // All keys, oldest first (anchored ones included, in the order they were pushed).
  std::vector<Key> keys() const { return {keys_.begin(), keys_.end()}; }
  size_t size() const { return keys_.size(); }
  size_t capacity() const { return capacity_; }

 private:
  size_t capacity_;
  std::deque<Key> keys_;
  std::set<Key> anchored_;
};

}  // namespace ncslam
