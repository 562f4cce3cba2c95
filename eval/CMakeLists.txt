# ncslam_eval (ncslam::eval): the metrics (KPEC, chamfer) and the `eval` tool's logic. Reads only
# the files of a sequence and a run (through ncslam_io); never depends on frontends.
find_package(Threads REQUIRED)
ncslam_add_library(ncslam_eval eval INSTALL SOURCES
  chamfer.cc
  evaluation_report.cc
  kpec.cc
  nearest_neighbour_index.cc
  observed_surface.cc
  primitive_meshes.cc
  run_evaluation.cc
  surface_sampling.cc
  symmetry_defect.cc
)
target_link_libraries(ncslam_eval
  PUBLIC ncslam_io ncslam_core
  PRIVATE nanoflann::nanoflann fmt::fmt Threads::Threads
)
