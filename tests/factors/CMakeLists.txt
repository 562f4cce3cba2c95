ncslam_add_test_suite(ncslam_factor_tests
  SOURCES point_to_point_factor_test.cc point_to_plane_factor_test.cc normal_angle_factor_test.cc pose_prior_factor_test.cc
          match_set_factor_test.cc trf_alignment_factor_test.cc pose_factor_test.cc
          factor_noise_test.cc
          sdf_surface_factor_test.cc sdf_distance_factor_test.cc photometric_factor_test.cc
          field_curvature_factor_test.cc field_prior_factor_test.cc
  LIBS ncslam_backends)
