// What the reconstruction keeps of a keyframe (recon/keyframe_image.h), made from the tracker's
// frame: its filtered target depth (Tracker::last_target_depth) and colour, cropped to the
// target's bounding box and subsampled so that kept pixels lie about half a voxel apart on the
// target (recon.image_stride, or chosen: the voxel size the target's extent in this frame
// suggests, over the pixel footprint at its median depth). Only the target is kept, so the
// memory a keyframe costs follows the target's size in the image, not the image's.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "ncslam/frontends/rgbd_frame.h"
#include "ncslam/recon/keyframe_image.h"
#include "ncslam/recon/recon_config.h"

namespace ncslam {

// Pixels between kept pixels for this frame (config.image_stride when it is set).
int ChooseImageStride(const cv::Mat& target_depth, const Eigen::Matrix3d& K,
                      const recon::ReconConfig& config);

// The keyframe's images; an empty image (width 0) when the frame has no target depth.
// Throws std::invalid_argument when the depth is not CV_32FC1 (the normals CV_32FC3) of the
// colour image's size.
// `target_normals` (CV_32FC3, Tracker::last_target_normals) may be empty.
std::shared_ptr<recon::KeyframeImage> MakeKeyframeImage(const RgbdFrame& frame,
                                                        const cv::Mat& target_depth,
                                                        const cv::Mat& target_normals, int stride);

}  // namespace ncslam
