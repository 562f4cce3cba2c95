#include "ncslam/io/run_trf.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

[[noreturn]] void Malformed(const std::filesystem::path& path, const std::string& key,
                            const std::string& expected) {
  throw std::runtime_error(fmt::format("{}: trfe: '{}' must be {}", path.string(), key, expected));
}

double Number(const YAML::Node& node, const std::filesystem::path& path, const std::string& key) {
  double value = 0.0;
  if (!node || !node.IsScalar() || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value)) {
    Malformed(path, key, "a finite number");
  }
  return value;
}

int FrameIndex(const YAML::Node& node, const std::filesystem::path& path, const std::string& key) {
  const double value = Number(node, path, key);
  if (value != std::floor(value) || value < -1 || value > std::numeric_limits<int>::max()) {
    Malformed(path, key, "a frame index");
  }
  return static_cast<int>(value);
}

Eigen::Quaterniond Quaternion(const YAML::Node& node, const std::filesystem::path& path,
                              const std::string& key) {
  if (!node.IsSequence() || node.size() != 4) Malformed(path, key, "a list of 4 numbers (x y z w)");
  const Eigen::Quaterniond q(Number(node[3], path, key), Number(node[0], path, key),
                             Number(node[1], path, key), Number(node[2], path, key));
  // Written with 6 significant digits: a unit quaternion reads back within ~1e-5 of norm 1.
  if (std::abs(q.norm() - 1.0) > 1e-3) Malformed(path, key, "a unit quaternion");
  return q.normalized();
}

// The rigidity check of every transform read from text (SE3::FromMatrix within kRigidTolerance).
SE3 Transform(const YAML::Node& node, const std::filesystem::path& path) {
  const std::string key = "T_srf_trf";
  if (!node.IsSequence() || node.size() != 4) Malformed(path, key, "4 rows of 4 numbers");
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i) {
    const YAML::Node& row = node[i];
    if (!row.IsSequence() || row.size() != 4) Malformed(path, key, "4 rows of 4 numbers");
    for (int j = 0; j < 4; ++j) T(i, j) = Number(row[j], path, key);
  }
  try {
    return SE3::FromMatrix(T, kRigidTolerance);
  } catch (const std::invalid_argument& e) {
    Malformed(path, key, std::string("a rigid transform (") + e.what() + ")");
  }
}

std::optional<RunTrf> ReadTrfSection(const YAML::Node& root,
                                     const std::filesystem::path& run_yaml) {
  const YAML::Node trfe = root.IsMap() ? root["trfe"] : YAML::Node();
  if (!trfe || !trfe.IsMap() || !trfe["state"] || trfe["state"].as<std::string>("") != "done") {
    return std::nullopt;
  }
  // The predictions can be scored only against poses written in the fused frame.
  const YAML::Node pose_frame = root["pose_frame"];
  if (pose_frame && pose_frame.as<std::string>("") != "trf") return std::nullopt;
  RunTrf run;
  run.T_srf_trf = Transform(trfe["T_srf_trf"], run_yaml);
  const YAML::Node history = trfe["history"];
  if (!history || history.IsNull()) return run;
  if (!history.IsSequence()) Malformed(run_yaml, "history", "a list");
  for (size_t i = 0; i < history.size(); ++i) {
    const YAML::Node entry = history[i];
    const std::string where = fmt::format("history[{}]", i);
    if (!entry.IsMap()) Malformed(run_yaml, where, "a mapping");
    if (!entry["q_srf_trf"]) continue;  // written before the rotations were recorded
    RunTrfPrediction p;
    p.after_frame = FrameIndex(entry["after_frame"], run_yaml, where + ".after_frame");
    p.trigger = entry["trigger"].as<std::string>("");
    p.category = entry["category"].as<std::string>("");
    p.weight = Number(entry["weight"], run_yaml, where + ".weight");
    p.supports = entry["supports"].as<bool>(false);
    p.q_srf_trf = Quaternion(entry["q_srf_trf"], run_yaml, where + ".q_srf_trf");
    run.predictions.push_back(std::move(p));
  }
  return run;
}

}  // namespace

std::optional<RunTrf> ReadRunTrf(const std::filesystem::path& run_yaml) {
  std::error_code ec;
  if (!std::filesystem::exists(run_yaml, ec)) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::Load(ReadTextFile(run_yaml));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: not valid YAML: {}", run_yaml.string(), e.what()));
  }
  // Lookups in a mapping with mappings as keys throw yaml-cpp's conversion errors: named too.
  try {
    return ReadTrfSection(root, run_yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: trfe: {}", run_yaml.string(), e.what()));
  }
}

}  // namespace ncslam::io
