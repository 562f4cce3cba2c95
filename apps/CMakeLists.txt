add_executable(ncslam
  main.cc
  bench_command.cc
  eval_command.cc
  generate_command.cc
  progress_bar.cc
  track_command.cc
  trfe_command.cc
  trfe_origin_command.cc
  trfe_table.cc
)
target_include_directories(ncslam PRIVATE ${PROJECT_SOURCE_DIR})
# `ncslam bench` records the source revision (git describe) in its report.
target_compile_definitions(ncslam PRIVATE NCSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ncslam PRIVATE ncslam_eval ncslam_sim ncslam_pipeline ncslam_training
                                     CLI11::CLI11 fmt::fmt)
