ncslam_add_test_suite(ncslam_frontend_tests
  SOURCES
    consistency_filter_test.cc
    dense_association_test.cc
    depth_denoise_test.cc
    depth_outliers_test.cc
    descriptor_matching_test.cc
    feature_extraction_test.cc
    flying_pixels_test.cc
    frontend_pipeline_test.cc
    keyframe_graph_test.cc
    memory_pool_test.cc
    normal_map_test.cc
    opencv_odometry_test.cc
    parameter_ranges_test.cc
    preprocess_test.cc
    ransac_test.cc
    rigid_fit_test.cc
    sequence_reader_test.cc
    tracker_config_test.cc
    tracker_test.cc
  LIBS ncslam_frontends ncslam_pipeline ncslam_sim
)
target_compile_definitions(ncslam_frontend_tests PRIVATE NCSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
