// model.png: the reconstructed mesh drawn beside the true model, from the same viewpoint, so a
// person can see at a glance what was built and what was never seen. Ray cast with Embree
// (sim/embree_scene.h), Lambertian shading of the vertex colours (grey for a mesh without).
#pragma once

#include <filesystem>
#include <string>

#include "ncslam/io/mesh.h"

namespace ncslam {

// Both meshes in the same frame (the true object frame, or the estimate's when there is no
// truth: pass an empty `truth`). The view looks at the bounding box of `truth` (else of
// `estimate`) from `view_direction` (a unit vector from the object towards the camera, in that
// frame), far enough to see all of it. Throws std::runtime_error naming the file when it cannot
// be written.
void WriteModelComparison(const std::filesystem::path& path, const io::Mesh& estimate,
                          const io::Mesh& truth, const Eigen::Vector3d& view_direction,
                          const std::string& title);

}  // namespace ncslam
