ncslam_add_test_suite(ncslam_eval_tests
  SOURCES
    camera_io_test.cc
    matrix_text_test.cc
    pose_io_test.cc
    sequence_meta_test.cc
    symmetry_io_test.cc
    tum_trajectory_test.cc
  LIBS ncslam_eval
)
