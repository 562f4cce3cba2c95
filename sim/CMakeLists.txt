# ncslam_sim (ncslam::sim): the synthetic sequence generator (procedural spacecraft, materials,
# Embree renderer, depth sensor models, trajectories, sequence writing). Embree stays private:
# users see Eigen, core and io types alone.
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)

set(NCSLAM_GENERATOR_SOURCES
  depth_sensor.cc
  embree_scene.cc
  generate_sequence.cc
  local_contrast.cc
  material.cc
  mesh_builder.cc
  mesh_model_loader.cc
  presets.cc
  procedural_spacecraft.cc
  renderer.cc
  shading.cc
  spacecraft_model.cc
  star_field.cc
  trajectory.cc
  trfe_augment.cc
  trfe_sensor.cc
  trfe_dataset.cc
  trfe_shape.cc
)

ncslam_add_library(ncslam_sim sim SOURCES ${NCSLAM_GENERATOR_SOURCES})
target_link_libraries(ncslam_sim
  PUBLIC ncslam_io ncslam_core
  PRIVATE embree Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs
)
