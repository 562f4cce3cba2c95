#include "ncslam/io/sequence_meta.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

constexpr const char* kKnownKeys = "depth_scale, fps, object, preset, seed, sensor";

[[noreturn]] void ThrowBadValue(const std::filesystem::path& path, const std::string& key,
                                const std::string& expected) {
  throw std::runtime_error(fmt::format("{}: '{}' must be {}", path.string(), key, expected));
}

// A positive number within [min, max] (`unit` says what it measures, for the message).
double PositiveNumber(const YAML::Node& node, const std::filesystem::path& path,
                      const std::string& key, double min, double max, const char* unit) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value) ||
      !(value > 0.0)) {
    ThrowBadValue(path, key, "a positive number");
  }
  if (value < min || value > max) {
    ThrowBadValue(path, key,
                  fmt::format("in [{:g}, {:g}] ({}), found {:g}", min, max, unit, value));
  }
  return value;
}

std::string Text(const YAML::Node& node, const std::filesystem::path& path,
                 const std::string& key) {
  if (!node.IsScalar()) ThrowBadValue(path, key, "a string");
  return node.Scalar();
}

}  // namespace

SequenceMeta ReadSequenceMeta(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: not valid YAML: {}", path.string(), e.what()));
  }
  SequenceMeta meta;
  if (root.IsNull()) return meta;
  if (!root.IsMap()) {
    throw std::runtime_error(
        fmt::format("{}: expected a mapping of keys ({})", path.string(), kKnownKeys));
  }
  for (const auto& item : root) {
    const std::string key = item.first.Scalar();
    const YAML::Node& value = item.second;
    if (key == "depth_scale") {
      meta.depth_scale =
          PositiveNumber(value, path, key, kMinDepthScale, kMaxDepthScale, "metres per unit");
    } else if (key == "fps") {
      meta.fps = PositiveNumber(value, path, key, kMinFps, kMaxFps, "frames per second");
    } else if (key == "object") {
      meta.object = Text(value, path, key);
    } else if (key == "preset") {
      meta.preset = Text(value, path, key);
    } else if (key == "sensor") {
      meta.sensor = Text(value, path, key);
    } else if (key == "seed") {
      std::uint64_t seed = 0;
      const std::string scalar = value.IsScalar() ? value.Scalar() : "";
      if (scalar.empty() || scalar[0] == '-' ||
          !YAML::convert<std::uint64_t>::decode(value, seed)) {
        ThrowBadValue(path, key, "a non-negative integer");
      }
      meta.seed = seed;
    } else {
      throw std::runtime_error(
          fmt::format("{}: unknown key '{}' (known keys: {})", path.string(), key, kKnownKeys));
    }
  }
  return meta;
}

void WriteSequenceMeta(const std::filesystem::path& path, const SequenceMeta& meta) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "depth_scale" << YAML::Value << FormatExact(meta.depth_scale);
  out << YAML::Key << "fps" << YAML::Value << FormatExact(meta.fps);
  if (meta.object) out << YAML::Key << "object" << YAML::Value << *meta.object;
  if (meta.preset) out << YAML::Key << "preset" << YAML::Value << *meta.preset;
  if (meta.seed) out << YAML::Key << "seed" << YAML::Value << *meta.seed;
  if (meta.sensor) out << YAML::Key << "sensor" << YAML::Value << *meta.sensor;
  out << YAML::EndMap;
  WriteTextFile(path, std::string(out.c_str()) + "\n");
}

}  // namespace ncslam::io
