#include "ncslam/frontends/consistency_filter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace ncslam {
namespace {

double DistanceTolerance(const PointMatch& a, const PointMatch& b,
                         const ConsistencyFilterConfig& config) {
  const double mean_z = 0.25 * (std::abs(a.p_i.z()) + std::abs(b.p_i.z()) + std::abs(a.p_j.z()) +
                                std::abs(b.p_j.z()));
  return config.distance_tolerance + config.distance_tolerance_per_metre * mean_z;
}

// |acos(c_i) - acos(c_j)| <= max_angle, without acos: cos(alpha_i - alpha_j) >= cos(max_angle)
// (both angles lie in [0, pi]).
bool AngleKept(double c_i, double c_j, double cos_max) {
  c_i = std::clamp(c_i, -1.0, 1.0);
  c_j = std::clamp(c_j, -1.0, 1.0);
  return c_i * c_j + std::sqrt((1.0 - c_i * c_i) * (1.0 - c_j * c_j)) >= cos_max;
}

double TripleProduct(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                     const Eigen::Vector3d& p_c, const Eigen::Vector3d& n_a) {
  const Eigen::Vector3d ab = p_b - p_a, ac = p_c - p_a;
  const double scale = ab.norm() * ac.norm();
  return scale > 0.0 ? ab.cross(ac).dot(n_a) / scale : 0.0;
}

// h(a, b, c) with a's normal agrees between the frames; triples with a side shorter than the
// separation limit are not tested (their h is noise).
bool HandednessAgrees(const PointMatch& a, const PointMatch& b, const PointMatch& c,
                      const ConsistencyFilterConfig& config) {
  const double min_ab = config.min_separation_factor * DistanceTolerance(a, b, config);
  const double min_ac = config.min_separation_factor * DistanceTolerance(a, c, config);
  if ((a.p_i - b.p_i).norm() < min_ab || (a.p_i - c.p_i).norm() < min_ac) return true;
  const double h_i = TripleProduct(a.p_i, b.p_i, c.p_i, a.n_i);
  const double h_j = TripleProduct(a.p_j, b.p_j, c.p_j, a.n_j);
  return std::abs(h_i - h_j) <= config.max_handedness_change;
}

void CheckConfig(const ConsistencyFilterConfig& config) {
  if (!(config.distance_tolerance > 0.0) || !(config.distance_tolerance_per_metre >= 0.0) ||
      !(config.max_angle_change > 0.0) || !(config.min_separation_factor >= 0.0) ||
      !(config.max_handedness_change > 0.0) || config.num_anchors < 2 || config.max_seeds < 1) {
    throw std::invalid_argument(
        "FilterConsistentMatches: need distance_tolerance > 0, distance_tolerance_per_metre >= "
        "0, max_angle_change > 0, min_separation_factor >= 0, max_handedness_change > 0, "
        "num_anchors >= 2, max_seeds >= 1");
  }
}

}  // namespace

bool PairConsistent(const PointMatch& a, const PointMatch& b,
                    const ConsistencyFilterConfig& config) {
  const Eigen::Vector3d ab_i = b.p_i - a.p_i, ab_j = b.p_j - a.p_j;
  const double d_i = ab_i.norm(), d_j = ab_j.norm();
  const double tolerance = DistanceTolerance(a, b, config);
  if (std::abs(d_i - d_j) > tolerance) return false;
  if (!config.use_normals) return true;
  const double cos_max = std::cos(config.max_angle_change);
  if (!AngleKept(a.n_i.dot(b.n_i), a.n_j.dot(b.n_j), cos_max)) return false;
  const double min_separation = config.min_separation_factor * tolerance;
  if (d_i <= min_separation || d_j <= min_separation) return true;
  const Eigen::Vector3d u_i = ab_i / d_i, u_j = ab_j / d_j;
  return AngleKept(a.n_i.dot(u_i), a.n_j.dot(u_j), cos_max) &&
         AngleKept(b.n_i.dot(u_i), b.n_j.dot(u_j), cos_max);
}

std::pair<double, double> Handedness(const PointMatch& a, const PointMatch& b,
                                     const PointMatch& c) {
  return {TripleProduct(a.p_i, b.p_i, c.p_i, a.n_i), TripleProduct(a.p_j, b.p_j, c.p_j, a.n_j)};
}

ConsistencyFilterResult FilterConsistentMatches(const std::vector<PointMatch>& matches,
                                                const ConsistencyFilterConfig& config) {
  CheckConfig(config);
  ConsistencyFilterResult result;
  const int n = static_cast<int>(matches.size());
  if (n == 0) return result;

  // Consistency graph as bitset rows.
  const int words = (n + 63) / 64;
  std::vector<std::uint64_t> adjacency(static_cast<size_t>(n) * words, 0);
  auto row = [&](int a) { return &adjacency[static_cast<size_t>(a) * words]; };
  auto set_bit = [](std::uint64_t* bits, int k) { bits[k >> 6] |= std::uint64_t{1} << (k & 63); };
  auto test_bit = [](const std::uint64_t* bits, int k) {
    return (bits[k >> 6] >> (k & 63)) & std::uint64_t{1};
  };
  std::vector<int> degree(n, 0);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!PairConsistent(matches[a], matches[b], config)) continue;
      set_bit(row(a), b);
      set_bit(row(b), a);
      ++degree[a];
      ++degree[b];
      ++result.graph_edges;
    }
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return degree[a] > degree[b]; });

  // Greedy cliques from the highest-degree seeds.
  const bool handedness = config.use_normals && config.check_handedness;
  std::vector<std::uint64_t> candidates(words);
  // Seeds: in decreasing degree, first those outside every earlier seed's neighbourhood (a
  // large group of mutually consistent matches, such as mirrored ones, then takes one seed and
  // not all of them), then the rest.
  std::vector<int> seeds;
  std::vector<std::uint64_t> covered(words, 0);
  for (const int v : order) {
    if (static_cast<int>(seeds.size()) == config.max_seeds) break;
    if (test_bit(covered.data(), v)) continue;
    seeds.push_back(v);
    for (int w = 0; w < words; ++w) covered[w] |= row(v)[w];
  }
  for (const int v : order) {
    if (static_cast<int>(seeds.size()) == config.max_seeds) break;
    if (std::find(seeds.begin(), seeds.end(), v) == seeds.end()) seeds.push_back(v);
  }
  std::vector<int> best;
  for (const int seed : seeds) {
    if (degree[seed] + 1 <= static_cast<int>(best.size())) continue;  // cannot beat the best
    ++result.seeds_tried;
    std::vector<int> clique = {seed};
    std::copy(row(seed), row(seed) + words, candidates.begin());
    for (const int v : order) {
      if (!test_bit(candidates.data(), v)) continue;
      if (handedness) {
        const int anchors = std::min(static_cast<int>(clique.size()), config.num_anchors);
        bool agrees = true;
        for (int x = 0; x < anchors && agrees; ++x) {
          for (int y = x + 1; y < anchors && agrees; ++y) {
            const PointMatch& a = matches[clique[x]];
            const PointMatch& b = matches[clique[y]];
            agrees = HandednessAgrees(a, b, matches[v], config) &&
                     HandednessAgrees(b, a, matches[v], config);
          }
        }
        if (!agrees) continue;
      }
      clique.push_back(v);
      const std::uint64_t* v_row = row(v);
      for (int w = 0; w < words; ++w) candidates[w] &= v_row[w];
    }
    if (clique.size() > best.size()) best = std::move(clique);
  }
  std::sort(best.begin(), best.end());
  result.kept = std::move(best);
  return result;
}

}  // namespace ncslam
