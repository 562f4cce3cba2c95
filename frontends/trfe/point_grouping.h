// Farthest-point sampling and k-nearest-neighbour grouping for TRFE-Net's two grouping layers
// (docs/ARCHITECTURE.md 1.3; the sample-and-group step of PointNet++/PCT). Indices are not learned,
// so they are computed without autograd; the gathers that use them are differentiable.
//
// Hand-written because libtorch ships no FPS/kNN kernels (those live in torch_cluster /
// pytorch3d, which Debian does not package).
#pragma once

#include <torch/torch.h>

namespace ncslam::trfe {

// xyz: (B, N, 3). Returns (B, M) int64 indices of M farthest-point samples, the first being the
// point farthest from the cloud's centroid (deterministic: no random start).
torch::Tensor FarthestPointSample(const torch::Tensor& xyz, int64_t num_samples);

// query: (B, M, 3), points: (B, N, 3). Returns (B, M, k) int64 indices of the k nearest points
// (Euclidean), nearest first. Requires k <= N.
torch::Tensor KnnIndices(const torch::Tensor& query, const torch::Tensor& points, int64_t k);

// values: (B, N, C), index: (B, M) or (B, M, k). Returns (B, M, C) or (B, M, k, C).
torch::Tensor GatherPoints(const torch::Tensor& values, const torch::Tensor& index);

}  // namespace ncslam::trfe
