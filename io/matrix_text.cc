#include "ncslam/io/matrix_text.h"

#include "ncslam/io/atomic_file.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ncslam::io {

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::runtime_error(fmt::format("{}: file not found", path.string()));
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(fmt::format("{}: is a directory, expected a file", path.string()));
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw std::runtime_error(fmt::format("{}: cannot be read", path.string()));
  }
  return text.str();
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);
}

std::vector<TokenLine> TokenLines(const std::string& text) {
  std::vector<TokenLine> out;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    const size_t comment = line.find('#');
    if (comment != std::string::npos) line.resize(comment);
    std::istringstream stream(line);
    TokenLine tokens{line_number, {}};
    for (std::string token; stream >> token;) tokens.tokens.push_back(token);
    if (!tokens.tokens.empty()) out.push_back(std::move(tokens));
  }
  return out;
}

std::vector<double> ReadNumbers(const std::filesystem::path& path) {
  std::vector<double> values;
  for (const TokenLine& line : TokenLines(ReadTextFile(path))) {
    for (const std::string& token : line.tokens) {
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size()) {
        throw std::runtime_error(fmt::format("{}: line {}: '{}' is not a number", path.string(),
                                             line.line_number, token));
      }
      if (!std::isfinite(value)) {  // also catches overflow (strtod returns inf)
        throw std::runtime_error(fmt::format("{}: line {}: non-finite value '{}' (NaN or inf)",
                                             path.string(), line.line_number, token));
      }
      values.push_back(value);
    }
  }
  return values;
}

SE3 RigidTransformFromRowMajor(const double* values, const std::string& what) {
  const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values);
  try {
    return SE3::FromMatrix(T, kRigidTolerance);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: not a rigid transform: {}", what, e.what()));
  }
}

std::string FormatExact(double value) {
  return fmt::format("{}", value == 0.0 ? 0.0 : value);  // no "-0"
}

std::string FormatTransform(const SE3& T) {
  const Eigen::Matrix4d M = T.Matrix();
  std::string text;
  for (int r = 0; r < 4; ++r) {
    text += fmt::format("{} {} {} {}\n", FormatExact(M(r, 0)), FormatExact(M(r, 1)),
                        FormatExact(M(r, 2)), FormatExact(M(r, 3)));
  }
  return text;
}

}  // namespace ncslam::io
