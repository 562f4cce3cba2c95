# ncslam_trfe (ncslam::trfe): TRFE-Net inference (paper section III-C): the network, its
# categories, weights files and prediction. The Torch headers stay inside this folder: users
# include trfe_predictor.h (Torch-free). Training and evaluation are in training/.
ncslam_add_library(ncslam_trfe trfe FOLDER frontends/trfe SOURCES
  area_uniform_points.cc
  pca_frame.cc
  point_grouping.cc
  trfe_categories.cc
  trfe_inference.cc
  trfe_net.cc
  trfe_origin_regressor.cc
  trfe_predictor.cc
  trfe_views.cc
  trfe_weights.cc
)
target_link_libraries(ncslam_trfe PUBLIC ncslam_core PRIVATE ncslam_io ${TORCH_LIBRARIES} fmt::fmt nanoflann::nanoflann)
target_compile_definitions(ncslam_trfe PRIVATE
  NCSLAM_DEFAULT_TRFE_WEIGHTS="${PROJECT_SOURCE_DIR}/models/trfe_net.pt")
