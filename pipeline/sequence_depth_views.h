// The sequence's measured depth, frame by frame, as eval reads it for the observed part of the
// chamfer distance (eval/observed_surface.h): eval reads no images, so the programs that score
// a run (`ncslam eval`, `ncslam track`) hand it this reader.
#pragma once

#include <filesystem>
#include <functional>

#include "ncslam/eval/observed_surface.h"

namespace ncslam {

// A function that fills a DepthView's K, size, depth (metres) and mask (when the sequence has
// masks/) from SEQ_DIR's frame `frame_index`, and returns false for a frame the sequence does
// not have or cannot read (a corrupt or missing image: the tracker skipped that frame too, and
// the observed part leaves it out). Empty (no function) when SEQ_DIR has no depth/ directory.
// Opening the sequence throws std::runtime_error naming the file, as SequenceReader does.
std::function<bool(int frame_index, eval::DepthView& view)> SequenceDepthViews(
    const std::filesystem::path& sequence_dir);

}  // namespace ncslam
