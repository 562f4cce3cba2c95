#include "ncslam/frontends/trfe/point_grouping.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

namespace ncslam::trfe {
namespace {

using Points = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

Points CloudOf(const torch::Tensor& xyz, int64_t b) {
  auto t = xyz[b].contiguous();
  return Eigen::Map<const Points>(t.data_ptr<float>(), t.size(0), 3);
}

// The textbook algorithm in double: start at the point farthest from the centroid, then
// repeatedly take the point whose distance to the chosen set is largest.
std::vector<int64_t> ReferenceFps(const Points& p_f, int64_t m) {
  const Eigen::MatrixXd p = p_f.cast<double>();
  const Eigen::RowVector3d centroid = p.colwise().mean();
  std::vector<int64_t> chosen;
  Eigen::Index first;
  (p.rowwise() - centroid).rowwise().squaredNorm().maxCoeff(&first);
  chosen.push_back(first);
  while (static_cast<int64_t>(chosen.size()) < m) {
    double best = -1.0;
    int64_t next = -1;
    for (int64_t i = 0; i < p.rows(); ++i) {
      double to_set = std::numeric_limits<double>::max();
      for (int64_t c : chosen) to_set = std::min(to_set, (p.row(i) - p.row(c)).squaredNorm());
      if (to_set > best) best = to_set, next = i;
    }
    chosen.push_back(next);
  }
  return chosen;
}

std::vector<int64_t> Row(const torch::Tensor& index) {
  auto t = index.contiguous();
  return std::vector<int64_t>(t.data_ptr<int64_t>(), t.data_ptr<int64_t>() + t.numel());
}

TEST(FarthestPointSample, MatchesTheBruteForceReferencePerBatchElement) {
  torch::manual_seed(3);
  auto xyz = torch::randn({3, 60, 3}) * torch::tensor({1.0f, 2.0f, 0.5f});
  auto index = FarthestPointSample(xyz, 20);
  ASSERT_EQ(index.sizes(), (std::vector<int64_t>{3, 20}));
  ASSERT_EQ(index.scalar_type(), torch::kLong);
  for (int64_t b = 0; b < 3; ++b) {
    const std::vector<int64_t> got = Row(index[b]);
    EXPECT_EQ(got, ReferenceFps(CloudOf(xyz, b), 20)) << "batch element " << b;
    EXPECT_EQ(std::set<int64_t>(got.begin(), got.end()).size(), got.size());
  }
}

TEST(FarthestPointSample, StartsAtThePointFarthestFromTheCentroid) {
  // Four corners of a square around the origin and one far outlier (6, 0.5): the outlier
  // first, then the corner farthest from it, (-1, -1), then the corner farthest from both,
  // (1, 1) (squared distances to the set: 8 against 4 for the two others).
  auto xyz = torch::tensor(
                 {1.f, 1.f, 0.f, -1.f, 1.f, 0.f, -1.f, -1.f, 0.f, 1.f, -1.f, 0.f, 6.f, 0.5f, 0.f})
                 .reshape({1, 5, 3});
  EXPECT_EQ(Row(FarthestPointSample(xyz, 3)[0]), (std::vector<int64_t>{4, 2, 0}));
}

TEST(FarthestPointSample, TakingEveryPointGivesAPermutation) {
  torch::manual_seed(4);
  auto xyz = torch::rand({2, 17, 3});
  auto index = FarthestPointSample(xyz, 17);
  for (int64_t b = 0; b < 2; ++b) {
    std::vector<int64_t> got = Row(index[b]);
    std::sort(got.begin(), got.end());
    std::vector<int64_t> all(17);
    std::iota(all.begin(), all.end(), 0);
    EXPECT_EQ(got, all);
  }
}

TEST(FarthestPointSample, RejectsMoreSamplesThanPoints) {
  auto xyz = torch::rand({1, 8, 3});
  EXPECT_THROW(FarthestPointSample(xyz, 9), std::invalid_argument);
  EXPECT_THROW(FarthestPointSample(xyz, 0), std::invalid_argument);
}

TEST(KnnIndices, EqualsBruteForceNearestFirst) {
  torch::manual_seed(5);
  const int64_t k = 5;
  auto points = torch::randn({2, 40, 3});
  auto query = torch::randn({2, 7, 3});
  auto index = KnnIndices(query, points, k);
  ASSERT_EQ(index.sizes(), (std::vector<int64_t>{2, 7, k}));
  for (int64_t b = 0; b < 2; ++b) {
    const Points p = CloudOf(points, b), q = CloudOf(query, b);
    for (int64_t m = 0; m < q.rows(); ++m) {
      std::vector<int64_t> order(p.rows());
      std::iota(order.begin(), order.end(), 0);
      const Eigen::VectorXd d =
          (p.cast<double>().rowwise() - q.row(m).cast<double>()).rowwise().squaredNorm();
      std::sort(order.begin(), order.end(), [&](int64_t i, int64_t j) { return d[i] < d[j]; });
      order.resize(k);
      EXPECT_EQ(Row(index[b][m]), order) << "batch " << b << " query " << m;
    }
  }
}

TEST(KnnIndices, APointOfTheCloudIsItsOwnNearestNeighbour) {
  torch::manual_seed(6);
  auto points = torch::rand({1, 30, 3});
  auto index = KnnIndices(points, points, 3);
  for (int64_t i = 0; i < 30; ++i) EXPECT_EQ(index[0][i][0].item<int64_t>(), i);
}

TEST(KnnIndices, RejectsKAboveThePointCount) {
  auto points = torch::rand({1, 4, 3});
  EXPECT_THROW(KnnIndices(points, points, 5), std::invalid_argument);
  EXPECT_THROW(KnnIndices(points, points, 0), std::invalid_argument);
}

TEST(GatherPoints, GathersRowsForFlatAndGroupedIndices) {
  torch::manual_seed(7);
  auto values = torch::randn({2, 10, 4});
  auto flat = torch::tensor({3L, 0L, 9L, 3L, 5L, 1L}).reshape({2, 3});
  auto gathered = GatherPoints(values, flat);
  ASSERT_EQ(gathered.sizes(), (std::vector<int64_t>{2, 3, 4}));
  for (int64_t b = 0; b < 2; ++b) {
    for (int64_t m = 0; m < 3; ++m) {
      EXPECT_TRUE(torch::equal(gathered[b][m], values[b][flat[b][m].item<int64_t>()]));
    }
  }
  auto grouped_index = torch::randint(0, 10, {2, 3, 5}, torch::kLong);
  auto grouped = GatherPoints(values, grouped_index);
  ASSERT_EQ(grouped.sizes(), (std::vector<int64_t>{2, 3, 5, 4}));
  for (int64_t b = 0; b < 2; ++b) {
    for (int64_t m = 0; m < 3; ++m) {
      for (int64_t j = 0; j < 5; ++j) {
        EXPECT_TRUE(
            torch::equal(grouped[b][m][j], values[b][grouped_index[b][m][j].item<int64_t>()]));
      }
    }
  }
}

TEST(GatherPoints, IsDifferentiableWithRespectToTheValues) {
  auto values = torch::zeros({1, 4, 2}, torch::requires_grad());
  auto index = torch::tensor({2L, 2L, 0L}).reshape({1, 3});
  GatherPoints(values, index).sum().backward();
  // Row 2 was gathered twice, row 0 once, rows 1 and 3 never.
  auto expected = torch::tensor({1.f, 1.f, 0.f, 0.f, 2.f, 2.f, 0.f, 0.f}).reshape({1, 4, 2});
  EXPECT_TRUE(torch::equal(values.grad(), expected)) << values.grad();
}

}  // namespace
}  // namespace ncslam::trfe
