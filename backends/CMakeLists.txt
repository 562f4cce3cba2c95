# ncslam_backends (ncslam::backends): solvers of a FactorGraph. Eigen and Ceres only.
ncslam_add_library(ncslam_backends backends INSTALL SOURCES
  ceres_backend.cc
)
target_link_libraries(ncslam_backends PUBLIC ncslam_factors)
