// Stable variable keys. A key is a 64-bit integer made of a type letter (top 8 bits) and an
// index (low 56 bits), like GTSAM's Symbol: MakeKey('x', 12) is the pose of frame 12, and later
// variable kinds (SDF bricks, the TRF transform) take other letters, so keys of different kinds
// never collide and stay valid however the graph changes.
#pragma once

#include <cstdint>
#include <string>

namespace ncslam {

using Key = std::uint64_t;

// Conventional type letters.
inline constexpr char kPoseKey = 'x';      // T_cam_obj of a frame, indexed by frame number
inline constexpr char kTrfKey = 't';       // T_srf_trf
inline constexpr char kBrickKey = 'b';     // a block of an implicit field
inline constexpr char kSdfKey = 's';       // the signed distance at one vertex of the field grid
inline constexpr char kColourKey = 'c';    // the appearance at one vertex of the field grid
inline constexpr char kExposureKey = 'e';  // gain and bias of a keyframe's image, by frame

inline constexpr std::uint64_t kKeyIndexMask = (std::uint64_t{1} << 56) - 1;

constexpr Key MakeKey(char type, std::uint64_t index) {
  return (static_cast<std::uint64_t>(static_cast<unsigned char>(type)) << 56) |
         (index & kKeyIndexMask);
}
constexpr char KeyType(Key key) { return static_cast<char>(key >> 56); }
constexpr std::uint64_t KeyIndex(Key key) { return key & kKeyIndexMask; }
constexpr Key PoseKey(std::uint64_t frame) { return MakeKey(kPoseKey, frame); }
// A vertex (i, j, k) of the reconstruction's grid (recon/, factors/field_cell.h) under a type
// letter: 18 bits per axis, signed, so |i|, |j|, |k| < 131072 vertices (2.6 km at 2 cm).
inline constexpr int kVoxelAxisBits = 18;
inline constexpr int kVoxelAxisLimit = 1 << (kVoxelAxisBits - 1);  // |index| < this
constexpr bool VoxelIndexInRange(int i, int j, int k) {
  return i > -kVoxelAxisLimit && i < kVoxelAxisLimit && j > -kVoxelAxisLimit &&
         j < kVoxelAxisLimit && k > -kVoxelAxisLimit && k < kVoxelAxisLimit;
}
// Throws std::out_of_range when an index is outside the range above.
Key VoxelKey(char type, int i, int j, int k);
// The (i, j, k) of a VoxelKey.
void VoxelKeyIndex(Key key, int* i, int* j, int* k);
// The one T_srf_trf of the keyframe graph (docs/ARCHITECTURE.md section 3).
inline constexpr Key kTrfFrameKey = MakeKey(kTrfKey, 0);

// "x12" for MakeKey('x', 12); keys without a printable letter print as "#<number>".
std::string KeyString(Key key);

}  // namespace ncslam
