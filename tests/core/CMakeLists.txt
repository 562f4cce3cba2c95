ncslam_add_test_suite(ncslam_core_tests
  SOURCES se3_test.cc key_test.cc variable_test.cc robust_kernel_test.cc right_quaternion_manifold_test.cc factor_graph_test.cc
          graph_window_test.cc noise_model_test.cc
  LIBS ncslam_factors GTest::gmock)
