#include "ncslam/core/noise_model.h"

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "ncslam/core/factor.h"

namespace ncslam {
namespace {

// The message of the std::invalid_argument that `f` throws ("" when it does not throw).
template <class F>
std::string InvalidArgumentMessage(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NoiseModel, WhitensWithTheSqrtInformation) {
  const Eigen::Vector3d r(0.3, -0.2, 0.05);
  const NoiseModel unit = NoiseModel::Unit(3);
  EXPECT_TRUE(unit.IsUnit());
  EXPECT_EQ(unit.dim(), 3);
  EXPECT_EQ(unit.Whiten(r), Eigen::VectorXd(r));

  const NoiseModel isotropic = NoiseModel::Isotropic(3, 0.1);
  EXPECT_FALSE(isotropic.IsUnit());
  EXPECT_TRUE(isotropic.IsDiagonal());
  EXPECT_TRUE(isotropic.Whiten(r).isApprox(r / 0.1, 1e-15));
  EXPECT_TRUE(NoiseModel::Isotropic(2, 1.0).IsUnit());  // sigma 1 is no weighting at all

  const NoiseModel diagonal = NoiseModel::Diagonal(Eigen::Vector3d(0.1, 0.2, 0.5));
  EXPECT_TRUE(diagonal.IsDiagonal());
  EXPECT_TRUE(diagonal.Whiten(r).isApprox(Eigen::Vector3d(3.0, -1.0, 0.1), 1e-15));

  Eigen::Matrix3d L;
  L << 4.0, 1.0, -2.0,  //
      0.0, 3.0, 0.5,    //
      0.0, 0.0, 2.0;
  const NoiseModel full = NoiseModel::SqrtInformation(L);
  EXPECT_FALSE(full.IsUnit());
  EXPECT_FALSE(full.IsDiagonal());
  EXPECT_EQ(full.sqrt_information(), Eigen::MatrixXd(L));
  EXPECT_TRUE(full.Whiten(r).isApprox(L * r, 1e-15));
  // Not triangular: any invertible L is a square root of its information L^T L.
  Eigen::Matrix3d rotated = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix() * L;
  EXPECT_TRUE(NoiseModel::SqrtInformation(rotated).Whiten(r).isApprox(rotated * r, 1e-15));
}

// The kernel acts on |L r|^2; with a unit model that is the residual's own units, exactly what a
// Huber width in metres meant before noise models.
TEST(NoiseModel, KernelActsOnTheWhitenedResidual) {
  const Eigen::Vector3d r(0.03, 0.0, -0.04);  // |r| = 0.05
  const NoiseModel metres = NoiseModel::Unit(3).Robust(RobustKernel::Huber(0.01));
  EXPECT_EQ(metres.Loss(r), RobustKernel::Huber(0.01).Evaluate(r.squaredNorm()));
  EXPECT_NEAR(metres.Loss(r), 2.0 * 0.01 * 0.05 - 0.01 * 0.01, 1e-15);  // linear branch

  // sigma = 2 cm: |r'| = 2.5 sigmas, beyond a width of 1 sigma, inside one of 3.
  const NoiseModel sigmas = NoiseModel::Isotropic(3, 0.02);
  EXPECT_NEAR(sigmas.Robust(RobustKernel::Huber(1.0)).Loss(r), 2.0 * 2.5 - 1.0, 1e-12);
  EXPECT_NEAR(sigmas.Robust(RobustKernel::Huber(3.0)).Loss(r), 2.5 * 2.5, 1e-12);
  EXPECT_NEAR(sigmas.Loss(r), 2.5 * 2.5, 1e-12);

  // Robust returns a copy; the model it came from keeps no kernel.
  const NoiseModel robust = sigmas.Robust(RobustKernel::Cauchy(1.0));
  EXPECT_EQ(robust.kernel().type, RobustKernel::Type::kCauchy);
  EXPECT_EQ(sigmas.kernel().type, RobustKernel::Type::kNone);
  EXPECT_EQ(robust.sqrt_information(), sigmas.sqrt_information());
}

// Isotropic(sigma) under a kernel of width d is the unit model under the same kernel on the
// scaled residual r / sigma, and equally the unit model with width d * sigma (in the residual's
// units) on r, divided by sigma^2:  rho_d(|r / sigma|^2) = rho_{d sigma}(|r|^2) / sigma^2.
// The minimiser is the same; only the cost's scale changes.
TEST(NoiseModel, IsotropicSigmaEqualsAScaledResidual) {
  const double sigma = 0.004;
  for (double norm : {0.001, 0.003, 0.02, 0.4}) {
    const Eigen::Vector3d r = norm * Eigen::Vector3d(2.0, -1.0, 2.0) / 3.0;
    for (const RobustKernel& kernel : {RobustKernel::None(), RobustKernel::Huber(1.5)}) {
      const NoiseModel model = NoiseModel::Isotropic(3, sigma).Robust(kernel);
      const Eigen::VectorXd scaled = r / sigma;
      EXPECT_NEAR(model.Loss(r), NoiseModel::Unit(3).Robust(kernel).Loss(scaled),
                  1e-12 * model.Loss(r));
      RobustKernel in_metres = kernel;
      in_metres.width *= sigma;
      EXPECT_NEAR(model.Loss(r), NoiseModel::Unit(3).Robust(in_metres).Loss(r) / (sigma * sigma),
                  1e-9 * model.Loss(r))
          << kernel.ToString() << " |r| = " << norm;
    }
  }
}

TEST(NoiseModel, RejectsBadInputNamingWhatIsWrong) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(InvalidArgumentMessage([] { NoiseModel::Unit(0); }).find("dimension 0"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { NoiseModel::Isotropic(3, 0.0); }).find("sigma"),
            std::string::npos);
  EXPECT_THROW(NoiseModel::Isotropic(3, -1.0), std::invalid_argument);
  EXPECT_THROW(NoiseModel::Isotropic(3, inf), std::invalid_argument);
  EXPECT_THROW(NoiseModel::Isotropic(0, 1.0), std::invalid_argument);
  const std::string diagonal =
      InvalidArgumentMessage([&] { NoiseModel::Diagonal(Eigen::Vector3d(0.1, nan, 0.2)); });
  EXPECT_NE(diagonal.find("sigma 1"), std::string::npos) << diagonal;
  EXPECT_THROW(NoiseModel::Diagonal(Eigen::VectorXd()), std::invalid_argument);
  EXPECT_NE(InvalidArgumentMessage([] {
              NoiseModel::SqrtInformation(Eigen::MatrixXd::Ones(2, 3));
            }).find("square"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] {
              NoiseModel::SqrtInformation(Eigen::Matrix2d::Ones());
            }).find("singular"),
            std::string::npos);
  Eigen::Matrix2d not_finite = Eigen::Matrix2d::Identity();
  not_finite(0, 1) = inf;
  EXPECT_NE(
      InvalidArgumentMessage([&] { NoiseModel::SqrtInformation(not_finite); }).find("non-finite"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] {
              NoiseModel::Unit(3).Robust(RobustKernel::Huber(0.0));
            }).find("huber"),
            std::string::npos);
  EXPECT_THROW(NoiseModel::Unit(3).Robust(RobustKernel::Cauchy(nan)), std::invalid_argument);
  EXPECT_NO_THROW(NoiseModel::Unit(3).Robust(RobustKernel::None()));
  const std::string whiten =
      InvalidArgumentMessage([] { NoiseModel::Unit(3).Whiten(Eigen::Vector2d::Zero()); });
  EXPECT_NE(whiten.find("size 2"), std::string::npos) << whiten;
}

// A minimal factor on one 2-D block: r = x - target, for the base class's own checks.
struct OffsetCost {
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - T(target[0]);
    r[1] = x[1] - T(target[1]);
    return true;
  }
  Eigen::Vector2d target;
};
class OffsetFactor : public Factor {
 public:
  OffsetFactor(NoiseModel noise, int residual_size = 2)
      : Factor({MakeKey('v', 0)}, std::move(noise)), residual_size_(residual_size) {}
  std::string TypeName() const override { return "Offset"; }
  int ResidualSize() const override { return residual_size_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override {
    return std::make_unique<ceres::AutoDiffCostFunction<OffsetCost, 2, 2>>(
        new OffsetCost{Eigen::Vector2d(1.0, -2.0)});
  }

 private:
  int residual_size_;
};

TEST(Factor, CreateCostWhitensAndCreateLossComesFromTheKernel) {
  const double x[2] = {1.5, -1.0};  // r = (0.5, 1.0)
  const double* parameters[1] = {x};
  Eigen::Matrix2d L;
  L << 2.0, 1.0,  //
      0.0, 4.0;
  for (const NoiseModel& noise :
       {NoiseModel::Unit(2), NoiseModel::Diagonal(Eigen::Vector2d(0.5, 0.25)),
        NoiseModel::SqrtInformation(L).Robust(RobustKernel::Huber(0.3))}) {
    const OffsetFactor factor(noise);
    const auto cost = factor.CreateCost();
    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> J;
    double* jacobians[1] = {J.data()};
    ASSERT_TRUE(cost->Evaluate(parameters, r.data(), jacobians));
    const Eigen::Matrix2d S = noise.sqrt_information();
    EXPECT_TRUE(r.isApprox(S * Eigen::Vector2d(0.5, 1.0), 1e-15)) << noise.ToString();
    EXPECT_TRUE(J.isApprox(S, 1e-15)) << noise.ToString();  // d r / d x = I before whitening
    // Residuals alone (how Ceres prices a step) are whitened too.
    Eigen::Vector2d r_only;
    ASSERT_TRUE(cost->Evaluate(parameters, r_only.data(), nullptr));
    EXPECT_EQ(r_only, r);
    EXPECT_EQ(factor.CreateLoss() != nullptr, noise.kernel().type != RobustKernel::Type::kNone);
  }
  // A unit model hands Ceres the factor's own cost, not a wrapper.
  const auto raw = OffsetFactor(NoiseModel::Unit(2)).CreateCost();
  using RawCost = ceres::AutoDiffCostFunction<OffsetCost, 2, 2>;
  EXPECT_NE(dynamic_cast<RawCost*>(raw.get()), nullptr);
}

TEST(Factor, CreateCostRejectsANoiseModelOfTheWrongDimension) {
  const std::string message = InvalidArgumentMessage([] {
    OffsetFactor factor(NoiseModel::Isotropic(3, 0.1));
    factor.CreateCost();
  });
  EXPECT_NE(message.find("Offset"), std::string::npos) << message;
  EXPECT_NE(message.find("2 residuals"), std::string::npos) << message;
  // ResidualSize() disagreeing with the cost is caught as well.
  const OffsetFactor wrong_size(NoiseModel::Unit(3), 3);
  EXPECT_THROW(wrong_size.CreateCost(), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
