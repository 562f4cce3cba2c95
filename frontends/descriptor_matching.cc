#include "ncslam/frontends/descriptor_matching.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/features2d.hpp>
#include <stdexcept>

namespace ncslam {
namespace {

// Binary descriptors packed into zero-padded 64-bit words, one row per descriptor.
struct PackedBits {
  int rows = 0;
  int words = 0;
  std::vector<std::uint64_t> bits;
  const std::uint64_t* row(int r) const { return &bits[static_cast<size_t>(r) * words]; }
};

PackedBits Pack(const cv::Mat& descriptors) {
  PackedBits packed;
  packed.rows = descriptors.rows;
  packed.words = (descriptors.cols + 7) / 8;
  packed.bits.assign(static_cast<size_t>(packed.rows) * packed.words, 0);
  for (int r = 0; r < packed.rows; ++r) {
    std::memcpy(&packed.bits[static_cast<size_t>(r) * packed.words], descriptors.ptr<uchar>(r),
                descriptors.cols);
  }
  return packed;
}

// For every i, its best and second-best Hamming distance in j (and the best j); for every j,
// its best i. Ties keep the lowest index. One pass over all pairs.
struct HammingNeighbours {
  std::vector<int> best_j, best_d, second_d, best_i_of_j;
};

inline __attribute__((always_inline)) void FindHammingNeighbours(const PackedBits& a,
                                                                 const PackedBits& b,
                                                                 HammingNeighbours& n) {
  std::vector<int>& best_j = n.best_j;
  std::vector<int>& best_d = n.best_d;
  std::vector<int>& second_d = n.second_d;
  std::vector<int>& best_i_of_j = n.best_i_of_j;
  constexpr int kNone = std::numeric_limits<int>::max();
  best_j.assign(a.rows, -1);
  best_d.assign(a.rows, kNone);
  second_d.assign(a.rows, kNone);
  best_i_of_j.assign(b.rows, -1);
  std::vector<int> best_d_of_j(b.rows, kNone);
  for (int i = 0; i < a.rows; ++i) {
    const std::uint64_t* x = a.row(i);
    for (int j = 0; j < b.rows; ++j) {
      const std::uint64_t* y = b.row(j);
      int d = 0;
      for (int w = 0; w < a.words; ++w) d += __builtin_popcountll(x[w] ^ y[w]);
      if (d < best_d[i]) {
        second_d[i] = best_d[i];
        best_d[i] = d;
        best_j[i] = j;
      } else if (d < second_d[i]) {
        second_d[i] = d;
      }
      if (d < best_d_of_j[j]) {
        best_d_of_j[j] = d;
        best_i_of_j[j] = i;
      }
    }
  }
}

// The same compiled with the POPCNT instruction (x86-64 CPUs since 2008) and without.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("popcnt"))) void FindHammingNeighboursPopcnt(const PackedBits& a,
                                                                   const PackedBits& b,
                                                                   HammingNeighbours& n) {
  FindHammingNeighbours(a, b, n);
}
#endif

HammingNeighbours FindHammingNeighboursDispatch(const PackedBits& a, const PackedBits& b) {
  HammingNeighbours n;
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("popcnt")) {
    FindHammingNeighboursPopcnt(a, b, n);
    return n;
  }
#endif
  FindHammingNeighbours(a, b, n);
  return n;
}

// Float descriptors (SIFT): cv::BFMatcher with the L2 norm.
void FloatMatches(const cv::Mat& descriptors_i, const cv::Mat& descriptors_j,
                  const MatchConfig& config, std::vector<DescriptorMatch>& out) {
  cv::BFMatcher matcher(cv::NORM_L2, /*crossCheck=*/false);
  std::vector<std::vector<cv::DMatch>> knn_ij;
  matcher.knnMatch(descriptors_i, descriptors_j, knn_ij, 2);
  std::vector<int> best_i_of_j;
  if (config.mutual_check) {
    std::vector<cv::DMatch> ji;
    matcher.match(descriptors_j, descriptors_i, ji);
    best_i_of_j.assign(descriptors_j.rows, -1);
    for (const cv::DMatch& m : ji) best_i_of_j[m.queryIdx] = m.trainIdx;
  }
  for (const std::vector<cv::DMatch>& candidates : knn_ij) {
    if (candidates.empty()) continue;
    const cv::DMatch& best = candidates[0];
    if (candidates.size() > 1 && !(best.distance < config.ratio * candidates[1].distance)) continue;
    if (config.mutual_check && best_i_of_j[best.trainIdx] != best.queryIdx) continue;
    out.push_back({best.queryIdx, best.trainIdx, best.distance});
  }
}

}  // namespace

std::vector<DescriptorMatch> MatchDescriptors(const cv::Mat& descriptors_i,
                                              const cv::Mat& descriptors_j,
                                              const MatchConfig& config) {
  if (!(config.ratio > 0.0 && config.ratio <= 1.0) || config.max_matches < 1) {
    throw std::invalid_argument("MatchDescriptors: ratio must be in (0, 1], max_matches >= 1");
  }
  std::vector<DescriptorMatch> out;
  if (descriptors_i.empty() || descriptors_j.empty()) return out;
  if (descriptors_i.type() != descriptors_j.type() || descriptors_i.cols != descriptors_j.cols) {
    throw std::invalid_argument(
        "MatchDescriptors: descriptors of frames i and j differ in type or width (different "
        "detectors?)");
  }
  if (descriptors_i.type() == CV_8UC1) {
    // Binary (ORB, AKAZE): Hamming distances in one pass, faster than cv::BFMatcher's two.
    const HammingNeighbours n =
        FindHammingNeighboursDispatch(Pack(descriptors_i), Pack(descriptors_j));
    for (int i = 0; i < descriptors_i.rows; ++i) {
      const bool has_second = n.second_d[i] != std::numeric_limits<int>::max();
      if (has_second && !(n.best_d[i] < config.ratio * n.second_d[i])) continue;
      if (config.mutual_check && n.best_i_of_j[n.best_j[i]] != i) continue;
      out.push_back({i, n.best_j[i], static_cast<float>(n.best_d[i])});
    }
  } else if (descriptors_i.type() == CV_32FC1) {
    FloatMatches(descriptors_i, descriptors_j, config, out);
  } else {
    throw std::invalid_argument("MatchDescriptors: descriptors must be CV_8UC1 or CV_32FC1");
  }
  std::stable_sort(out.begin(), out.end(), [](const DescriptorMatch& a, const DescriptorMatch& b) {
    return a.distance < b.distance;
  });
  if (static_cast<int>(out.size()) > config.max_matches) out.resize(config.max_matches);
  return out;
}

std::vector<PointMatch> ToPointMatches(const FrameFeatures& features_i,
                                       const FrameFeatures& features_j,
                                       const std::vector<DescriptorMatch>& matches) {
  std::vector<PointMatch> out;
  out.reserve(matches.size());
  for (const DescriptorMatch& m : matches) {
    if (m.i < 0 || m.i >= features_i.size() || m.j < 0 || m.j >= features_j.size()) {
      throw std::invalid_argument("ToPointMatches: match index out of range");
    }
    out.push_back({features_i.p_cam[m.i], features_i.n_cam[m.i], features_j.p_cam[m.j],
                   features_j.n_cam[m.j]});
  }
  return out;
}

}  // namespace ncslam
