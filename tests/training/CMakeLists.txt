# TRFE-Net training and evaluation (training/), and the committed weights' held-out scores.
find_package(Torch REQUIRED)
ncslam_add_test_suite(ncslam_training_tests
  SOURCES
    trfe_evaluation_test.cc
    trfe_loss_test.cc
    trfe_origin_fit_test.cc
    trfe_part_evaluation_test.cc
    trfe_rendered_cloud_test.cc
    trfe_train_state_test.cc
    trfe_trainer_test.cc
    committed_weights_test.cc
  LIBS ncslam_training ncslam_frontends ${TORCH_LIBRARIES}
)
