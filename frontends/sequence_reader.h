// Reads a sequence directory (docs/DATASET.md): cam_K.txt and meta.yaml when opened, then one
// RgbdFrame per rgb/NNNNNN.png on request, with depth/NNNNNN.png (16-bit, times depth_scale)
// and masks/NNNNNN.png when the sequence has masks.
//
// Every error a user can cause throws std::runtime_error naming the file and what was wrong: a
// missing directory or file, a PNG that does not decode, a PNG whose header claims more than
// 2^26 pixels (8192 x 8192: checked before decoding, which would allocate that much), a depth
// PNG that is not 16-bit single-channel, a colour or mask PNG that is not 8-bit, images of
// different sizes. A depth image without any valid pixel is not an error (see rgbd_frame.h).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "ncslam/frontends/rgbd_frame.h"
#include "ncslam/io/sequence_meta.h"

namespace ncslam {

struct SequenceReaderConfig {
  // Read masks/ when the sequence has it. When masks/ exists every frame must have its mask;
  // false ignores masks/ (the target is then segmented from the depth, see preprocess.h).
  bool use_masks = true;
};

class SequenceReader {
 public:
  // Reads cam_K.txt and meta.yaml and lists the frames of rgb/ (files NNNNNN.png, any number of
  // digits, sorted by frame index; other files are ignored and said so in notes()). Without
  // meta.yaml (BundleSDF's own layout) the defaults are used: depth_scale 0.001, 30 fps, with a
  // note. Throws std::runtime_error naming the path when the directory, rgb/ or cam_K.txt is
  // missing, a file is malformed, rgb/ has no frame, or two files give the same frame index
  // (12.png and 000012.png).
  explicit SequenceReader(const std::filesystem::path& directory,
                          const SequenceReaderConfig& config = {});

  int NumFrames() const { return static_cast<int>(frames_.size()); }
  // The k-th frame in index order, k in [0, NumFrames()) (normally k is also the frame index;
  // RgbdFrame::index is the index of the file name). Throws std::out_of_range for a bad k and
  // std::runtime_error naming the file for a missing, corrupt or wrong-type image.
  RgbdFrame Read(int k) const;
  // The frame index of the k-th frame, without reading it.
  int FrameIndex(int k) const;

  bool has_masks() const { return has_masks_; }
  const Eigen::Matrix3d& K() const { return K_; }
  const io::SequenceMeta& meta() const { return meta_; }
  // What the reader assumed or passed over, one line each, for the user to see: meta.yaml
  // missing (defaults used), files in rgb/ that are not frames, gaps in the frame numbering.
  const std::vector<std::string>& notes() const { return notes_; }
  const std::filesystem::path& directory() const { return directory_; }

 private:
  struct FrameFile {
    int index;
    std::string file_name;  // as found in rgb/, e.g. 000012.png
  };

  std::filesystem::path directory_;
  SequenceReaderConfig config_;
  Eigen::Matrix3d K_;
  io::SequenceMeta meta_;
  std::vector<std::string> notes_;
  bool has_masks_ = false;
  std::vector<FrameFile> frames_;
};

}  // namespace ncslam
