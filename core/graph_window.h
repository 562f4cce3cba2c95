// The part of a factor graph that one solve optimises: its free keys. A solve over a window
// takes every factor that touches a free key; the other variables those factors touch join it
// as constants, so the rest of the graph holds the window in place without moving. Variables
// fixed in the graph (FactorGraph::SetFixed) stay constant even when the window names them.
//
// The tracker's window is the current frame, plus its non-fixed memory references when
// graph.optimize_memory_poses is on; a reconstruction round's is its keyframes and field
// blocks; TRF alignment's is T_srf_trf alone (docs/ARCHITECTURE.md, "The keyframe graph").
// Why the rest is held fixed rather than marginalised: the tracker's window is chosen by
// visibility, not by age, so a keyframe that leaves it comes back later; a marginal prior
// built when it left would count its measurements a second time when it returns.
#pragma once

#include <initializer_list>
#include <set>

#include "ncslam/core/key.h"

namespace ncslam {

class GraphWindow {
 public:
  GraphWindow() = default;
  GraphWindow(std::initializer_list<Key> free) : free_(free) {}
  // Every variable of the graph free (but the fixed ones), and every factor in the solve.
  static GraphWindow Everything();

  void Free(Key key) { free_.insert(key); }
  void Remove(Key key) { free_.erase(key); }
  bool IsFree(Key key) const { return everything_ || free_.count(key) != 0; }
  bool everything() const { return everything_; }
  // The keys named free (empty for Everything()).
  const std::set<Key>& free_keys() const { return free_; }
  size_t size() const { return free_.size(); }

 private:
  std::set<Key> free_;
  bool everything_ = false;
};

}  // namespace ncslam
