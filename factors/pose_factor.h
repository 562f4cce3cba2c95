// A factor on poses from a residual written against poses, not parameter blocks.
//
//   r = f(T_1, ..., T_N)          (kResiduals rows, in the units the functor chooses)
//
// weighted by the factor's noise model (core/noise_model.h: whitened r' = L r, kernel on |r'|^2).
// A pose variable is two Ceres blocks, a unit quaternion (x, y, z, w) on RightQuaternionManifold
// and a translation (core/variable.h); AutoDiffPoseFactor maps them into a PoseT<T> for each key,
// calls the functor and differentiates it with ceres::AutoDiffCostFunction, so a factor writer
// sees poses T_a_b (p_a = T_a_b * p_b, docs/ARCHITECTURE.md section 5) and nothing of the layout.
// The functor is any copyable object with
//
//   template <class T> bool operator()(const PoseT<T>& T_1, [const PoseT<T>& T_2, ...]
//                                      T* residual) const;
//
// (a generic lambda taking `const auto&` poses and `auto* residual` will do), returning false
// when the residual cannot be evaluated. It must only use operations defined for Ceres jets
// (ceres/jet.h: +, -, *, /, sqrt, atan2, ...); constants are lifted with .cast<T>() or
// PoseT<T>(SE3). Example, the 1-D range of a known point p_obj seen from a camera at T_cam_obj:
//
//   auto range = [p_obj, measured](const auto& T_cam_obj, auto* r) {
//     using T = std::remove_pointer_t<decltype(r)>;
//     r[0] = (T_cam_obj * p_obj).norm() - T(measured);
//     return true;
//   };
//   graph.AddFactor(MakePoseFactor<1>(PoseKey(3), NoiseModel::Isotropic(1, 0.01), range, "Range"));
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

// A rigid transform with scalar T (double or a Ceres jet), the pose a functor receives.
template <class T>
class PoseT {
 public:
  using Vector3 = Eigen::Matrix<T, 3, 1>;

  PoseT() : q_(Eigen::Quaternion<T>::Identity()), t_(Vector3::Zero()) {}
  // q must be a unit quaternion (the manifold keeps the variables' so).
  PoseT(const Eigen::Quaternion<T>& q, const Vector3& t) : q_(q), t_(t) {}
  // A constant pose, e.g. a measurement, lifted to T.
  explicit PoseT(const SE3& pose)
      : q_(pose.rotation().cast<T>()), t_(pose.translation().cast<T>()) {}
  // From a pose variable's two blocks: quaternion (x, y, z, w) and translation.
  static PoseT FromBlocks(const T* q_xyzw, const T* t) {
    return PoseT(Eigen::Quaternion<T>(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]),
                 Vector3(t[0], t[1], t[2]));
  }

  const Eigen::Quaternion<T>& rotation() const { return q_; }
  const Vector3& translation() const { return t_; }

  // p_a = T_a_b * p_b, for a point of scalar T or a constant one (double, lifted to T).
  template <class Derived>
  Vector3 operator*(const Eigen::MatrixBase<Derived>& p_b) const {
    static_assert(Derived::RowsAtCompileTime == 3 && Derived::ColsAtCompileTime == 1,
                  "a pose acts on 3-vectors");
    if constexpr (std::is_same_v<typename Derived::Scalar, T>) {
      return q_ * Vector3(p_b) + t_;
    } else {
      return q_ * Vector3(p_b.template cast<T>()) + t_;
    }
  }
  // T_a_c = T_a_b * T_b_c.
  PoseT operator*(const PoseT& other) const { return PoseT(q_ * other.q_, q_ * other.t_ + t_); }
  PoseT Inverse() const {
    const Eigen::Quaternion<T> q_inv = q_.conjugate();
    return PoseT(q_inv, -(q_inv * t_));
  }
  // The rotation vector of the rotation (SO3Log), norm in [0, pi]; differentiable at the
  // identity (Taylor series there), which a pose-error residual needs at its optimum.
  Vector3 RotationLog() const {
    using std::atan2;
    using std::sqrt;
    // q and -q are the same rotation: take w >= 0 so that the angle is at most pi.
    const T sign = q_.w() < T(0) ? T(-1) : T(1);
    const T w = sign * q_.w();
    const Vector3 v = sign * q_.vec();
    const T s2 = v.squaredNorm();
    if (s2 < T(1e-12)) return (T(2) / w) * (T(1) - s2 / (T(3) * w * w)) * v;
    const T s = sqrt(s2);
    return (T(2) * atan2(s, w) / s) * v;
  }

 private:
  Eigen::Quaternion<T> q_;
  Vector3 t_;
};

namespace pose_factor_internal {

// Turns Ceres' block pointers (q_1, t_1, ..., q_N, t_N, residual) into N poses for the functor.
template <class Functor, int kNumPoses>
struct BlockAdapter {
  template <class... Pointers>
  bool operator()(Pointers... pointers) const {
    static_assert(sizeof...(Pointers) == 2 * kNumPoses + 1, "two blocks per pose, then residual");
    return Call(std::make_index_sequence<kNumPoses>(), std::make_tuple(pointers...));
  }
  template <std::size_t... I, class Tuple>
  bool Call(std::index_sequence<I...>, const Tuple& pointers) const {
    using T = std::remove_pointer_t<std::tuple_element_t<2 * kNumPoses, Tuple>>;
    return functor(
        PoseT<T>::FromBlocks(std::get<2 * I>(pointers), std::get<2 * I + 1>(pointers))...,
        std::get<2 * kNumPoses>(pointers));
  }
  Functor functor;
};

// ceres::AutoDiffCostFunction<Adapter, kResiduals, 4, 3, 4, 3, ...> for N poses.
template <class Adapter, int kResiduals, class BlockIndices>
struct AutoDiffCost;
template <class Adapter, int kResiduals, std::size_t... B>
struct AutoDiffCost<Adapter, kResiduals, std::index_sequence<B...>> {
  using type = ceres::AutoDiffCostFunction<Adapter, kResiduals, (B % 2 == 0 ? 4 : 3)...>;
};

}  // namespace pose_factor_internal

// The factor: keys name PoseVariables (in the order the functor takes them), the noise model
// must have kResiduals dimensions (std::invalid_argument otherwise).
template <class Functor, int kResiduals, int kNumPoses>
class AutoDiffPoseFactor : public Factor {
  static_assert(kResiduals >= 1, "at least one residual");
  static_assert(kNumPoses >= 1, "at least one pose");

 public:
  AutoDiffPoseFactor(const std::array<Key, kNumPoses>& poses, NoiseModel noise, Functor functor,
                     std::string type_name)
      : Factor(std::vector<Key>(poses.begin(), poses.end()),
               RequireDim(std::move(noise), kResiduals, type_name)),
        functor_(std::move(functor)),
        type_name_(std::move(type_name)) {}

  std::string TypeName() const override { return type_name_; }
  int ResidualSize() const override { return kResiduals; }
  const Functor& functor() const { return functor_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override {
    using Adapter = pose_factor_internal::BlockAdapter<Functor, kNumPoses>;
    using Cost =
        typename pose_factor_internal::AutoDiffCost<Adapter, kResiduals,
                                                    std::make_index_sequence<2 * kNumPoses>>::type;
    return std::make_unique<Cost>(new Adapter{functor_});  // Ceres owns the adapter
  }

 private:
  Functor functor_;
  std::string type_name_;
};

// A factor on one pose: MakePoseFactor<kResiduals>(key, noise, functor, "TypeName").
template <int kResiduals, class Functor>
std::unique_ptr<AutoDiffPoseFactor<Functor, kResiduals, 1>> MakePoseFactor(Key pose,
                                                                           NoiseModel noise,
                                                                           Functor functor,
                                                                           std::string type_name) {
  return std::make_unique<AutoDiffPoseFactor<Functor, kResiduals, 1>>(
      std::array<Key, 1>{pose}, std::move(noise), std::move(functor), std::move(type_name));
}

// A factor between two poses: the functor takes (T_a, T_b, residual).
template <int kResiduals, class Functor>
std::unique_ptr<AutoDiffPoseFactor<Functor, kResiduals, 2>> MakePoseFactor(Key pose_a, Key pose_b,
                                                                           NoiseModel noise,
                                                                           Functor functor,
                                                                           std::string type_name) {
  return std::make_unique<AutoDiffPoseFactor<Functor, kResiduals, 2>>(
      std::array<Key, 2>{pose_a, pose_b}, std::move(noise), std::move(functor),
      std::move(type_name));
}

}  // namespace ncslam
