find_package(Torch REQUIRED)  # mesh_trf_prediction_test makes a small network

ncslam_add_test_suite(ncslam_pipeline_tests
  SOURCES bench_report_test.cc bench_suite_test.cc heap_tuning_test.cc loss_summary_test.cc
          mesh_trf_prediction_test.cc recon_input_test.cc
  LIBS ncslam_pipeline ncslam_sim fmt::fmt ${TORCH_LIBRARIES})
