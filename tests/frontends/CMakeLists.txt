ncslam_add_test_suite(ncslam_frontend_tests
  SOURCES
    depth_denoise_test.cc
    depth_outliers_test.cc
    flying_pixels_test.cc
    normal_map_test.cc
    preprocess_test.cc
    sequence_reader_test.cc
  LIBS ncslam_frontends
)
