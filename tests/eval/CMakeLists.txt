ncslam_add_test_suite(ncslam_eval_tests
  SOURCES
    chamfer_test.cc
    evaluation_report_test.cc
    kpec_test.cc
    nearest_neighbour_index_test.cc
    observed_surface_test.cc
    primitive_meshes_test.cc
    run_evaluation_test.cc
    surface_sampling_test.cc
    symmetry_defect_test.cc
  LIBS ncslam_eval fmt::fmt
)
target_compile_definitions(ncslam_eval_tests PRIVATE
  NCSLAM_TEST_MESH_DIR="${NCSLAM_TEST_MESH_DIR}")
