# ncslam_training (ncslam::training): TRFE-Net training and evaluation on the generator's
# procedural spacecraft (the losses of eq. 14-16, the trainer, the held-out scores). Only the
# `ncslam trfe` commands link it; the tracker links the inference library alone.
ncslam_add_library(ncslam_training training SOURCES
  trfe_evaluation.cc
  trfe_loss.cc
  trfe_origin_fit.cc
  trfe_part_evaluation.cc
  trfe_rendered_cloud.cc
  trfe_train_state.cc
  trfe_trainer.cc
)
target_link_libraries(ncslam_training PUBLIC ncslam_trfe ncslam_sim ${TORCH_LIBRARIES}
                      PRIVATE ncslam_frontends opencv_core opencv_imgproc
                      PRIVATE fmt::fmt)
