#include "ncslam/core/factor_graph.h"

#include <gtest/gtest.h>

#include "ncslam/factors/pose_prior_factor.h"

namespace ncslam {
namespace {

std::unique_ptr<Factor> Prior(Key key) {
  return std::make_unique<PosePriorFactor>(key, SE3(), 0.01, 0.01);
}

TEST(FactorGraph, AddsAndFindsVariables) {
  FactorGraph graph;
  const SE3 T(SO3Exp(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  graph.AddPose(PoseKey(0), T);
  graph.AddVariable(MakeKey(kBrickKey, 7),
                    std::make_unique<VectorVariable>(Eigen::VectorXd::Ones(512)));
  EXPECT_EQ(graph.NumVariables(), 2u);
  EXPECT_TRUE(graph.Get<PoseVariable>(PoseKey(0)).value().Matrix().isApprox(T.Matrix()));
  EXPECT_EQ(graph.Get<VectorVariable>(MakeKey(kBrickKey, 7)).value().sum(), 512.0);
  EXPECT_THROW(graph.AddPose(PoseKey(0), SE3()), std::invalid_argument);
  EXPECT_THROW(graph.Get<VectorVariable>(PoseKey(0)), std::invalid_argument);
  EXPECT_THROW(graph.variable(PoseKey(3)), std::invalid_argument);
}

TEST(FactorGraph, RejectsFactorsOnUnknownOrRepeatedKeys) {
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());
  EXPECT_THROW(graph.AddFactor(Prior(PoseKey(1))), std::invalid_argument);
  EXPECT_THROW(graph.AddFactor(nullptr), std::invalid_argument);
  EXPECT_EQ(graph.NumFactors(), 0u);
}

TEST(FactorGraph, RemovingAVariableRemovesItsFactors) {
  FactorGraph graph;
  for (int i = 0; i < 3; ++i) graph.AddPose(PoseKey(i), SE3());
  const FactorId f0 = graph.AddFactor(Prior(PoseKey(0)));
  const FactorId f1a = graph.AddFactor(Prior(PoseKey(1)));
  const FactorId f1b = graph.AddFactor(Prior(PoseKey(1)));
  EXPECT_EQ(graph.FactorsOf(PoseKey(1)), (std::vector<FactorId>{f1a, f1b}));
  EXPECT_EQ(graph.RemoveVariable(PoseKey(1)), 2u);
  EXPECT_FALSE(graph.HasVariable(PoseKey(1)));
  EXPECT_FALSE(graph.HasFactor(f1a));
  EXPECT_TRUE(graph.HasFactor(f0));
  EXPECT_EQ(graph.NumFactors(), 1u);
  graph.RemoveFactor(f0);
  EXPECT_TRUE(graph.FactorsOf(PoseKey(0)).empty());
  EXPECT_THROW(graph.RemoveFactor(f0), std::invalid_argument);
  EXPECT_EQ(graph.Keys(), (std::vector<Key>{PoseKey(0), PoseKey(2)}));
}

TEST(FactorGraph, FixedFlagsAndEliminationGroups) {
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());
  EXPECT_FALSE(graph.IsFixed(PoseKey(0)));
  graph.SetFixed(PoseKey(0));
  EXPECT_TRUE(graph.IsFixed(PoseKey(0)));
  graph.SetFixed(PoseKey(0), false);
  EXPECT_FALSE(graph.IsFixed(PoseKey(0)));
  EXPECT_EQ(graph.EliminationGroup(PoseKey(0)), 1);
  graph.SetEliminationGroup(PoseKey(0), 0);
  EXPECT_EQ(graph.EliminationGroup(PoseKey(0)), 0);
  EXPECT_THROW(graph.SetEliminationGroup(PoseKey(0), -1), std::invalid_argument);
  EXPECT_THROW(graph.SetFixed(PoseKey(9)), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
