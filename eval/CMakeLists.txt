# ncslam_eval: metrics (KPEC, chamfer), dataset and run-output I/O (poses, cam_K, meta.yaml,
# TUM trajectories, symmetries), mesh I/O. Depends on core only; its file-format libraries are
# private, so users see Eigen and core types alone.
find_package(Threads REQUIRED)

add_library(ncslam_eval
  camera_io.cc
  chamfer.cc
  evaluation_report.cc
  kpec.cc
  matrix_text.cc
  mesh.cc
  mesh_io.cc
  nearest_neighbour_index.cc
  ply_header.cc
  ply_reader.cc
  ply_writer.cc
  pose_io.cc
  primitive_meshes.cc
  run_evaluation.cc
  sequence_meta.cc
  surface_sampling.cc
  symmetry_io.cc
  tum_trajectory.cc
)
target_include_directories(ncslam_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_eval
  PUBLIC ncslam_core
  PRIVATE yaml-cpp assimp::assimp nanoflann::nanoflann fmt::fmt Threads::Threads
)
