ncslam_add_test_suite(ncslam_recon_tests
  SOURCES keyframe_image_test.cc sparse_keyframe_image_test.cc voxel_field_test.cc tsdf_fusion_test.cc field_mesher_test.cc
          reconstruction_round_test.cc reconstructor_test.cc
  LIBS ncslam_recon)
