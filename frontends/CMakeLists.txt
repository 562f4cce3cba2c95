# ncslam_frontends (ncslam::frontends): what turns sensor data into variables and factors:
# sequence reading, depth preprocessing (paper III-A), 2D features lifted to 3D, descriptor
# matching, the 3D consistency filter, RANSAC, the memory pool, the keyframe graph, the tracker
# and TRF estimation (docs/ARCHITECTURE.md). Frontends may use OpenCV (cv::Mat in the frame
# structs); core, factors and backends must not.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d rgbd)

ncslam_add_library(ncslam_frontends frontends SOURCES
  consistency_filter.cc
  depth_denoise.cc
  depth_outliers.cc
  dense_association.cc
  descriptor_matching.cc
  feature_extraction.cc
  flying_pixels.cc
  memory_pool.cc
  normal_map.cc
  opencv_odometry.cc
  parameter_ranges.cc
  keyframe_graph.cc
  preprocess.cc
  ransac.cc
  rgbd_frame.cc
  rigid_fit.cc
  sequence_reader.cc
  tracker.cc
  tracker_config.cc
  trf_estimation.cc
  trf_origin.cc
)
target_link_libraries(ncslam_frontends
  PUBLIC ncslam_backends ncslam_io ncslam_factors ncslam_trfe
         opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d opencv_rgbd
  PRIVATE fmt::fmt yaml-cpp
)
