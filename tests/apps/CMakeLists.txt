# End-to-end tests of the `ncslam` program: they run the built binary on files they write.
ncslam_add_test_suite(ncslam_apps_tests
  SOURCES
    bench_command_test.cc
    eval_command_test.cc
    generate_command_test.cc
    track_command_test.cc
    track_reliability_test.cc
    trfe_command_test.cc
  LIBS ncslam_eval opencv_core opencv_imgcodecs
)
target_compile_definitions(ncslam_apps_tests PRIVATE NCSLAM_BINARY="$<TARGET_FILE:ncslam>")
add_dependencies(ncslam_apps_tests ncslam)
