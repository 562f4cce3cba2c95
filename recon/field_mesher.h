// The field's zero level as a coloured triangle mesh (model.ply), by OpenVDB's
// tools::volumeToMesh (adaptive marching cubes on a sparse grid). Only faces where the field
// was observed are kept: a face stays when every corner of the cell around its centroid took
// at least min_weight of evidence, so unseen sides of the target are holes, not guesses. Vertex
// colours are the field's albedo there (sRGB bytes).
#pragma once

#include "ncslam/factors/field_cell.h"
#include "ncslam/io/mesh.h"
#include "ncslam/recon/recon_config.h"
#include "ncslam/recon/voxel_field.h"

namespace ncslam::recon {

struct MeshOptions {
  // Evidence (keyframes x squared incidence cosine) a meshed vertex needs.
  double min_weight = kDefaultMeshMinWeight;
};

// The mesh in the field's frame (the SRF), metres; empty (no vertices) for an empty field.
io::Mesh ExtractMesh(const VoxelField& field, const MeshOptions& options = {});

}  // namespace ncslam::recon
