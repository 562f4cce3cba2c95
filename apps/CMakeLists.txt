add_executable(ncslam
  main.cc
  demo_command.cc
  eval_command.cc
  generate_command.cc
  progress_bar.cc
)
target_include_directories(ncslam PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam PRIVATE ncslam_eval ncslam_generator CLI11::CLI11 fmt::fmt)
