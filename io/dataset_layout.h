// File and directory names of a sequence directory and of a run's output directory
// (docs/DATASET.md), in one place for every reader and writer.
#pragma once

namespace ncslam::io {

// Sequence directory.
inline constexpr char kRgbDir[] = "rgb";            // 000000.png, 8-bit colour
inline constexpr char kDepthDir[] = "depth";        // 000000.png, 16-bit, * depth_scale = m
inline constexpr char kMaskDir[] = "masks";         // optional, 000000.png, non-zero = target
inline constexpr char kCameraFile[] = "cam_K.txt";  // 3x3 intrinsics
inline constexpr char kPoseDir[] = "ob_in_cam";     // 000000.txt, 4x4 T_cam_obj
inline constexpr char kMetaFile[] = "meta.yaml";    // depth_scale, fps, generator info
inline constexpr char kModelDir[] = "model";        // optional ground-truth mesh
inline constexpr char kSymmetryFile[] = "symmetries.txt";  // inside model/: T_obj_objsym list
inline constexpr char kModelMeshFile[] = "mesh.ply";       // inside model/: the true mesh, obj

// Run output directory (also kPoseDir for the estimated poses).
inline constexpr char kTumTrajectoryFile[] = "trajectory_tum.txt";
inline constexpr char kModelPlyFile[] = "model.ply";
inline constexpr char kRunYamlFile[] = "run.yaml";
inline constexpr char kReportFile[] = "report.txt";

}  // namespace ncslam::io
