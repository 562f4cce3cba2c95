add_executable(ncslam
  main.cc
  demo_command.cc
  eval_command.cc
)
target_include_directories(ncslam PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam PRIVATE ncslam_eval CLI11::CLI11 fmt::fmt)
