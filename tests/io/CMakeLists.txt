# The files of a sequence and of a run (io/): one test file per reader/writer.
ncslam_add_test_suite(ncslam_io_tests
  SOURCES
    camera_io_test.cc
    frame_files_test.cc
    matrix_text_test.cc
    mesh_io_test.cc
    mesh_test.cc
    ply_reader_test.cc
    ply_writer_test.cc
    pose_io_test.cc
    run_states_test.cc
    run_trf_test.cc
    sequence_meta_test.cc
    symmetry_io_test.cc
    tum_trajectory_test.cc
  LIBS ncslam_io ncslam_eval
)
target_compile_definitions(ncslam_io_tests PRIVATE NCSLAM_TEST_MESH_DIR="${NCSLAM_TEST_MESH_DIR}")
