# ncslam_trfe: TRFE-Net (paper section III-C, DESIGN.md 1.3) in libtorch: the network, its
# losses, weights files and inference. The Torch headers stay inside this folder: users include
# trfe_predictor.h (Torch-free). ncslam_trfe_train adds training and evaluation on the
# generator's procedural spacecraft.
add_library(ncslam_trfe
  pca_frame.cc
  point_grouping.cc
  trfe_categories.cc
  trfe_inference.cc
  trfe_loss.cc
  trfe_net.cc
  trfe_predictor.cc
  trfe_views.cc
  trfe_weights.cc
)
target_include_directories(ncslam_trfe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_trfe PUBLIC ncslam_core PRIVATE ${TORCH_LIBRARIES} fmt::fmt nanoflann::nanoflann)
target_compile_definitions(ncslam_trfe PRIVATE
  NCSLAM_DEFAULT_TRFE_WEIGHTS="${PROJECT_SOURCE_DIR}/models/trfe_net.pt")

add_library(ncslam_trfe_train trfe_trainer.cc trfe_evaluation.cc)
target_link_libraries(ncslam_trfe_train PUBLIC ncslam_trfe ncslam_generator ${TORCH_LIBRARIES}
                      PRIVATE fmt::fmt)
