#include "ncslam/io/symmetry_io.h"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

bool IsIdentity(const SE3& T) {
  constexpr double kTolerance = 1e-9;
  return (T.Matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() < kTolerance;
}

}  // namespace

std::vector<SE3> ReadSymmetries(const std::filesystem::path& path) {
  const std::vector<double> values = ReadNumbers(path);
  if (values.size() % 16 != 0) {
    throw std::runtime_error(fmt::format(
        "{}: expected a list of 4x4 matrices (a multiple of 16 numbers), found {} numbers",
        path.string(), values.size()));
  }
  std::vector<SE3> candidates = {SE3::Identity()};
  for (size_t i = 0; i < values.size() / 16; ++i) {
    const SE3 T_obj_objsym = RigidTransformFromRowMajor(
        values.data() + 16 * i, fmt::format("{}: matrix {}", path.string(), i + 1));
    if (!IsIdentity(T_obj_objsym)) candidates.push_back(T_obj_objsym);
  }
  return candidates;
}

std::vector<SE3> ReadSequenceSymmetries(const std::filesystem::path& sequence_dir) {
  const std::filesystem::path path = sequence_dir / kModelDir / kSymmetryFile;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {SE3::Identity()};
  return ReadSymmetries(path);
}

void WriteSymmetries(const std::filesystem::path& path, const std::vector<SE3>& T_obj_objsym) {
  std::string text =
      "# Symmetry candidates T_obj_objsym of the model, one 4x4 matrix each; identity implied.\n";
  for (const SE3& T : T_obj_objsym) text += FormatTransform(T) + "\n";
  WriteTextFile(path, text);
}

}  // namespace ncslam::io
