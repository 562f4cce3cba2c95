#include "ncslam/core/key.h"

#include <cctype>
#include <stdexcept>

namespace ncslam {

std::string KeyString(Key key) {
  const char type = KeyType(key);
  if (std::isprint(static_cast<unsigned char>(type)) && type != ' ') {
    return std::string(1, type) + std::to_string(KeyIndex(key));
  }
  return "#" + std::to_string(key);
}

Key VoxelKey(char type, int i, int j, int k) {
  if (!VoxelIndexInRange(i, j, k)) {
    throw std::out_of_range("voxel index (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                            std::to_string(k) + ") is outside the key range +-" +
                            std::to_string(kVoxelAxisLimit - 1));
  }
  constexpr std::uint64_t mask = (std::uint64_t{1} << kVoxelAxisBits) - 1;
  const auto field = [&](int v) { return static_cast<std::uint64_t>(v + kVoxelAxisLimit) & mask; };
  return MakeKey(type,
                 field(i) | (field(j) << kVoxelAxisBits) | (field(k) << (2 * kVoxelAxisBits)));
}

void VoxelKeyIndex(Key key, int* i, int* j, int* k) {
  constexpr std::uint64_t mask = (std::uint64_t{1} << kVoxelAxisBits) - 1;
  const std::uint64_t index = KeyIndex(key);
  *i = static_cast<int>(index & mask) - kVoxelAxisLimit;
  *j = static_cast<int>((index >> kVoxelAxisBits) & mask) - kVoxelAxisLimit;
  *k = static_cast<int>((index >> (2 * kVoxelAxisBits)) & mask) - kVoxelAxisLimit;
}

}  // namespace ncslam
