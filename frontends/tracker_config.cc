#include "ncslam/frontends/tracker_config.h"

#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

// Flattens a YAML mapping into dotted keys of scalars.
void Flatten(const YAML::Node& node, const std::string& prefix,
             std::map<std::string, YAML::Node>& out, const std::string& file) {
  if (!node.IsMap()) {
    throw std::runtime_error(file + ": " + (prefix.empty() ? "the file" : "'" + prefix + "'") +
                             " must be a mapping of parameters");
  }
  for (const auto& item : node) {
    const std::string key =
        prefix.empty() ? item.first.as<std::string>() : prefix + "." + item.first.as<std::string>();
    if (item.second.IsMap()) {
      Flatten(item.second, key, out, file);
    } else if (item.second.IsScalar()) {
      out[key] = item.second;
    } else {
      throw std::runtime_error(file + ": '" + key + "' must be a single value");
    }
  }
}

struct Assigner {
  std::map<std::string, YAML::Node>* values;
  std::string file;

  template <class T>
  void Set(const std::string& name, T& field, const char* type) {
    auto it = values->find(name);
    if (it == values->end()) return;
    try {
      field = it->second.as<T>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(file + ": '" + name + "' must be " + type + ", not '" +
                               it->second.as<std::string>() + "'");
    }
    values->erase(it);
  }
  void operator()(const std::string& name, double& f, const char*) { Set(name, f, "a number"); }
  void operator()(const std::string& name, int& f, const char*) { Set(name, f, "an integer"); }
  void operator()(const std::string& name, unsigned& f, const char*) {
    Set(name, f, "a non-negative integer");
  }
  void operator()(const std::string& name, bool& f, const char*) { Set(name, f, "true or false"); }
  void operator()(const std::string& name, FeatureDetector& f, const char*) {
    std::string text;
    Set(name, text, "a detector name");
    if (text.empty()) return;
    try {
      f = ParseFeatureDetector(text);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(file + ": '" + name + "': " + e.what());
    }
  }
};

struct Writer {
  std::vector<std::pair<std::string, std::string>> lines;  // dotted name, "value  # comment"
  bool comments;
  template <class T>
  void Add(const std::string& name, const T& value, const char* description) {
    std::ostringstream text;
    text << value;
    if (comments) text << "  # " << description;
    lines.emplace_back(name, text.str());
  }
  void operator()(const std::string& n, double& f, const char* d) {
    std::ostringstream v;
    v.precision(10);
    v << f;
    Add(n, v.str(), d);
  }
  void operator()(const std::string& n, int& f, const char* d) { Add(n, f, d); }
  void operator()(const std::string& n, unsigned& f, const char* d) { Add(n, f, d); }
  void operator()(const std::string& n, bool& f, const char* d) { Add(n, f ? "true" : "false", d); }
  void operator()(const std::string& n, FeatureDetector& f, const char* d) {
    Add(n, FeatureDetectorName(f), d);
  }
};

void Check(bool ok, const std::string& name, const std::string& expected) {
  if (!ok) throw std::invalid_argument("config: " + name + " must be " + expected);
}

}  // namespace

TrackerConfig LoadTrackerConfig(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw std::runtime_error(file + ": config file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": not valid YAML: " + e.what());
  }
  TrackerConfig config;
  std::map<std::string, YAML::Node> values;
  if (root.IsNull()) return config;  // an empty file: all defaults
  Flatten(root, "", values, file);
  Assigner assign{&values, file};
  VisitTrackerConfig(config, assign);
  if (!values.empty()) {
    throw std::runtime_error(file + ": unknown parameter '" + values.begin()->first +
                             "' (ncslam track --print-config lists them)");
  }
  try {
    ValidateTrackerConfig(config);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  return config;
}

void ValidateTrackerConfig(const TrackerConfig& c) {
  Check(c.tracking.memory_frames >= 1, "tracking.memory_frames", "at least 1");
  Check(c.tracking.min_inliers >= 3, "tracking.min_inliers", "at least 3");
  Check(c.tracking.threshold_sigmas > 0, "tracking.threshold_sigmas", "positive");
  Check(c.tracking.keypoint_sigma_px >= 0, "tracking.keypoint_sigma_px", "non-negative");
  Check(c.tracking.relocalize_min_inliers >= 3, "tracking.relocalize_min_inliers", "at least 3");
  Check(c.tracking.max_jump_rotation_deg > 0, "tracking.max_jump_rotation_deg", "positive");
  Check(c.tracking.max_jump_translation_ratio > 0, "tracking.max_jump_translation_ratio",
        "positive");
  Check(c.graph.huber_width > 0, "graph.huber_width", "positive");
  Check(c.graph.normal_weight >= 0, "graph.normal_weight", "non-negative");
  Check(c.graph.max_iterations >= 0, "graph.max_iterations", "non-negative");
  Check(c.dense.iterations >= 0, "dense.iterations", "non-negative");
  Check(c.dense.distance_gate_factor > 0, "dense.distance_gate_factor", "positive");
  Check(c.dense.plane_gate_factor > 0, "dense.plane_gate_factor", "positive");
  Check(c.dense.max_normal_angle_deg > 0 && c.dense.max_normal_angle_deg <= 90,
        "dense.max_normal_angle_deg", "in (0, 90]");
  Check(c.dense.search_radius >= 0, "dense.search_radius", "non-negative");
  Check(c.dense.min_matches >= 6, "dense.min_matches", "at least 6");
  Check(c.dense.min_tracking_matches >= 6, "dense.min_tracking_matches", "at least 6");
  Check(c.pool.max_keyframes >= 2, "pool.max_keyframes", "at least 2");
  Check(c.pool.cloud_stride >= 1, "pool.cloud_stride", "at least 1");
  Check(c.pool.keyframe_rotation_deg > 0, "pool.keyframe_rotation_deg", "positive");
  Check(c.pool.keyframe_displacement_ratio > 0, "pool.keyframe_displacement_ratio", "positive");
  Check(c.features.max_features > 0, "features.max_features", "positive");
  Check(c.matching.ratio > 0 && c.matching.ratio <= 1, "matching.ratio", "in (0, 1]");
  Check(c.ransac.inlier_threshold > 0, "ransac.inlier_threshold", "positive");
  Check(c.ransac.confidence > 0 && c.ransac.confidence < 1, "ransac.confidence", "in (0, 1)");
  Check(c.trfe.min_coverage >= 0 && c.trfe.min_coverage <= 1, "trfe.min_coverage", "in [0, 1]");
  Check(c.trfe.min_keyframes >= 1, "trfe.min_keyframes", "at least 1");
  Check(c.trfe.coverage_angle_deg > 0 && c.trfe.coverage_angle_deg <= 180,
        "trfe.coverage_angle_deg", "in (0, 180]");
  Check(c.trfe.sigma_rotation_deg > 0, "trfe.sigma_rotation_deg", "positive");
  Check(c.trfe.sigma_translation_ratio > 0, "trfe.sigma_translation_ratio", "positive");
  Check(c.preprocess.min_depth >= 0 && c.preprocess.max_depth > c.preprocess.min_depth,
        "preprocess.min_depth/max_depth", "0 <= min_depth < max_depth");
}

std::string TrackerConfigYaml(const TrackerConfig& config, bool comments) {
  TrackerConfig copy = config;
  Writer writer{{}, comments};
  VisitTrackerConfig(copy, writer);
  // Nest by the dotted prefixes, keeping the visiting order.
  std::ostringstream out;
  std::vector<std::string> open;
  for (const auto& [name, value] : writer.lines) {
    std::vector<std::string> parts;
    std::stringstream ss(name);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    open.resize(common);
    for (size_t d = common; d + 1 < parts.size(); ++d) {
      out << std::string(2 * d, ' ') << parts[d] << ":\n";
      open.push_back(parts[d]);
    }
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << value << "\n";
  }
  return out.str();
}

}  // namespace ncslam
