#include "ncslam/frontends/tracker_config.h"

#include "ncslam/frontends/parameter_ranges.h"

#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

// Far more than a config has (preprocess.denoise.radius is 3 deep; a hundred-odd parameters),
// and what YAML aliases could make of a small file otherwise: a mapping that holds itself
// ("&a {x: *a}") would be flattened without end, and mappings of aliases of mappings
// exponentially.
constexpr int kMaxNesting = 8;
constexpr int kMaxEntries = 10000;

// Flattens a YAML mapping into dotted keys of scalars; `entries` counts the entries visited.
void Flatten(const YAML::Node& node, const std::string& prefix,
             std::map<std::string, YAML::Node>& out, const std::string& file, int depth,
             int* entries) {
  if (!node.IsMap()) {
    throw std::runtime_error(file + ": " + (prefix.empty() ? "the file" : "'" + prefix + "'") +
                             " must be a mapping of parameters");
  }
  if (depth >= kMaxNesting) {
    throw std::runtime_error(file + ": '" + prefix + "' is nested deeper than any parameter");
  }
  for (const auto& item : node) {
    if (++*entries > kMaxEntries) {
      throw std::runtime_error(file + ": more than " + std::to_string(kMaxEntries) +
                               " entries (aliases repeating a mapping?)");
    }
    if (!item.first.IsScalar()) {  // "? {a: 1}: 2": a mapping or list as the key
      throw std::runtime_error(file + ": " + (prefix.empty() ? "the file" : "'" + prefix + "'") +
                               " has a key that is not a parameter name");
    }
    const std::string key =
        prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (item.second.IsMap()) {
      Flatten(item.second, key, out, file, depth + 1, entries);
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
    if (comments) {
      text << "  # " << description;
      if (const ParameterRange* range = FindParameterRange(name)) {
        text << "; range " << range->ToString();
      }
    }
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
  int entries = 0;
  Flatten(root, "", values, file, 0, &entries);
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
  // Every numeric parameter within its range (parameter_ranges.h), then the rules that join two.
  CheckParameterRanges(c);
  Check(c.preprocess.max_depth > c.preprocess.min_depth, "preprocess.min_depth/max_depth",
        "0 <= min_depth < max_depth");
  Check(c.recon.max_voxel_size >= c.recon.min_voxel_size, "recon.min_voxel_size/max_voxel_size",
        "min_voxel_size <= max_voxel_size");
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
