# ncslam_eval: metrics (KPEC, chamfer), dataset and run-output I/O (poses, cam_K, meta.yaml,
# TUM trajectories, symmetries), mesh I/O. Depends on core only; its file-format libraries are
# private, so users see Eigen and core types alone.
add_library(ncslam_eval
  camera_io.cc
  matrix_text.cc
  pose_io.cc
  sequence_meta.cc
  symmetry_io.cc
  tum_trajectory.cc
)
target_include_directories(ncslam_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_eval
  PUBLIC ncslam_core
  PRIVATE yaml-cpp fmt::fmt
)
