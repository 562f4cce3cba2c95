// SequenceReader (frontends/sequence_reader.h) on a sequence directory of one valid 4x4 frame in
// which one file is replaced by the fuzzer's bytes: the first byte picks rgb/000000.png,
// depth/000000.png, masks/000000.png, cam_K.txt or meta.yaml, the rest is the file. Opening the
// sequence and reading its frame either give a frame as rgbd_frame.h describes it (BGR 8-bit,
// finite non-negative metric depth and a 0/255 mask, all of one size) or a runtime_error naming
// a file of the sequence.
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/camera_io.h"
#include "ncslam/io/dataset_layout.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace fs = std::filesystem;

struct SequenceFile {
  fs::path path;
  std::string valid;  // the template's bytes, put back after each input
};

std::string Png(const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) ncslam::fuzz::Finding("cannot encode a PNG");
  return std::string(bytes.begin(), bytes.end());
}

// The template sequence, written once: one 4x4 frame with colour, depth (one pixel saturated)
// and mask, cam_K.txt and meta.yaml.
std::vector<SequenceFile>& Files(fs::path* directory) {
  static fs::path dir;
  static std::vector<SequenceFile> files;
  if (files.empty()) {
    dir = ncslam::fuzz::ScratchDir::Path() / "sequence";
    for (const char* sub : {ncslam::io::kRgbDir, ncslam::io::kDepthDir, ncslam::io::kMaskDir}) {
      fs::create_directories(dir / sub);
    }
    cv::Mat rgb(4, 4, CV_8UC3), depth(4, 4, CV_16UC1), mask(4, 4, CV_8UC1, cv::Scalar(0));
    cv::randu(rgb, 0, 256);
    cv::randu(depth, 500, 2000);
    depth.at<uint16_t>(0, 0) = 65535;
    mask(cv::Rect(1, 1, 2, 2)) = 255;
    const std::string frame = "000000.png";
    files = {{dir / ncslam::io::kRgbDir / frame, Png(rgb)},
             {dir / ncslam::io::kDepthDir / frame, Png(depth)},
             {dir / ncslam::io::kMaskDir / frame, Png(mask)},
             {dir / ncslam::io::kCameraFile, "500 0 1.5\n0 500 1.5\n0 0 1\n"},
             {dir / ncslam::io::kMetaFile, "depth_scale: 0.001\nfps: 30\n"}};
    for (const SequenceFile& file : files) ncslam::fuzz::WriteBytes(file.path, file.valid);
  }
  *directory = dir;
  return files;
}

void CheckFrame(const ncslam::RgbdFrame& frame) {
  using ncslam::fuzz::Finding;
  if (frame.index != 0) Finding("frame index is not 0");
  if (frame.rgb.type() != CV_8UC3 || frame.rgb.empty()) Finding("colour image is not BGR 8-bit");
  if (frame.depth.type() != CV_32FC1 || frame.depth.size() != frame.rgb.size()) {
    Finding("depth image is not CV_32FC1 of the colour image's size");
  }
  if (frame.mask.type() != CV_8UC1 || frame.mask.size() != frame.rgb.size()) {
    Finding("mask is not CV_8UC1 of the colour image's size");
  }
  for (int v = 0; v < frame.depth.rows; ++v) {
    for (int u = 0; u < frame.depth.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      if (!(std::isfinite(z) && z >= 0.0f)) {
        Finding("depth " + std::to_string(z) + " is not a finite non-negative depth");
      }
      const uchar m = frame.mask.at<uchar>(v, u);
      if (m != 0 && m != 255) Finding("mask value " + std::to_string(m) + " is not 0 or 255");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  if (size == 0) return 0;
  fs::path dir;
  std::vector<SequenceFile>& files = Files(&dir);
  const SequenceFile& target = files[data[0] % files.size()];
  fuzz::WriteBytes(target.path, data + 1, size - 1);
  fuzz::ReadsOrFailsNaming(dir.string(), [&] {
    const SequenceReader reader(dir);
    if (reader.NumFrames() != 1 || !reader.has_masks())
      fuzz::Finding("the sequence is not one frame");
    CheckFrame(reader.Read(0));
  });
  fuzz::WriteBytes(target.path, target.valid);
  return 0;
}
