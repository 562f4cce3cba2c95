#include "ncslam/pipeline/pose_plot.h"

#include "ncslam/pipeline/png_file.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

constexpr int kWidth = 1000, kPanelHeight = 220, kLeft = 70, kRight = 20, kTop = 40;
const cv::Scalar kTruthColour(60, 60, 60), kEstimateColour(30, 110, 230), kGrid(225, 225, 225);

struct Panel {
  std::string label;
  double lo, hi;  // value range
  int top;        // pixel row of the panel's top
};

cv::Point ToPixel(const Panel& p, int frame, int first, int last, double value) {
  const double x = kLeft + (kWidth - kLeft - kRight) * (frame - first) /
                               std::max(1.0, static_cast<double>(last - first));
  const double y = p.top + kPanelHeight * (1.0 - (value - p.lo) / (p.hi - p.lo));
  return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))};
}

void DrawPanel(cv::Mat& image, const Panel& p, int first, int last) {
  cv::rectangle(image, {kLeft, p.top}, {kWidth - kRight, p.top + kPanelHeight}, kGrid, 1);
  for (int k = 0; k <= 4; ++k) {
    const double v = p.lo + (p.hi - p.lo) * k / 4.0;
    const cv::Point a = ToPixel(p, first, first, last, v);
    cv::line(image, {kLeft, a.y}, {kWidth - kRight, a.y}, kGrid, 1);
    cv::putText(image, cv::format(p.hi - p.lo < 10 ? "%.1f" : "%.0f", v), {5, a.y + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kTruthColour, 1, cv::LINE_AA);
  }
  cv::putText(image, p.label, {kLeft + 5, p.top + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kTruthColour,
              1, cv::LINE_AA);
}

// A polyline that breaks where an angle wraps around (a jump of more than half the range).
void DrawSeries(cv::Mat& image, const Panel& p, int first, int last,
                const std::vector<std::pair<int, double>>& series, const cv::Scalar& colour) {
  for (size_t k = 1; k < series.size(); ++k) {
    const auto& [f0, v0] = series[k - 1];
    const auto& [f1, v1] = series[k];
    if (std::abs(v1 - v0) > 0.5 * (p.hi - p.lo) || f1 - f0 > 1) {
      cv::circle(image, ToPixel(p, f1, first, last, v1), 1, colour, -1);
      continue;
    }
    cv::line(image, ToPixel(p, f0, first, last, v0), ToPixel(p, f1, first, last, v1), colour, 2,
             cv::LINE_AA);
  }
}

}  // namespace

Eigen::Vector3d EulerZyxDegrees(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return Eigen::Vector3d(yaw, pitch, roll) * 180.0 / M_PI;
}

void WriteEulerPlot(const std::filesystem::path& path, const std::map<int, SE3>& estimate,
                    const std::map<int, SE3>& truth, const std::string& title) {
  int first = std::numeric_limits<int>::max(), last = std::numeric_limits<int>::min();
  for (const auto* m : {&estimate, &truth}) {
    for (const auto& [f, T] : *m) {
      first = std::min(first, f);
      last = std::max(last, f);
    }
  }
  if (first > last) first = last = 0;
  std::vector<Panel> panels = {{"yaw (deg)", -180, 180, kTop},
                               {"pitch (deg)", -90, 90, kTop + kPanelHeight + 30},
                               {"roll (deg)", -180, 180, kTop + 2 * (kPanelHeight + 30)}};
  double max_error = 1.0;
  std::vector<std::pair<int, double>> error;
  for (const auto& [f, T] : estimate) {
    auto it = truth.find(f);
    if (it == truth.end()) continue;
    error.emplace_back(f,
                       RotationGeodesicDistance(T.rotation(), it->second.rotation()) * 180 / M_PI);
    max_error = std::max(max_error, error.back().second);
  }
  if (!truth.empty()) {
    panels.push_back(
        {"rotation error E_R (deg)", 0, std::ceil(max_error), kTop + 3 * (kPanelHeight + 30)});
  }
  const int height = panels.back().top + kPanelHeight + 40;
  cv::Mat image(height, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(image, title, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kTruthColour, 1,
              cv::LINE_AA);
  cv::putText(image, "estimate", {kWidth - 260, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kEstimateColour,
              1, cv::LINE_AA);
  if (!truth.empty()) {
    cv::putText(image, "ground truth", {kWidth - 160, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                kTruthColour, 1, cv::LINE_AA);
  }
  for (size_t k = 0; k < 3; ++k) {
    DrawPanel(image, panels[k], first, last);
    for (const auto* m : {&truth, &estimate}) {
      std::vector<std::pair<int, double>> series;
      for (const auto& [f, T] : *m) series.emplace_back(f, EulerZyxDegrees(T.rotation())[k]);
      DrawSeries(image, panels[k], first, last, series,
                 m == &truth ? kTruthColour : kEstimateColour);
    }
  }
  if (!truth.empty()) {
    DrawPanel(image, panels[3], first, last);
    DrawSeries(image, panels[3], first, last, error, kEstimateColour);
  }
  cv::putText(image, cv::format("frame %d .. %d", first, last), {kLeft, height - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, kTruthColour, 1, cv::LINE_AA);
  WritePngAtomically(path, image, "the plot");
}

}  // namespace ncslam
