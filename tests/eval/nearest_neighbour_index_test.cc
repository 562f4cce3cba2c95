#include "ncslam/eval/nearest_neighbour_index.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace ncslam::eval {
namespace {

io::PointMatrix RandomPoints(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  io::PointMatrix points(n, 3);
  for (int i = 0; i < n; ++i) points.row(i) << u(rng), u(rng), 0.1 * u(rng);
  return points;
}

TEST(NearestNeighbourIndexTest, MatchesBruteForce) {
  std::mt19937 rng(1);
  const io::PointMatrix points = RandomPoints(5000, rng);
  const NearestNeighbourIndex index(points);
  const io::PointMatrix queries = 1.5 * RandomPoints(500, rng);
  for (int q = 0; q < queries.rows(); ++q) {
    const Eigen::RowVector3d query = queries.row(q);
    int best = -1;
    double best_sq = std::numeric_limits<double>::infinity();
    for (int i = 0; i < points.rows(); ++i) {
      const double d = (points.row(i) - query).squaredNorm();
      if (d < best_sq) {
        best_sq = d;
        best = i;
      }
    }
    double squared = -1.0;
    EXPECT_EQ(index.Nearest(query.transpose(), &squared), best);
    EXPECT_DOUBLE_EQ(squared, best_sq);
  }
}

TEST(NearestNeighbourIndexTest, PointsOfTheSetAreAtZeroDistance) {
  std::mt19937 rng(2);
  const io::PointMatrix points = RandomPoints(1000, rng);
  const NearestNeighbourIndex index(points);
  EXPECT_EQ(index.MeanDistance(points), 0.0);
  EXPECT_EQ(index.points(), points);
}

TEST(NearestNeighbourIndexTest, MeanDistanceDoesNotDependOnThreads) {
  std::mt19937 rng(3);
  const NearestNeighbourIndex index(RandomPoints(20000, rng));
  const io::PointMatrix queries = RandomPoints(100000, rng);  // several summation chunks
  const double one = index.MeanDistance(queries, 1);
  EXPECT_GT(one, 0.0);
  EXPECT_EQ(index.MeanDistance(queries, 2), one);
  EXPECT_EQ(index.MeanDistance(queries, 7), one);
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) sum += index.Distance(queries.row(i).transpose());
  io::PointMatrix first = queries.topRows(1000);
  EXPECT_NEAR(index.MeanDistance(first), sum / 1000.0, 1e-15);
}

TEST(NearestNeighbourIndexTest, MeanDistanceOverASubsetCountsOnlyTheFlaggedQueries) {
  std::mt19937 rng(4);
  const NearestNeighbourIndex index(RandomPoints(2000, rng));
  const io::PointMatrix queries = RandomPoints(50000, rng);
  std::vector<std::uint8_t> every_third(50000, 0);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < 50000; i += 3) {
    every_third[static_cast<size_t>(i)] = 1;
    sum += index.Distance(queries.row(i).transpose());
    ++count;
  }
  EXPECT_NEAR(index.MeanDistance(queries, 2, &every_third), sum / count, 1e-12);
  EXPECT_EQ(index.MeanDistance(queries, 1, &every_third),
            index.MeanDistance(queries, 2, &every_third));
  const std::vector<std::uint8_t> none(50000, 0), wrong_size(3, 1);
  EXPECT_THROW(index.MeanDistance(queries, 1, &none), std::invalid_argument);
  EXPECT_THROW(index.MeanDistance(queries, 1, &wrong_size), std::invalid_argument);
}

TEST(NearestNeighbourIndexTest, EmptyInputsThrow) {
  EXPECT_THROW(NearestNeighbourIndex(io::PointMatrix(0, 3)), std::invalid_argument);
  const NearestNeighbourIndex index(io::PointMatrix::Zero(1, 3));
  EXPECT_THROW(index.MeanDistance(io::PointMatrix(0, 3)), std::invalid_argument);
  EXPECT_DOUBLE_EQ(index.Distance(Eigen::Vector3d(3, 4, 0)), 5.0);
}

}  // namespace
}  // namespace ncslam::eval
