#include "ncslam/pipeline/png_file.h"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <system_error>

#include "ncslam/io/atomic_file.h"

namespace ncslam {

void WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image,
                        const std::string& what) {
  const std::filesystem::path temporary = io::TemporaryPathFor(path);
  bool ok = false;
  std::string why;
  try {
    ok = cv::imwrite(temporary.string(), image);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error(path.string() + ": cannot write " + what + why);
  }
  io::CommitTemporary(temporary, path);
}

}  // namespace ncslam
