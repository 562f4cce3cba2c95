add_executable(ncslam
  main.cc
  eval_command.cc
  generate_command.cc
  progress_bar.cc
  track_command.cc
  trfe_command.cc
  trfe_table.cc
)
target_include_directories(ncslam PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam PRIVATE ncslam_eval ncslam_sim ncslam_pipeline ncslam_training
                                     CLI11::CLI11 fmt::fmt)
