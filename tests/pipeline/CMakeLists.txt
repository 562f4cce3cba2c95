ncslam_add_test_suite(ncslam_pipeline_tests
  SOURCES recon_input_test.cc
  LIBS ncslam_pipeline ncslam_sim)
