// PNG outputs of a run (plots, overlays), written whole or not at all (io/atomic_file.h).
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

namespace ncslam {

// Writes `image` as PNG to `path` through a temporary renamed over it. Throws
// std::runtime_error naming the file and `what` (e.g. "the plot") when it cannot be written.
void WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image,
                        const std::string& what);

}  // namespace ncslam
