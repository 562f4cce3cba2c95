#include "ncslam/core/factor_graph.h"

#include <algorithm>
#include <mutex>

namespace ncslam {

using ReadLock = std::shared_lock<std::shared_mutex>;
using WriteLock = std::unique_lock<std::shared_mutex>;

int WindowProblem::NumFreeBlocks() const {
  return static_cast<int>(
      std::count_if(blocks.begin(), blocks.end(), [](const Block& b) { return !b.constant; }));
}

FactorGraph::FactorGraph(FactorGraph&& other) noexcept {
  WriteLock lock(other.mutex_);
  variables_ = std::move(other.variables_);
  factors_ = std::move(other.factors_);
  next_factor_id_ = other.next_factor_id_;
  other.variables_.clear();
  other.factors_.clear();
}

FactorGraph& FactorGraph::operator=(FactorGraph&& other) noexcept {
  if (this == &other) return *this;
  std::scoped_lock lock(mutex_, other.mutex_);
  variables_ = std::move(other.variables_);
  factors_ = std::move(other.factors_);
  next_factor_id_ = other.next_factor_id_;
  other.variables_.clear();
  other.factors_.clear();
  return *this;
}

Variable& FactorGraph::AddVariable(Key key, std::unique_ptr<Variable> variable) {
  if (!variable) throw std::invalid_argument("AddVariable(" + KeyString(key) + "): null variable");
  WriteLock lock(mutex_);
  if (variables_.count(key) != 0) {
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
  WriteLock lock(mutex_);
  const std::set<FactorId> attached = FindEntry(key).factors;
  for (FactorId id : attached) RemoveFactorLocked(id);
  variables_.erase(key);
  return attached.size();
}

bool FactorGraph::HasVariable(Key key) const {
  ReadLock lock(mutex_);
  return variables_.count(key) != 0;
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

Variable& FactorGraph::variable(Key key) {
  ReadLock lock(mutex_);
  return *FindEntry(key).variable;
}
const Variable& FactorGraph::variable(Key key) const {
  ReadLock lock(mutex_);
  return *FindEntry(key).variable;
}

SE3 FactorGraph::PoseValue(Key key) const {
  ReadLock lock(mutex_);
  const auto* pose = dynamic_cast<const PoseVariable*>(FindEntry(key).variable.get());
  if (pose == nullptr) throw std::invalid_argument("variable " + KeyString(key) + " is not a pose");
  return pose->value();
}

void FactorGraph::SetPoseValue(Key key, const SE3& value) {
  WriteLock lock(mutex_);
  auto* pose = dynamic_cast<PoseVariable*>(FindEntry(key).variable.get());
  if (pose == nullptr) throw std::invalid_argument("variable " + KeyString(key) + " is not a pose");
  pose->set_value(value);
}

std::vector<double> FactorGraph::BlockValues(Key key, int block) const {
  ReadLock lock(mutex_);
  const Variable& v = *FindEntry(key).variable;
  const double* data = v.BlockData(block);
  return {data, data + v.BlockSize(block)};
}

FactorId FactorGraph::AddFactor(std::unique_ptr<Factor> factor) {
  if (!factor) throw std::invalid_argument("AddFactor: null factor");
  const std::vector<Key>& keys = factor->keys();
  const std::string name = factor->TypeName();
  if (keys.empty()) throw std::invalid_argument("AddFactor: " + name + " has no keys");
  std::vector<Key> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw std::invalid_argument("AddFactor: " + name + " names a variable twice");
  }
  // The cost is checked against the variables now, not when a backend first solves: a factor
  // written for other block sizes fails where it is added.
  const std::unique_ptr<ceres::CostFunction> cost = factor->CreateCost();
  if (!cost) throw std::invalid_argument("AddFactor: " + name + " made no cost");
  WriteLock lock(mutex_);
  std::vector<int> expected;
  std::string layout;
  for (Key key : keys) {
    auto it = variables_.find(key);
    if (it == variables_.end()) {
      throw std::invalid_argument("AddFactor: " + name + " refers to " + KeyString(key) +
                                  ", which is not in the graph");
    }
    const Variable& v = *it->second.variable;
    for (int b = 0; b < v.NumBlocks(); ++b) {
      expected.push_back(v.BlockSize(b));
      layout += (layout.empty() ? "" : ", ") + std::to_string(v.BlockSize(b));
    }
  }
  if (expected != cost->parameter_block_sizes()) {
    std::string given;
    for (int32_t s : cost->parameter_block_sizes()) {
      given += (given.empty() ? "" : ", ") + std::to_string(s);
    }
    throw std::invalid_argument("AddFactor: " + name + "'s cost takes blocks of sizes (" + given +
                                ") but its variables have (" + layout + ")");
  }
  const FactorId id = next_factor_id_++;
  for (Key key : keys) variables_[key].factors.insert(id);
  factors_.emplace(id, std::move(factor));
  return id;
}

void FactorGraph::RemoveFactorLocked(FactorId id) {
  auto it = factors_.find(id);
  if (it == factors_.end()) {
    throw std::invalid_argument("RemoveFactor: no factor with id " + std::to_string(id));
  }
  for (Key key : it->second->keys()) variables_[key].factors.erase(id);
  factors_.erase(it);
}

void FactorGraph::RemoveFactor(FactorId id) {
  WriteLock lock(mutex_);
  RemoveFactorLocked(id);
}

bool FactorGraph::HasFactor(FactorId id) const {
  ReadLock lock(mutex_);
  return factors_.count(id) != 0;
}

const Factor& FactorGraph::factor(FactorId id) const {
  ReadLock lock(mutex_);
  auto it = factors_.find(id);
  if (it == factors_.end()) throw std::invalid_argument("no factor with id " + std::to_string(id));
  return *it->second;
}

std::vector<FactorId> FactorGraph::FactorsOf(Key key) const {
  ReadLock lock(mutex_);
  const auto& ids = FindEntry(key).factors;
  return {ids.begin(), ids.end()};
}

std::vector<FactorId> FactorGraph::FactorsBetween(Key a, Key b) const {
  ReadLock lock(mutex_);
  const auto& of_a = FindEntry(a).factors;
  const auto& of_b = FindEntry(b).factors;
  std::vector<FactorId> both;
  std::set_intersection(of_a.begin(), of_a.end(), of_b.begin(), of_b.end(),
                        std::back_inserter(both));
  return both;
}

void FactorGraph::SetFixed(Key key, bool fixed) {
  WriteLock lock(mutex_);
  FindEntry(key).fixed = fixed;
}
bool FactorGraph::IsFixed(Key key) const {
  ReadLock lock(mutex_);
  return FindEntry(key).fixed;
}

void FactorGraph::SetEliminationGroup(Key key, int group) {
  if (group < 0) throw std::invalid_argument("elimination group must be >= 0");
  WriteLock lock(mutex_);
  FindEntry(key).elimination_group = group;
}
int FactorGraph::EliminationGroup(Key key) const {
  ReadLock lock(mutex_);
  return FindEntry(key).elimination_group;
}

size_t FactorGraph::NumVariables() const {
  ReadLock lock(mutex_);
  return variables_.size();
}
size_t FactorGraph::NumFactors() const {
  ReadLock lock(mutex_);
  return factors_.size();
}

std::vector<Key> FactorGraph::Keys() const {
  ReadLock lock(mutex_);
  std::vector<Key> keys;
  keys.reserve(variables_.size());
  for (const auto& [key, entry] : variables_) keys.push_back(key);
  return keys;
}

WindowProblem FactorGraph::ExtractWindow(const GraphWindow& window) const {
  ReadLock lock(mutex_);
  // Which variables take part (free ones, and those the window's factors touch) and which
  // factors: those touching a free variable, or all of them for Everything().
  std::set<Key> involved;
  std::set<FactorId> factor_ids;
  auto is_free = [&](Key key, const Entry& e) { return !e.fixed && window.IsFree(key); };
  if (window.everything()) {
    for (const auto& [key, entry] : variables_) involved.insert(key);
    for (const auto& [id, factor] : factors_) factor_ids.insert(id);
  } else {
    for (Key key : window.free_keys()) {
      const Entry& entry = FindEntry(key);
      involved.insert(key);
      if (entry.fixed) continue;
      factor_ids.insert(entry.factors.begin(), entry.factors.end());
    }
    for (FactorId id : factor_ids) {
      for (Key key : factors_.at(id)->keys()) involved.insert(key);
    }
  }
  WindowProblem problem;
  std::map<Key, int> first_block;
  for (Key key : involved) {
    const Entry& entry = variables_.at(key);
    const Variable& v = *entry.variable;
    first_block[key] = static_cast<int>(problem.blocks.size());
    for (int b = 0; b < v.NumBlocks(); ++b) {
      WindowProblem::Block block;
      block.key = key;
      block.index = b;
      block.values.assign(v.BlockData(b), v.BlockData(b) + v.BlockSize(b));
      block.manifold = v.CreateManifold(b);
      block.constant = !is_free(key, entry);
      block.elimination_group = entry.elimination_group;
      problem.blocks.push_back(std::move(block));
    }
  }
  for (FactorId id : factor_ids) {
    const Factor& factor = *factors_.at(id);
    WindowProblem::Residual residual;
    residual.id = id;
    residual.cost = factor.CreateCost();
    residual.loss = factor.CreateLoss();
    for (Key key : factor.keys()) {
      const int n = variables_.at(key).variable->NumBlocks();
      for (int b = 0; b < n; ++b) residual.blocks.push_back(first_block[key] + b);
    }
    problem.residuals.push_back(std::move(residual));
  }
  return problem;
}

size_t FactorGraph::CommitWindow(const WindowProblem& problem) {
  WriteLock lock(mutex_);
  std::set<Key> written;
  for (const WindowProblem::Block& block : problem.blocks) {
    if (block.constant) continue;
    auto it = variables_.find(block.key);
    if (it == variables_.end()) continue;  // removed while the window was solved
    Variable& v = *it->second.variable;
    std::copy(block.values.begin(), block.values.end(), v.BlockData(block.index));
    written.insert(block.key);
  }
  return written.size();
}

}  // namespace ncslam
