# TRFE-Net inference (frontends/trfe): one test file per unit. Small networks and clouds throughout, so
# the whole suite runs in seconds on the 2-core machine.
find_package(Torch REQUIRED)

ncslam_add_test_suite(ncslam_trfe_tests
  SOURCES
    area_uniform_points_test.cc
    pca_frame_test.cc
    point_grouping_test.cc
    trfe_categories_test.cc
    trfe_inference_test.cc
    trfe_net_test.cc
    trfe_origin_regressor_test.cc
    trfe_predictor_test.cc
    trfe_views_test.cc
    trfe_weights_test.cc
    trf_estimation_test.cc
    trf_origin_test.cc
  LIBS ncslam_frontends ncslam_sim ${TORCH_LIBRARIES}
)
