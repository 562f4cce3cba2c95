#include "ncslam/frontends/sequence_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "ncslam/io/camera_io.h"
#include "ncslam/io/dataset_layout.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;

std::string DescribeType(const cv::Mat& image) {
  const char* depth = "unknown-depth";
  switch (image.depth()) {
    case CV_8U:
      depth = "8-bit";
      break;
    case CV_8S:
      depth = "8-bit signed";
      break;
    case CV_16U:
      depth = "16-bit";
      break;
    case CV_16S:
      depth = "16-bit signed";
      break;
    case CV_32S:
      depth = "32-bit integer";
      break;
    case CV_32F:
      depth = "32-bit float";
      break;
    case CV_64F:
      depth = "64-bit float";
      break;
  }
  return fmt::format("{} {}-channel", depth, image.channels());
}

// Larger than the frames of any sensor (8192 x 8192). The size in a PNG's header is allocated
// before the image data is decoded, so a header claiming 30000 x 30000 RGBA, in a file of 100
// bytes, would otherwise cost gigabytes (OpenCV's own limit is 2^30 pixels).
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;

// Throws naming the file when it does not start with the PNG signature (cv::imread picks its
// decoder from the content, and some of them, GDCM for a file with a DICOM preamble, abort the
// process on a malformed file; sequences store PNG frames), or when its header (IHDR) claims
// more than kMaxImagePixels. A PNG cut short of its header is left to the decoder.
void CheckPngHeader(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  const std::streamsize read = in.gcount();
  static const unsigned char kSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (read < 8 || std::memcmp(header, kSignature, 8) != 0) {
    throw std::runtime_error(
        fmt::format("{}: cannot decode the {} image (not a PNG file; sequences store PNG frames)",
                    path.string(), what));
  }
  if (read < 24 || std::memcmp(header + 12, "IHDR", 4) != 0) return;
  const auto big_endian = [&](int at) {
    return std::uint64_t{header[at]} << 24 | std::uint64_t{header[at + 1]} << 16 |
           std::uint64_t{header[at + 2]} << 8 | std::uint64_t{header[at + 3]};
  };
  const std::uint64_t width = big_endian(16), height = big_endian(20);
  if (width * height > kMaxImagePixels) {
    throw std::runtime_error(
        fmt::format("{}: {} image is {}x{}, larger than any frame (at most {} pixels)",
                    path.string(), what, width, height, kMaxImagePixels));
  }
}

// Reads an image as stored (no conversion). Throws naming the file when it is missing, does
// is not a PNG, does not decode, or is larger than kMaxImagePixels.
cv::Mat ReadImage(const fs::path& path, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::runtime_error(fmt::format("{}: {} image not found", path.string(), what));
  }
  CheckPngHeader(path, what);
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(
        fmt::format("{}: cannot decode the {} image ({})", path.string(), what, e.what()));
  }
  if (image.empty()) {
    throw std::runtime_error(fmt::format("{}: cannot decode the {} image (corrupt or not an image)",
                                         path.string(), what));
  }
  return image;
}

void CheckSize(const fs::path& path, const cv::Mat& image, const cv::Mat& rgb, const char* what) {
  if (image.size() != rgb.size()) {
    throw std::runtime_error(fmt::format("{}: {} image is {}x{}, but the colour image is {}x{}",
                                         path.string(), what, image.cols, image.rows, rgb.cols,
                                         rgb.rows));
  }
}

// The frame index of a file name NNNNNN.png (digits only), or -1.
int ParseFrameIndex(const fs::path& file) {
  if (file.extension() != ".png") return -1;
  const std::string stem = file.stem().string();
  if (stem.empty() || stem.size() > 9) return -1;
  if (!std::all_of(stem.begin(), stem.end(), [](char c) { return std::isdigit(c) != 0; })) {
    return -1;
  }
  return std::stoi(stem);
}

}  // namespace

SequenceReader::SequenceReader(const fs::path& directory, const SequenceReaderConfig& config)
    : directory_(directory), config_(config) {
  std::error_code ec;
  if (!fs::is_directory(directory_, ec)) {
    throw std::runtime_error(fmt::format("{}: sequence directory not found", directory_.string()));
  }
  const fs::path rgb_dir = directory_ / io::kRgbDir;
  if (!fs::is_directory(rgb_dir, ec)) {
    throw std::runtime_error(
        fmt::format("{}: colour image directory not found (a sequence needs rgb/, depth/, "
                    "cam_K.txt and meta.yaml, see docs/DATASET.md)",
                    rgb_dir.string()));
  }
  K_ = io::ReadCameraIntrinsics(directory_ / io::kCameraFile);
  const fs::path meta_file = directory_ / io::kMetaFile;
  if (fs::exists(meta_file, ec)) {
    meta_ = io::ReadSequenceMeta(meta_file);
  } else {
    // BundleSDF's own layout has no meta.yaml: its depth PNGs are millimetres.
    notes_.push_back(fmt::format(
        "{}: not found; using depth_scale {} (depth in millimetres, as BundleSDF writes it) and "
        "{} fps",
        meta_file.string(), meta_.depth_scale, meta_.fps));
  }
  has_masks_ = config_.use_masks && fs::is_directory(directory_ / io::kMaskDir, ec);

  std::map<int, std::string> by_index;
  std::vector<std::string> ignored;
  for (const fs::directory_entry& entry : fs::directory_iterator(rgb_dir)) {
    const int index = ParseFrameIndex(entry.path().filename());
    if (index < 0) {
      ignored.push_back(entry.path().filename().string());
      continue;
    }
    const std::string name = entry.path().filename().string();
    const auto [it, inserted] = by_index.emplace(index, name);
    if (!inserted) {
      throw std::runtime_error(fmt::format("{}: {} and {} are both frame {}", rgb_dir.string(),
                                           std::min(it->second, name), std::max(it->second, name),
                                           index));
    }
  }
  if (by_index.empty()) {
    throw std::runtime_error(fmt::format(
        "{}: no frames (expected files named by frame index, 000000.png, ...)", rgb_dir.string()));
  }
  for (const auto& [index, name] : by_index) frames_.push_back({index, name});
  // Nothing is skipped without a word: files that are not frames, and gaps in the numbering.
  if (!ignored.empty()) {
    std::sort(ignored.begin(), ignored.end());
    notes_.push_back(fmt::format("{}: {} file(s) ignored, frames are named NNNNNN.png: {}{}",
                                 rgb_dir.string(), ignored.size(), ignored.front(),
                                 ignored.size() > 1 ? ", ..." : ""));
  }
  int missing = 0;
  std::string first_gap;
  for (size_t k = 1; k < frames_.size(); ++k) {
    const int gap = frames_[k].index - frames_[k - 1].index - 1;
    if (gap <= 0) continue;
    if (missing == 0) {
      first_gap = gap == 1
                      ? fmt::format("frame {}", frames_[k - 1].index + 1)
                      : fmt::format("frames {}-{}", frames_[k - 1].index + 1, frames_[k].index - 1);
    }
    missing += gap;
  }
  if (missing > 0) {
    notes_.push_back(fmt::format("{}: {} frame(s) missing from the numbering (first: {})",
                                 rgb_dir.string(), missing, first_gap));
  }
}

int SequenceReader::FrameIndex(int k) const {
  if (k < 0 || k >= NumFrames()) {
    throw std::out_of_range(
        fmt::format("{}: frame {} out of range [0, {})", directory_.string(), k, NumFrames()));
  }
  return frames_[k].index;
}

RgbdFrame SequenceReader::Read(int k) const {
  RgbdFrame frame;
  frame.index = FrameIndex(k);
  frame.K = K_;
  const std::string& name = frames_[k].file_name;

  const fs::path rgb_path = directory_ / io::kRgbDir / name;
  const cv::Mat rgb = ReadImage(rgb_path, "colour");
  if (rgb.depth() != CV_8U || (rgb.channels() != 1 && rgb.channels() != 3 && rgb.channels() != 4)) {
    throw std::runtime_error(
        fmt::format("{}: colour image must be 8-bit grey, RGB or RGBA, found {}", rgb_path.string(),
                    DescribeType(rgb)));
  }
  if (rgb.channels() == 1) {
    cv::cvtColor(rgb, frame.rgb, cv::COLOR_GRAY2BGR);
  } else if (rgb.channels() == 4) {
    cv::cvtColor(rgb, frame.rgb, cv::COLOR_BGRA2BGR);
  } else {
    frame.rgb = rgb;
  }

  const fs::path depth_path = directory_ / io::kDepthDir / name;
  cv::Mat depth = ReadImage(depth_path, "depth");
  if (depth.type() != CV_16UC1) {
    throw std::runtime_error(
        fmt::format("{}: depth image must be 16-bit single-channel (metres = value * depth_scale), "
                    "found {}",
                    depth_path.string(), DescribeType(depth)));
  }
  CheckSize(depth_path, depth, frame.rgb, "depth");
  // 65535, the largest 16-bit value, is a saturated or missing return on depth sensors, not a
  // range: it is no measurement, like 0.
  depth.setTo(0, depth == std::numeric_limits<std::uint16_t>::max());
  depth.convertTo(frame.depth, CV_32FC1, meta_.depth_scale);  // 0 stays 0: no measurement

  if (has_masks_) {
    const fs::path mask_path = directory_ / io::kMaskDir / name;
    const cv::Mat mask = ReadImage(mask_path, "mask");
    if (mask.depth() != CV_8U) {
      throw std::runtime_error(fmt::format("{}: mask image must be 8-bit, found {}",
                                           mask_path.string(), DescribeType(mask)));
    }
    CheckSize(mask_path, mask, frame.rgb, "mask");
    cv::Mat single = mask;
    if (mask.channels() > 1) {  // any non-zero channel marks the target
      std::vector<cv::Mat> channels;
      cv::split(mask, channels);
      single = channels[0].clone();
      for (size_t c = 1; c < channels.size() && c < 3; ++c) cv::max(single, channels[c], single);
    }
    frame.mask = single > 0;  // 255 where non-zero
  }
  return frame;
}

}  // namespace ncslam
