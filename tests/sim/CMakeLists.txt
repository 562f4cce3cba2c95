ncslam_add_test_suite(ncslam_sim_tests
  SOURCES
    depth_sensor_test.cc
    embree_scene_test.cc
    generate_sequence_test.cc
    local_contrast_test.cc
    procedural_spacecraft_test.cc
    renderer_test.cc
    shading_test.cc
    trajectory_test.cc
    trfe_augment_test.cc
    trfe_dataset_test.cc
    trfe_sensor_test.cc
    trfe_shape_test.cc
  LIBS ncslam_sim ncslam_eval opencv_core opencv_imgcodecs
)
