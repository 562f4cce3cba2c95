#include "ncslam/io/run_states.h"

#include <regex>
#include <sstream>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {

std::map<int, std::string> ReadRunFrameStates(const std::filesystem::path& run_yaml) {
  std::map<int, std::string> states;
  std::error_code ec;
  if (!std::filesystem::exists(run_yaml, ec)) return states;
  // The list is one flow mapping per line ("  - {frame: 12, state: lost, ...}"), so a line
  // match reads it without a YAML parser in this library.
  static const std::regex entry(R"(^\s*-\s*\{frame:\s*(-?\d+),\s*state:\s*([a-z_]+))");
  std::istringstream lines(ReadTextFile(run_yaml));
  std::smatch m;
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_search(line, m, entry)) states[std::stoi(m[1].str())] = m[2].str();
  }
  return states;
}

}  // namespace ncslam::io
