# ncslam_recon (ncslam::recon): the reconstruction (docs/RECONSTRUCTION.md): the voxel field,
# TSDF fusion, the refinement rounds over the field factors, meshing, the background module.
# Eigen, Ceres and OpenVDB (in field_mesher.cc only); no OpenCV, no Torch.
ncslam_add_library(ncslam_recon recon SOURCES
  voxel_field.cc
  keyframe_image.cc
  sparse_keyframe_image.cc
  tsdf_fusion.cc
  field_mesher.cc
  reconstruction_round.cc
  reconstructor.cc
)
find_package(Threads REQUIRED)
target_link_libraries(ncslam_recon PUBLIC ncslam_backends ncslam_factors ncslam_io Threads::Threads
                      PRIVATE OpenVDB::openvdb)
