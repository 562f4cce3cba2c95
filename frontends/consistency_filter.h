// The 3D consistency filter of the matches between two frames (docs/ARCHITECTURE.md 1.1: "matches
// are filtered by 3D-coordinate and normal consistency between frames; this is what resists
// symmetric structures"). A rigid motion preserves everything a pair of matches (a, b) can
// measure, so correct matches agree pairwise:
//
//   distance      | |p_a,i - p_b,i| - |p_a,j - p_b,j| |  <=  tol_d = distance_tolerance +
//                                                         distance_tolerance_per_metre * mean z
//   normals       | angle(n_a,i, n_b,i) - angle(n_a,j, n_b,j) |  <=  max_angle_change
//   normal to     | angle(n_a, u_ab) in i - the same in j |     <=  max_angle_change, for n_a and
//   connection      n_b, u_ab = (p_b - p_a) / |p_b - p_a|, when both frames' distance exceeds
//                   min_separation_factor * tol_d (the direction is noise below)
//
// Reflections preserve all of these, and a symmetric target invites matches to the mirror
// image of the right point. The handedness test tells them apart: the normalised triple product
//
//   h(a, b, c) = ((p_b - p_a) x (p_c - p_a)) . n_a / (|p_b - p_a| |p_c - p_a|)
//
// is preserved by rotations and changes sign under reflections; a set whose h differs between
// the frames by more than max_handedness_change is not rigid. Triples with a side shorter than
// min_separation_factor * tol_d are not tested (their h is noise).
//
// The kept set is the largest mutually consistent subset, approximated with bounded cost: the
// pairwise tests build a consistency graph (O(n^2) tests, bitset rows), and a degree-ordered
// greedy clique is grown from each of max_seeds seeds: candidates are taken in decreasing
// degree when adjacent to every member, and, with the handedness test, when h(a, b, c) agrees
// for every pair (a, b) of the first num_anchors members (with a's and with b's normal). Seeds
// are the highest-degree matches outside the neighbourhoods of earlier seeds, then the other
// highest-degree ones: a large mirrored group, whose members all have high degree, gets one
// seed rather than all of them. The largest clique wins (ties: the earlier seed). Cost for 500
// candidates: ~125k pair tests and max_seeds linear passes (measured on the 2-core machine:
// 0.9 ms for 250 candidates, 1.7 ms for 360).
#pragma once

#include <vector>

#include "ncslam/factors/point_match.h"

namespace ncslam {

struct ConsistencyFilterConfig {
  double distance_tolerance = 0.005;           // metres, at zero range
  double distance_tolerance_per_metre = 0.01;  // added per metre of the pair's mean depth
  bool use_normals = true;                     // false: distances only (and no handedness test)
  double max_angle_change = 0.8;       // radians (~46 deg), normal angles between the frames
  double min_separation_factor = 5.0;  // times tol_d: closer pairs skip the connection tests
  bool check_handedness = true;        // reject mirrored configurations (needs normals)
  double max_handedness_change = 0.5;  // of h, which lies in [-1, 1]
  int num_anchors = 4;                 // first clique members that new members are tested with
  int max_seeds = 10;                  // cliques grown (bounds the cost)
};

struct ConsistencyFilterResult {
  std::vector<int> kept;  // indices into the candidate matches, ascending
  int graph_edges = 0;    // consistent pairs in the graph
  int seeds_tried = 0;
};

// Throws std::invalid_argument for a bad config. Matches need unit normals when use_normals.
ConsistencyFilterResult FilterConsistentMatches(const std::vector<PointMatch>& matches,
                                                const ConsistencyFilterConfig& config);

// The pairwise test alone (exposed for tests and diagnostics).
bool PairConsistent(const PointMatch& a, const PointMatch& b,
                    const ConsistencyFilterConfig& config);

// The handedness h(a, b, c) of a triple in frame i (first) and j (second); 0 where undefined
// (coincident points).
std::pair<double, double> Handedness(const PointMatch& a, const PointMatch& b, const PointMatch& c);

}  // namespace ncslam
