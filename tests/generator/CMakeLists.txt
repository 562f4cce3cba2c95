ncslam_add_test_suite(ncslam_generator_tests
  SOURCES
    depth_sensor_test.cc
    embree_scene_test.cc
    local_contrast_test.cc
    renderer_test.cc
    shading_test.cc
  LIBS ncslam_generator
)
