// Principal axes of a point cloud, with the usual sign heuristic, for two uses:
//  - TRFE-Net's input frame: the cloud is rotated into its principal axes before the network,
//    so the network sees near-canonical orientations instead of all of SO(3);
//  - the non-learned baseline of the TRFE table: Y = the axis of largest spread (the wing
//    axis of a winged spacecraft), X = the second, Z = X x Y.
// Sign heuristic: each axis points to the side with the positive third moment (skewness) of
// the points along it; the third axis completes a right-handed frame.
#pragma once

#include <Eigen/Core>

namespace ncslam::trfe {

using CloudMatrix6f = Eigen::Matrix<float, Eigen::Dynamic, 6, Eigen::RowMajor>;  // x y z n

// R_cloud_pca: columns are the principal axes, largest spread first, det = +1. Throws
// std::invalid_argument for fewer than 3 points or non-finite values.
Eigen::Matrix3d PrincipalAxes(const CloudMatrix6f& cloud);

// The principal axes turned onto the cloud's dominant surface directions: the rotation R that
// maximises sum_i sum_k (r_k . n_i)^4 over the normals n_i (a box's face normals, or a panel's,
// give the axes exactly, whatever the box's proportions), found from PrincipalAxes by repeated
// Procrustes steps (each one maximises the objective's linearisation, so it never decreases;
// stops when the frame moves less than 1e-9 or after `iterations`). Its columns are then
// matched to the principal axes they are closest to, in their order and with their signs, so
// the result is PrincipalAxes where the normals agree with it. Why: the principal axes are
// arbitrary in a plane where the spread is nearly equal (a winged bus seen down its wing axis),
// and a network must then read that rotation from the shape; the normals fix it.
// A cloud whose normals are all zero gets PrincipalAxes. Throws as PrincipalAxes.
Eigen::Matrix3d FaceAlignedAxes(const CloudMatrix6f& cloud, int iterations = 30);

// The four rotations of the principal-axes frame that keep its axes' lines, k = 0..3: I, then
// the half turns about its third, first and second axis (the other sign choices of the
// heuristic that give a right-handed frame). Flips 0 and 1 alone already show both ways of the
// two largest axes. Throws std::out_of_range for another k.
Eigen::Matrix3d PrincipalAxesFlip(int k);

// The PCA baseline's estimate of R_cloud_trf (columns X, Y, Z).
Eigen::Matrix3d PcaBaselineRotation(const CloudMatrix6f& cloud);

// The cloud (points and normals) expressed in the frame R_cloud_new: rows p -> R^T p.
CloudMatrix6f RotateCloud(const CloudMatrix6f& cloud, const Eigen::Matrix3d& R_cloud_new);

}  // namespace ncslam::trfe
