#include "ncslam/io/run_states.h"

#include <cctype>
#include <charconv>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

// One line of the per-frame list, "  - {frame: 12, state: lost, ...}": its frame number (the
// text, "-?[0-9]+") and state ("[a-z_]+"); false for any other line. Scanned by hand: std::regex
// recurses once per character and overflows the stack on a long line.
bool ParseEntry(const std::string& line, std::string* frame, std::string* state) {
  size_t i = 0;
  const auto skip_space = [&] {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
  };
  const auto expect = [&](const char* text) {
    const size_t n = std::strlen(text);
    if (line.compare(i, n, text) != 0) return false;
    i += n;
    return true;
  };
  const auto span = [&](size_t begin, bool (*in)(char)) {
    while (i < line.size() && in(line[i])) ++i;
    return i > begin;
  };
  skip_space();
  if (!expect("-")) return false;
  skip_space();
  if (!expect("{frame:")) return false;
  skip_space();
  const size_t frame_begin = i;
  if (i < line.size() && line[i] == '-') ++i;
  if (!span(i, [](char c) { return c >= '0' && c <= '9'; })) return false;
  *frame = line.substr(frame_begin, i - frame_begin);
  if (!expect(",")) return false;
  skip_space();
  if (!expect("state:")) return false;
  skip_space();
  const size_t state_begin = i;
  if (!span(i, [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; })) return false;
  *state = line.substr(state_begin, i - state_begin);
  return true;
}

}  // namespace

std::map<int, std::string> ReadRunFrameStates(const std::filesystem::path& run_yaml) {
  std::map<int, std::string> states;
  std::error_code ec;
  if (!std::filesystem::exists(run_yaml, ec)) return states;
  // The list is one flow mapping per line ("  - {frame: 12, state: lost, ...}"), so a line
  // match reads it without a YAML parser in this library.
  std::istringstream lines(ReadTextFile(run_yaml));
  int line_number = 0;
  std::string digits, state;
  for (std::string line; std::getline(lines, line);) {
    ++line_number;
    if (!ParseEntry(line, &digits, &state)) continue;
    int frame = 0;
    const char* end = digits.data() + digits.size();
    const auto [last, error] = std::from_chars(digits.data(), end, frame);
    if (error != std::errc() || last != end) {
      throw std::runtime_error(run_yaml.string() + ": line " + std::to_string(line_number) +
                               ": frame " + digits + " is not a frame index");
    }
    states[frame] = state;
  }
  return states;
}

}  // namespace ncslam::io
