#include "ncslam/io/frame_files.h"

#include <stdexcept>
#include <string>
#include <system_error>

namespace ncslam::io {

void RemoveFrameFiles(const std::filesystem::path& dir) {
  RemoveFilesIf(dir, [](const std::filesystem::path& path) {
    const std::string stem = path.stem().string();
    const std::string ext = path.extension().string();
    return (ext == ".png" || ext == ".txt") && !stem.empty() &&
           stem.find_first_not_of("0123456789") == std::string::npos;
  });
}

void RemoveFilesIf(const std::filesystem::path& dir,
                   const std::function<bool(const std::filesystem::path&)>& matches) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  for (const std::filesystem::directory_entry& entry :
       std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || !matches(entry.path())) continue;
    std::error_code remove_ec;
    std::filesystem::remove(entry.path(), remove_ec);
    if (remove_ec) {
      throw std::runtime_error(entry.path().string() + ": cannot remove: " + remove_ec.message());
    }
  }
  if (ec) throw std::runtime_error(dir.string() + ": cannot list: " + ec.message());
}

}  // namespace ncslam::io
