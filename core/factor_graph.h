// A factor graph: variables under stable keys, factors between them, and which variables are
// held fixed. It only stores and validates; backends (backends/) optimise it. Removing a
// variable removes the factors that touch it, so a sliding window of keyframes is kept by
// adding the new frame and removing the one that leaves.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/key.h"
#include "ncslam/core/variable.h"

namespace ncslam {

using FactorId = std::uint64_t;

class FactorGraph {
 public:
  // Adds a variable; throws std::invalid_argument if the key is taken. Returns a reference that
  // stays valid until the variable is removed.
  Variable& AddVariable(Key key, std::unique_ptr<Variable> variable);
  PoseVariable& AddPose(Key key, const SE3& value);
  // Removes the variable and every factor that touches it; returns how many factors went.
  size_t RemoveVariable(Key key);

  bool HasVariable(Key key) const { return variables_.count(key) != 0; }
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

  // Adds a factor; every key must name an existing variable, at most once. Returns its id.
  FactorId AddFactor(std::unique_ptr<Factor> factor);
  void RemoveFactor(FactorId id);
  bool HasFactor(FactorId id) const { return factors_.count(id) != 0; }
  const Factor& factor(FactorId id) const;
  // Ids of the factors that touch the variable, ascending.
  std::vector<FactorId> FactorsOf(Key key) const;

  // Fixed variables are constant in the solve (the gauge, refined keyframes).
  void SetFixed(Key key, bool fixed = true);
  bool IsFixed(Key key) const;
  // Elimination group for Schur-type solvers: lower groups are eliminated first (e.g. the many
  // field bricks in group 0, poses in group 1). Default 1.
  void SetEliminationGroup(Key key, int group);
  int EliminationGroup(Key key) const;

  size_t NumVariables() const { return variables_.size(); }
  size_t NumFactors() const { return factors_.size(); }
  std::vector<Key> Keys() const;  // ascending
  const std::map<FactorId, std::unique_ptr<Factor>>& factors() const { return factors_; }

 private:
  struct Entry {
    std::unique_ptr<Variable> variable;
    bool fixed = false;
    int elimination_group = 1;
    std::set<FactorId> factors;
  };
  Entry& FindEntry(Key key);
  const Entry& FindEntry(Key key) const;

  std::map<Key, Entry> variables_;
  std::map<FactorId, std::unique_ptr<Factor>> factors_;
  FactorId next_factor_id_ = 0;
};

}  // namespace ncslam
