#include "ncslam/core/factor_graph.h"

#include <algorithm>

namespace ncslam {

Variable& FactorGraph::AddVariable(Key key, std::unique_ptr<Variable> variable) {
  if (!variable) throw std::invalid_argument("AddVariable(" + KeyString(key) + "): null variable");
  if (HasVariable(key)) {
    throw std::invalid_argument("AddVariable: key " + KeyString(key) + " is already in the graph");
  }
  Entry& entry = variables_[key];
  entry.variable = std::move(variable);
  return *entry.variable;
}

PoseVariable& FactorGraph::AddPose(Key key, const SE3& value) {
  return static_cast<PoseVariable&>(AddVariable(key, std::make_unique<PoseVariable>(value)));
}

size_t FactorGraph::RemoveVariable(Key key) {
  const std::set<FactorId> attached = FindEntry(key).factors;
  for (FactorId id : attached) RemoveFactor(id);
  variables_.erase(key);
  return attached.size();
}

FactorGraph::Entry& FactorGraph::FindEntry(Key key) {
  auto it = variables_.find(key);
  if (it == variables_.end()) {
    throw std::invalid_argument("no variable " + KeyString(key) + " in the graph");
  }
  return it->second;
}

const FactorGraph::Entry& FactorGraph::FindEntry(Key key) const {
  return const_cast<FactorGraph*>(this)->FindEntry(key);
}

Variable& FactorGraph::variable(Key key) { return *FindEntry(key).variable; }
const Variable& FactorGraph::variable(Key key) const { return *FindEntry(key).variable; }

FactorId FactorGraph::AddFactor(std::unique_ptr<Factor> factor) {
  if (!factor) throw std::invalid_argument("AddFactor: null factor");
  const std::vector<Key>& keys = factor->keys();
  if (keys.empty())
    throw std::invalid_argument("AddFactor: " + factor->TypeName() + " has no keys");
  std::vector<Key> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw std::invalid_argument("AddFactor: " + factor->TypeName() + " names a variable twice");
  }
  for (Key key : keys) {
    if (!HasVariable(key)) {
      throw std::invalid_argument("AddFactor: " + factor->TypeName() + " refers to " +
                                  KeyString(key) + ", which is not in the graph");
    }
  }
  const FactorId id = next_factor_id_++;
  for (Key key : keys) variables_[key].factors.insert(id);
  factors_.emplace(id, std::move(factor));
  return id;
}

void FactorGraph::RemoveFactor(FactorId id) {
  auto it = factors_.find(id);
  if (it == factors_.end()) {
    throw std::invalid_argument("RemoveFactor: no factor with id " + std::to_string(id));
  }
  for (Key key : it->second->keys()) variables_[key].factors.erase(id);
  factors_.erase(it);
}

const Factor& FactorGraph::factor(FactorId id) const {
  auto it = factors_.find(id);
  if (it == factors_.end()) throw std::invalid_argument("no factor with id " + std::to_string(id));
  return *it->second;
}

std::vector<FactorId> FactorGraph::FactorsOf(Key key) const {
  const auto& ids = FindEntry(key).factors;
  return {ids.begin(), ids.end()};
}

void FactorGraph::SetFixed(Key key, bool fixed) { FindEntry(key).fixed = fixed; }
bool FactorGraph::IsFixed(Key key) const { return FindEntry(key).fixed; }

void FactorGraph::SetEliminationGroup(Key key, int group) {
  if (group < 0) throw std::invalid_argument("elimination group must be >= 0");
  FindEntry(key).elimination_group = group;
}
int FactorGraph::EliminationGroup(Key key) const { return FindEntry(key).elimination_group; }

std::vector<Key> FactorGraph::Keys() const {
  std::vector<Key> keys;
  keys.reserve(variables_.size());
  for (const auto& [key, entry] : variables_) keys.push_back(key);
  return keys;
}

}  // namespace ncslam
