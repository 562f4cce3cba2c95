# ncslam_core (ncslam::core): the factor-graph core. Eigen and Ceres only.
ncslam_add_library(ncslam_core core INSTALL SOURCES
  se3.cc
  key.cc
  robust_kernel.cc
  noise_model.cc
  factor.cc
  right_quaternion_manifold.cc
  variable.cc
  factor_graph.cc
  graph_window.cc
)
target_link_libraries(ncslam_core PUBLIC Eigen3::Eigen Ceres::ceres)
