#include "ncslam/io/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace ncslam::io {

std::filesystem::path TemporaryPathFor(const std::filesystem::path& path) {
  const std::string name = fmt::format(".{}.partial-{}{}", path.stem().string(),
                                       static_cast<long>(getpid()), path.extension().string());
  return path.parent_path() / name;
}

void CommitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error(
        fmt::format("{}: cannot be written ({})", path.string(), ec.message()));
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path temporary = TemporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << bytes;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
      throw std::runtime_error(fmt::format("{}: cannot be written", path.string()));
    }
  }
  CommitTemporary(temporary, path);
}

}  // namespace ncslam::io
