#include "ncslam/core/factor_graph.h"

#include <gtest/gtest.h>

#include <ceres/autodiff_cost_function.h>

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

// A factor whose cost does not fit its variable: a pose is 2 blocks (4, 3), it declares one of 6.
struct WrongSizeCost {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0];
    return true;
  }
};
class WrongSizeFactor : public Factor {
 public:
  explicit WrongSizeFactor(Key key) : Factor({key}, NoiseModel::Unit(1)) {}
  std::string TypeName() const override { return "WrongSize"; }
  int ResidualSize() const override { return 1; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override {
    return std::make_unique<ceres::AutoDiffCostFunction<WrongSizeCost, 1, 6>>(new WrongSizeCost);
  }
};

// The mismatch is found where the factor is added, not at the first solve, and named.
TEST(FactorGraph, RejectsACostThatDoesNotFitItsVariablesWhenAdded) {
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());
  try {
    graph.AddFactor(std::make_unique<WrongSizeFactor>(PoseKey(0)));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WrongSize's cost takes blocks of sizes (6) but its "
                                         "variables have (4, 3)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(graph.NumFactors(), 0u);
}

TEST(FactorGraph, FactorsBetweenTwoVariables) {
  FactorGraph graph;
  for (int i = 0; i < 3; ++i) graph.AddPose(PoseKey(i), SE3());
  graph.AddFactor(Prior(PoseKey(0)));
  EXPECT_TRUE(graph.FactorsBetween(PoseKey(0), PoseKey(1)).empty());
  EXPECT_EQ(graph.PoseValue(PoseKey(2)).Matrix(), SE3().Matrix());
  graph.SetPoseValue(PoseKey(2), SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(graph.BlockValues(PoseKey(2), PoseVariable::kTranslationBlock),
            (std::vector<double>{1, 2, 3}));
  FactorGraph moved(std::move(graph));
  EXPECT_EQ(moved.NumVariables(), 3u);
  EXPECT_EQ(moved.NumFactors(), 1u);
}

}  // namespace
}  // namespace ncslam
