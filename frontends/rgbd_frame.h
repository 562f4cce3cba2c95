// One RGB-D frame as the tracker sees it: colour, metric depth, optional target mask and the
// intrinsics, all registered (pixel (u, v) of every image sees the same ray).
//
// Degraded frames: a frame whose depth has no valid pixel (the target out of range, a sensor
// dropout) is still a frame: it is returned with an all-zero depth, and the tracker decides what
// to do with it (CountValidDepth(frame.depth) == 0).
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace ncslam {

struct RgbdFrame {
  int index = -1;  // frame index in the sequence (from the file name: 000012.png is 12)
  cv::Mat rgb;     // CV_8UC3, BGR (as OpenCV reads it)
  cv::Mat depth;   // CV_32FC1, metres along the optical axis (z), 0 = no measurement
  cv::Mat mask;    // CV_8UC1, 255 = target, 0 = not; empty when the sequence has no masks
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // pinhole intrinsics, pixels

  int width() const { return rgb.cols; }
  int height() const { return rgb.rows; }
};

// Number of pixels with a valid (positive, finite) depth in a CV_32FC1 image.
int CountValidDepth(const cv::Mat& depth);

// The 3D point p_cam seen at pixel (u, v) (sub-pixel allowed) at depth z: z * K^-1 [u v 1]^T.
Eigen::Vector3d BackProject(const Eigen::Matrix3d& K, double u, double v, double z);

}  // namespace ncslam
