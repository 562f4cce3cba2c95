# Real spacecraft meshes for the mesh I/O test (it is skipped when they are absent); see
# shared/data/meshes/SOURCES.md.
set(_ncslam_mesh_dir "${PROJECT_SOURCE_DIR}/shared/data/meshes")
if(NOT EXISTS "${_ncslam_mesh_dir}")
  set(_ncslam_mesh_dir "${PROJECT_SOURCE_DIR}/../shared/data/meshes")
endif()
set(NCSLAM_TEST_MESH_DIR "${_ncslam_mesh_dir}"
    CACHE PATH "Directory of real mesh files (hubble.glb, cubesat.obj) for the eval tests")

ncslam_add_test_suite(ncslam_eval_tests
  SOURCES
    camera_io_test.cc
    chamfer_test.cc
    evaluation_report_test.cc
    kpec_test.cc
    matrix_text_test.cc
    mesh_io_test.cc
    mesh_test.cc
    nearest_neighbour_index_test.cc
    ply_reader_test.cc
    ply_writer_test.cc
    pose_io_test.cc
    primitive_meshes_test.cc
    run_evaluation_test.cc
    sequence_meta_test.cc
    surface_sampling_test.cc
    symmetry_io_test.cc
    tum_trajectory_test.cc
  LIBS ncslam_eval
)
target_compile_definitions(ncslam_eval_tests PRIVATE
  NCSLAM_TEST_MESH_DIR="${NCSLAM_TEST_MESH_DIR}")
