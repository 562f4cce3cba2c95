// meta.yaml of a sequence directory: depth scale, frame rate and, for generated sequences, what
// was generated (docs/DATASET.md). Example:
//   depth_scale: 0.001   # metres per depth-PNG unit
//   fps: 30
//   object: hubble       # the rest is optional, written by the generator
//   preset: tumbling
//   seed: 7
//   sensor: kinect-noise
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace ncslam::io {

struct SequenceMeta {
  double depth_scale = 0.001;         // metres = depth PNG value * depth_scale
  double fps = 30.0;                  // frames per second; frame k is at time k / fps
  std::optional<std::string> object;  // generated: the model's name
  std::optional<std::string> preset;  // generated: the trajectory preset
  std::optional<std::uint64_t> seed;  // generated: the generator's seed
  std::optional<std::string> sensor;  // generated: the sensor (noise) model
};

// The accepted depth_scale and fps. Outside, a value is a units or writing error, and one
// beyond float made every depth pixel inf or NaN (depth_scale 1e300; 0 * inf is NaN even for
// "no measurement") or 0 (1e-300), and frame times inf (fps 1e-300). Depth scales from
// micrometres (16-bit depth up to 6.5 cm) to metres (65 km); a frame every 1000 s to 1e6 a second.
inline constexpr double kMinDepthScale = 1e-6;
inline constexpr double kMaxDepthScale = 1.0;
inline constexpr double kMinFps = 1e-3;
inline constexpr double kMaxFps = 1e6;

// Reads meta.yaml. Missing keys take the defaults above; an empty file is all defaults. Throws
// std::runtime_error naming the file (and the key) when the file is missing, is not YAML, is not
// a mapping, has an unknown key, or a value of the wrong type or range (depth_scale and fps must
// be positive and within the ranges above, seed a non-negative integer).
SequenceMeta ReadSequenceMeta(const std::filesystem::path& path);

// Writes every set field (the optional ones only when present).
void WriteSequenceMeta(const std::filesystem::path& path, const SequenceMeta& meta);

}  // namespace ncslam::io
