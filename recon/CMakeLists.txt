# ncslam_recon (ncslam::recon): the reconstruction (docs/RECONSTRUCTION.md): the voxel field,
# TSDF fusion, the refinement rounds over the field factors, meshing. Eigen, Ceres and OpenVDB
# (in field_mesher.cc only); no OpenCV, no Torch.
ncslam_add_library(ncslam_recon recon SOURCES
  voxel_field.cc
  keyframe_image.cc
  tsdf_fusion.cc
  field_mesher.cc
)
target_link_libraries(ncslam_recon PUBLIC ncslam_core ncslam_io PRIVATE OpenVDB::openvdb)
