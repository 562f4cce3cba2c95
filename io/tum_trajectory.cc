#include "ncslam/io/tum_trajectory.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

constexpr double kQuaternionNormTolerance = 1e-3;
constexpr double kFrameTimeTolerance = 0.01;  // fraction of a frame period

}  // namespace

void WriteTumTrajectory(const std::filesystem::path& path, const PoseMap& T_cam_obj, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::runtime_error(
        fmt::format("{}: cannot write a trajectory with fps = {}", path.string(), fps));
  }
  std::string text = "# timestamp tx ty tz qx qy qz qw (camera in the target frame, T_obj_cam)\n";
  for (const auto& [frame, T] : T_cam_obj) {
    const SE3 T_obj_cam = T.Inverse();
    const Eigen::Vector3d& t = T_obj_cam.translation();
    const Eigen::Vector4d q = T_obj_cam.Xyzw();
    text += fmt::format("{} {} {} {} {} {} {} {}\n", FormatExact(frame / fps), FormatExact(t.x()),
                        FormatExact(t.y()), FormatExact(t.z()), FormatExact(q[0]),
                        FormatExact(q[1]), FormatExact(q[2]), FormatExact(q[3]));
  }
  WriteTextFile(path, text);
}

std::vector<TumPose> ReadTumTrajectory(const std::filesystem::path& path) {
  std::vector<TumPose> trajectory;
  for (const TokenLine& tokens : TokenLines(ReadTextFile(path))) {
    const int line_number = tokens.line_number;
    std::vector<double> values;
    for (const std::string& token : tokens.tokens) {
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size() || !std::isfinite(value)) {
        throw std::runtime_error(fmt::format("{}: line {}: '{}' is not a finite number",
                                             path.string(), line_number, token));
      }
      values.push_back(value);
    }
    if (values.size() != 8) {
      throw std::runtime_error(
          fmt::format("{}: line {}: expected 8 numbers (timestamp tx ty tz qx qy qz qw), found {}",
                      path.string(), line_number, values.size()));
    }
    const Eigen::Vector4d q_xyzw(values[4], values[5], values[6], values[7]);
    if (std::abs(q_xyzw.norm() - 1.0) > kQuaternionNormTolerance) {
      throw std::runtime_error(fmt::format("{}: line {}: quaternion norm {} is not 1",
                                           path.string(), line_number, q_xyzw.norm()));
    }
    if (!trajectory.empty() && values[0] < trajectory.back().timestamp) {
      throw std::runtime_error(
          fmt::format("{}: line {}: timestamps decrease", path.string(), line_number));
    }
    TumPose pose;
    pose.timestamp = values[0];
    pose.T_obj_cam = SE3::FromXyzw(q_xyzw, Eigen::Vector3d(values[1], values[2], values[3]));
    trajectory.push_back(pose);
  }
  return trajectory;
}

PoseMap TumToPoseMap(const std::vector<TumPose>& trajectory, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::runtime_error(fmt::format("TUM trajectory: fps must be positive, got {}", fps));
  }
  PoseMap T_cam_obj;
  for (const TumPose& pose : trajectory) {
    const double frame_time = pose.timestamp * fps;
    const double frame = std::round(frame_time);
    if (std::abs(frame_time - frame) > kFrameTimeTolerance || frame < 0.0 || frame > 1e9) {
      throw std::runtime_error(fmt::format(
          "TUM trajectory: timestamp {} is not a frame time at {} fps", pose.timestamp, fps));
    }
    if (!T_cam_obj.emplace(static_cast<int>(frame), pose.T_obj_cam.Inverse()).second) {
      throw std::runtime_error(
          fmt::format("TUM trajectory: two poses at frame {}", static_cast<int>(frame)));
    }
  }
  return T_cam_obj;
}

}  // namespace ncslam::io
