# ncslam_frontends: everything that turns sensor data into variables and factors (DESIGN.md
# section 2): sequence reading, depth preprocessing (paper III-A), 2D features lifted to 3D,
# descriptor matching, the 3D consistency filter and RANSAC for the coarse pose. Frontends may
# use OpenCV (cv::Mat in the frame structs); core and factors must not.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)

# Add a source with one line.
set(NCSLAM_FRONTEND_SOURCES
  axes_overlay.cc
  consistency_filter.cc
  depth_denoise.cc
  depth_outliers.cc
  dense_association.cc
  descriptor_matching.cc
  feature_extraction.cc
  flying_pixels.cc
  heap_tuning.cc
  memory_pool.cc
  normal_map.cc
  pose_graph.cc
  pose_plot.cc
  preprocess.cc
  ransac.cc
  rgbd_frame.cc
  rigid_fit.cc
  sequence_reader.cc
  track_sequence.cc
  tracker.cc
  tracker_config.cc
  trf_estimation.cc
)

add_library(ncslam_frontends ${NCSLAM_FRONTEND_SOURCES})
target_include_directories(ncslam_frontends PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_frontends
  PUBLIC ncslam_backends ncslam_eval ncslam_factors ncslam_trfe
         opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d
  PRIVATE fmt::fmt yaml-cpp
)

# Measures the frontend on a sequence directory with ground truth: per-stage timings and, per
# detector, the inlier ratio and the rotation error of the RANSAC pose between frames k and k+gap.
find_package(CLI11 REQUIRED)
add_executable(ncslam_frontend_eval tools/frontend_eval.cc)
target_link_libraries(ncslam_frontend_eval PRIVATE ncslam_frontends CLI11::CLI11 fmt::fmt)
