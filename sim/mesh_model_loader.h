// A renderable model from a mesh file (any format io::ReadMesh reads: OBJ, PLY, STL, glTF/GLB,
// 3DS, FBX, ...). The file's axes are kept (they are not the TRF convention in general) unless a
// rotation into the body frame is given (ParseMeshAxes), the
// vertices are multiplied by `scale` (for files in other units) and the origin is moved to the
// surface centroid. Colours: each triangle gets the mean of its vertex colours (or of the
// material diffuse colours, as ReadMesh provides them), quantised to 1/16 steps so that equal
// colours share one material; files without colours are light grey. Textures are not used.
// Symmetries: identity only (unknown for an arbitrary file).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "ncslam/sim/spacecraft_model.h"

namespace ncslam::sim {

// Throws std::runtime_error naming the file when it cannot be read or has no triangles, and
// std::invalid_argument for a non-positive scale. R_trf_file turns the file's axes into the
// model's (body) frame: p_model = R_trf_file * scale * p_file (see ParseMeshAxes).
SpacecraftModel LoadMeshModel(const std::filesystem::path& path, double scale,
                              const Eigen::Matrix3d& R_trf_file = Eigen::Matrix3d::Identity());

// The rotation R_trf_file from a label "X,Y" naming the signed file axes that are the body X
// (payload or boresight) and Y (solar-wing axis) of the TRF convention, e.g. "+z,-x" (Z = X x Y).
// Throws std::invalid_argument for another form or two axes that are not orthogonal.
Eigen::Matrix3d ParseMeshAxes(const std::string& label);

// Moves the mesh origin to the area-weighted centroid of its triangles (the TRF origin).
void RecentreOnSurfaceCentroid(io::Mesh& mesh);

}  // namespace ncslam::sim
