// A factor graph: variables under stable keys, factors between them, and which variables are
// held fixed. It stores and validates; backends (backends/) optimise it, a window at a time
// (graph_window.h). Removing a variable removes the factors that touch it, so a keyframe that
// leaves the memory pool takes its edges with it.
//
// Threads (docs/ARCHITECTURE.md, "The keyframe graph"): every public method takes the graph's
// lock, so several modules may add, remove and read variables and factors concurrently, and a
// solve copies what it needs out under the lock (ExtractWindow), runs without it, and writes its
// free variables back under it (CommitWindow). Values are read safely with PoseValue /
// BlockValues; the references returned by variable(), Get<V>() and factor() are for the thread
// that owns those variables (they stay valid until the variable or factor is removed, but their
// values change when a solve commits).
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/graph_window.h"
#include "ncslam/core/key.h"
#include "ncslam/core/variable.h"

namespace ncslam {

using FactorId = std::uint64_t;

// What one solve over a window needs, copied out of the graph so that the solve runs without
// the graph's lock: every parameter block involved (its values, manifold, whether it is held
// constant) and every factor's cost and kernel over those blocks.
struct WindowProblem {
  struct Block {
    Key key = 0;
    int index = 0;  // block index within the variable
    std::vector<double> values;
    std::unique_ptr<ceres::Manifold> manifold;  // nullptr: Euclidean
    bool constant = false;
    int elimination_group = 1;
  };
  struct Residual {
    FactorId id = 0;
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::LossFunction> loss;  // nullptr: plain squared loss
    std::vector<int> blocks;                    // indices into `blocks`, in the cost's order
  };
  std::vector<Block> blocks;  // variables in key order, each variable's blocks in order
  std::vector<Residual> residuals;
  int NumFreeBlocks() const;
};

class FactorGraph {
 public:
  FactorGraph() = default;
  FactorGraph(const FactorGraph&) = delete;
  FactorGraph& operator=(const FactorGraph&) = delete;
  // Moving takes the other graph's lock; the moved-from graph is empty.
  FactorGraph(FactorGraph&& other) noexcept;
  FactorGraph& operator=(FactorGraph&& other) noexcept;

  // Adds a variable; throws std::invalid_argument if the key is taken. Returns a reference that
  // stays valid until the variable is removed.
  Variable& AddVariable(Key key, std::unique_ptr<Variable> variable);
  PoseVariable& AddPose(Key key, const SE3& value);
  // Removes the variable and every factor that touches it; returns how many factors went.
  size_t RemoveVariable(Key key);

  bool HasVariable(Key key) const;
  Variable& variable(Key key);
  const Variable& variable(Key key) const;
  // The variable as type V; throws std::invalid_argument for an unknown key or another type.
  template <class V>
  V& Get(Key key) {
    auto* v = dynamic_cast<V*>(&variable(key));
    if (v == nullptr)
      throw std::invalid_argument("variable " + KeyString(key) + " has another type");
    return *v;
  }
  template <class V>
  const V& Get(Key key) const {
    return const_cast<FactorGraph*>(this)->Get<V>(key);
  }
  // Copies of values, safe while another thread solves (throws for an unknown key or, for
  // PoseValue, a variable that is not a pose).
  SE3 PoseValue(Key key) const;
  void SetPoseValue(Key key, const SE3& value);
  std::vector<double> BlockValues(Key key, int block) const;

  // Adds a factor; every key must name an existing variable, at most once, and the factor's
  // cost must fit its variables' blocks (sizes in key order, residual count). Throws
  // std::invalid_argument naming the factor and the mismatch otherwise. Returns its id.
  FactorId AddFactor(std::unique_ptr<Factor> factor);
  void RemoveFactor(FactorId id);
  bool HasFactor(FactorId id) const;
  const Factor& factor(FactorId id) const;
  // Ids of the factors that touch the variable, ascending.
  std::vector<FactorId> FactorsOf(Key key) const;
  // Ids of the factors that touch both variables, ascending.
  std::vector<FactorId> FactorsBetween(Key a, Key b) const;

  // Fixed variables are constant in every solve (the gauge, refined keyframes).
  void SetFixed(Key key, bool fixed = true);
  bool IsFixed(Key key) const;
  // Elimination group for Schur-type solvers: lower groups are eliminated first (e.g. the many
  // field bricks in group 0, poses in group 1). Default 1.
  void SetEliminationGroup(Key key, int group);
  int EliminationGroup(Key key) const;

  size_t NumVariables() const;
  size_t NumFactors() const;
  std::vector<Key> Keys() const;  // ascending
  // Every factor; for the owner thread (the map is not locked once returned).
  const std::map<FactorId, std::unique_ptr<Factor>>& factors() const { return factors_; }

  // The window's problem: its free variables (those named free and not fixed), the variables its
  // factors touch besides them as constants, and the factors that touch a free variable (all
  // factors for GraphWindow::Everything()). Throws std::invalid_argument when the window names a
  // key that is not in the graph.
  WindowProblem ExtractWindow(const GraphWindow& window) const;
  // Writes the free blocks of a solved window back; variables removed since the extraction are
  // skipped. Returns the number of variables written.
  size_t CommitWindow(const WindowProblem& problem);

 private:
  struct Entry {
    std::unique_ptr<Variable> variable;
    bool fixed = false;
    int elimination_group = 1;
    std::set<FactorId> factors;
  };
  // Unlocked helpers: the caller holds the lock.
  Entry& FindEntry(Key key);
  const Entry& FindEntry(Key key) const;
  void RemoveFactorLocked(FactorId id);

  mutable std::shared_mutex mutex_;
  std::map<Key, Entry> variables_;
  std::map<FactorId, std::unique_ptr<Factor>> factors_;
  FactorId next_factor_id_ = 0;
};

}  // namespace ncslam
