#include "ncslam/pipeline/axes_overlay.h"

#include "ncslam/pipeline/png_file.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace ncslam {
namespace {

// Pixel of a camera-frame point, or false behind the camera.
bool Project(const Eigen::Matrix3d& K, const Eigen::Vector3d& p_cam, cv::Point* pixel) {
  if (!(p_cam.z() > 1e-6)) return false;
  const Eigen::Vector3d uvw = K * p_cam;
  *pixel = cv::Point(static_cast<int>(std::lround(uvw.x() / uvw.z())),
                     static_cast<int>(std::lround(uvw.y() / uvw.z())));
  return true;
}

}  // namespace

void WriteAxesOverlay(const std::filesystem::path& path, const RgbdFrame& frame,
                      const SE3& T_cam_obj, const std::string& label, double axis_length) {
  cv::Mat image = frame.rgb.clone();
  const double length = axis_length > 0.0 ? axis_length : 0.1 * T_cam_obj.translation().norm();
  cv::Point origin;
  if (Project(frame.K, T_cam_obj.translation(), &origin)) {
    const cv::Scalar colours[3] = {{40, 40, 230}, {40, 200, 40}, {230, 120, 40}};  // BGR
    for (int axis = 0; axis < 3; ++axis) {
      cv::Point tip;
      if (!Project(frame.K, T_cam_obj * (length * Eigen::Vector3d::Unit(axis)), &tip)) continue;
      cv::arrowedLine(image, origin, tip, colours[axis], 2, cv::LINE_AA, 0, 0.08);
    }
  }
  cv::putText(image, label, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1,
              cv::LINE_AA);
  WritePngAtomically(path, image, "the overlay");
}

}  // namespace ncslam
