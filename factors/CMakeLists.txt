# ncslam_factors (ncslam::factors): one factor per header/source pair. Eigen and Ceres only.
ncslam_add_library(ncslam_factors factors INSTALL SOURCES
  point_to_point_factor.cc
  point_to_plane_factor.cc
  normal_angle_factor.cc
  pose_prior_factor.cc
  match_set_factor.cc
  trf_alignment_factor.cc
  pose_factor.cc
  sdf_surface_factor.cc
  sdf_distance_factor.cc
  sdf_cell_cost.cc
  photometric_factor.cc
  field_curvature_factor.cc
  field_prior_factor.cc
)
target_link_libraries(ncslam_factors PUBLIC ncslam_core)
