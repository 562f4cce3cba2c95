#include "ncslam/io/pose_io.h"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

constexpr int kPoseValues = 16;

// The frame index of a pose file stem, or -1 when the stem is not all digits.
int FrameIndexOfStem(const std::string& stem) {
  if (stem.empty() || stem.size() > 9) return -1;  // 9 digits always fit an int
  for (char c : stem) {
    if (c < '0' || c > '9') return -1;
  }
  return std::stoi(stem);
}

}  // namespace

SE3 ReadPoseFile(const std::filesystem::path& path) {
  const std::vector<double> values = ReadNumbers(path);
  if (values.size() != kPoseValues) {
    throw std::runtime_error(
        fmt::format("{}: expected 16 numbers (a 4x4 matrix T_cam_obj), found {}", path.string(),
                    values.size()));
  }
  const SE3 T = RigidTransformFromRowMajor(values.data(), path.string());
  if (T.translation().stableNorm() > kMaxPoseTranslation) {
    throw std::runtime_error(fmt::format(
        "{}: translation of {:g} m, beyond {:g} m (poses are in metres; a target that far is not "
        "tracked)",
        path.string(), T.translation().stableNorm(), kMaxPoseTranslation));
  }
  return T;
}

void WritePoseFile(const std::filesystem::path& path, const SE3& T) {
  WriteTextFile(path, FormatTransform(T));
}

std::string PoseFileName(int frame) { return fmt::format("{:06d}.txt", frame); }

PoseMap ReadPoseDirectory(const std::filesystem::path& directory) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) {
    throw std::runtime_error(
        fmt::format("{}: pose directory not found (expected a directory of 4x4 pose files)",
                    directory.string()));
  }
  PoseMap poses;
  std::map<int, std::filesystem::path> sources;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::filesystem::path& path = entry.path();
    if (path.extension() != ".txt") continue;
    const int frame = FrameIndexOfStem(path.stem().string());
    if (frame < 0) {
      throw std::runtime_error(
          fmt::format("{}: unexpected pose file name; expected the frame index, e.g. 000012.txt",
                      path.string()));
    }
    const auto [it, inserted] = sources.emplace(frame, path);
    if (!inserted) {
      throw std::runtime_error(
          fmt::format("{}: frame {} is given twice ({} and {})", directory.string(), frame,
                      it->second.filename().string(), path.filename().string()));
    }
    poses.emplace(frame, ReadPoseFile(path));
  }
  return poses;
}

void WritePoseDirectory(const std::filesystem::path& directory, const PoseMap& poses) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("{}: cannot create directory: {}", directory.string(), ec.message()));
  }
  for (const auto& [frame, T] : poses) {
    if (frame < 0) {
      throw std::runtime_error(
          fmt::format("{}: negative frame index {}", directory.string(), frame));
    }
    WritePoseFile(directory / PoseFileName(frame), T);
  }
}

}  // namespace ncslam::io
