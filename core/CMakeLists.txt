add_library(ncslam_core
  se3.cc
  key.cc
  robust_kernel.cc
  right_quaternion_manifold.cc
  variable.cc
  factor_graph.cc
  sliding_window.cc
)
target_include_directories(ncslam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_core PUBLIC Eigen3::Eigen Ceres::ceres)
