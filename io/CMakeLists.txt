# ncslam_io (ncslam::io): the files of a sequence and of a run (docs/DATASET.md): poses, cam_K,
# meta.yaml, TUM trajectories, symmetries, meshes (PLY, and any format Assimp reads). Used by
# frontends, eval and sim alike. Its file-format libraries are private: users see Eigen and core
# types alone.
find_package(Threads REQUIRED)
ncslam_add_library(ncslam_io io INSTALL SOURCES
  atomic_file.cc
  camera_io.cc
  frame_files.cc
  matrix_text.cc
  mesh.cc
  mesh_io.cc
  ply_header.cc
  ply_reader.cc
  ply_writer.cc
  pose_io.cc
  run_states.cc
  run_trf.cc
  sequence_meta.cc
  symmetry_io.cc
  tum_trajectory.cc
)
target_link_libraries(ncslam_io
  PUBLIC ncslam_core
  PRIVATE yaml-cpp assimp::assimp fmt::fmt
)
