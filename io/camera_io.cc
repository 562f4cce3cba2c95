#include "ncslam/io/camera_io.h"

#include <fmt/format.h>

#include <stdexcept>
#include <vector>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {

Eigen::Matrix3d ReadCameraIntrinsics(const std::filesystem::path& path) {
  const std::vector<double> values = ReadNumbers(path);
  if (values.size() != 9) {
    throw std::runtime_error(
        fmt::format("{}: expected 9 numbers (the 3x3 intrinsics matrix K), found {}", path.string(),
                    values.size()));
  }
  const Eigen::Matrix3d K =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values.data());
  if (K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    throw std::runtime_error(fmt::format("{}: last row of K must be 0 0 1, found {} {} {}",
                                         path.string(), K(2, 0), K(2, 1), K(2, 2)));
  }
  if (K(1, 0) != 0.0) {
    throw std::runtime_error(
        fmt::format("{}: K(1,0) must be 0 (upper-triangular K), found {}", path.string(), K(1, 0)));
  }
  // Focal lengths in pixels: below 1 the field of view would be nearly 180 degrees (fx = 1e-9
  // is a units error), above 1e6 a pinhole camera of any real sensor is not.
  const auto focal_ok = [](double f) { return f >= 1.0 && f <= 1e6; };
  if (!focal_ok(K(0, 0)) || !focal_ok(K(1, 1))) {
    throw std::runtime_error(
        fmt::format("{}: focal lengths must be in [1, 1e6] pixels, found fx={} fy={}",
                    path.string(), K(0, 0), K(1, 1)));
  }
  return K;
}

void WriteCameraIntrinsics(const std::filesystem::path& path, const Eigen::Matrix3d& K) {
  std::string text;
  for (int r = 0; r < 3; ++r) {
    text +=
        fmt::format("{} {} {}\n", FormatExact(K(r, 0)), FormatExact(K(r, 1)), FormatExact(K(r, 2)));
  }
  WriteTextFile(path, text);
}

}  // namespace ncslam::io
