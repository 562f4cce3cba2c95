add_library(ncslam_backends
  ceres_backend.cc
)
target_link_libraries(ncslam_backends PUBLIC ncslam_factors)
