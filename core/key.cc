#include "ncslam/core/key.h"

#include <cctype>

namespace ncslam {

std::string KeyString(Key key) {
  const char type = KeyType(key);
  if (std::isprint(static_cast<unsigned char>(type)) && type != ' ') {
    return std::string(1, type) + std::to_string(KeyIndex(key));
  }
  return "#" + std::to_string(key);
}

}  // namespace ncslam
