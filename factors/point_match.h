// The measurement of the match factors (MatchSetFactor, and the point-to-point, normal-angle and
// point-to-plane factors it stands for): one 3D point with its unit normal seen in frame i and
// the same surface point seen in frame j, each in its own camera frame (metres). Frontends
// produce them (feature matches lifted to 3D, dense associations); factors consume them.
#pragma once

#include <Eigen/Core>

namespace ncslam {

struct PointMatch {
  Eigen::Vector3d p_i;  // point in camera i
  Eigen::Vector3d n_i;  // unit normal in camera i
  Eigen::Vector3d p_j;  // point in camera j
  Eigen::Vector3d n_j;  // unit normal in camera j
};

// A match as a factor holds it: single precision, 48 bytes instead of 96. A long run keeps the
// edges of every pool keyframe (tens of thousands of matches), and float's 7 digits are a
// micrometre at 10 m, far below what a depth sensor resolves; all arithmetic stays double.
struct PackedPointMatch {
  Eigen::Vector3f p_i, n_i, p_j, n_j;

  static PackedPointMatch Pack(const PointMatch& m) {
    return {m.p_i.cast<float>(), m.n_i.cast<float>(), m.p_j.cast<float>(), m.n_j.cast<float>()};
  }
  PointMatch Unpack() const {
    return {p_i.cast<double>(), n_i.cast<double>(), p_j.cast<double>(), n_j.cast<double>()};
  }
};

}  // namespace ncslam
