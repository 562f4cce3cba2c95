ncslam_add_test_suite(ncslam_backend_tests
  SOURCES ceres_backend_test.cc
  LIBS ncslam_backends)
