#include "ncslam/core/noise_model.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ncslam {
namespace {

void CheckDim(int dim, const char* what) {
  if (dim < 1) {
    throw std::invalid_argument(std::string("NoiseModel::") + what + ": dimension " +
                                std::to_string(dim) + " (must be >= 1)");
  }
}

}  // namespace

NoiseModel::NoiseModel(Eigen::MatrixXd sqrt_information)
    : sqrt_information_(std::move(sqrt_information)) {
  const Eigen::MatrixXd off_diagonal =
      sqrt_information_ - Eigen::MatrixXd(sqrt_information_.diagonal().asDiagonal());
  is_diagonal_ = (off_diagonal.array() == 0.0).all();
  is_unit_ = is_diagonal_ && (sqrt_information_.diagonal().array() == 1.0).all();
}

NoiseModel NoiseModel::Unit(int dim) {
  CheckDim(dim, "Unit");
  return NoiseModel(Eigen::MatrixXd::Identity(dim, dim));
}

NoiseModel NoiseModel::Isotropic(int dim, double sigma) {
  CheckDim(dim, "Isotropic");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("NoiseModel::Isotropic: sigma " + std::to_string(sigma) +
                                " (must be positive and finite)");
  }
  return NoiseModel(Eigen::MatrixXd::Identity(dim, dim) / sigma);
}

NoiseModel NoiseModel::Diagonal(const Eigen::VectorXd& sigmas) {
  CheckDim(static_cast<int>(sigmas.size()), "Diagonal");
  for (int k = 0; k < sigmas.size(); ++k) {
    if (!(sigmas[k] > 0.0) || !std::isfinite(sigmas[k])) {
      throw std::invalid_argument("NoiseModel::Diagonal: sigma " + std::to_string(k) + " is " +
                                  std::to_string(sigmas[k]) + " (must be positive and finite)");
    }
  }
  return NoiseModel(Eigen::MatrixXd(sigmas.cwiseInverse().asDiagonal()));
}

NoiseModel NoiseModel::SqrtInformation(const Eigen::MatrixXd& L) {
  CheckDim(static_cast<int>(L.rows()), "SqrtInformation");
  if (L.rows() != L.cols()) {
    throw std::invalid_argument("NoiseModel::SqrtInformation: matrix is " +
                                std::to_string(L.rows()) + "x" + std::to_string(L.cols()) +
                                " (must be square)");
  }
  if (!L.allFinite()) {
    throw std::invalid_argument("NoiseModel::SqrtInformation: matrix has non-finite entries");
  }
  // Singular L would give the whitened residual a direction that weighs nothing: a rank-deficient
  // information matrix is a prior with infinite variance, which this model cannot represent.
  Eigen::FullPivLU<Eigen::MatrixXd> lu(L);
  if (!lu.isInvertible()) {
    throw std::invalid_argument("NoiseModel::SqrtInformation: matrix is singular (rank " +
                                std::to_string(lu.rank()) + " of " + std::to_string(L.rows()) +
                                ")");
  }
  return NoiseModel(L);
}

NoiseModel NoiseModel::Robust(const RobustKernel& kernel) const {
  if (kernel.type != RobustKernel::Type::kNone &&
      (!(kernel.width > 0.0) || !std::isfinite(kernel.width))) {
    throw std::invalid_argument("NoiseModel::Robust: kernel " + kernel.ToString() +
                                " (width must be positive and finite)");
  }
  NoiseModel robust = *this;
  robust.kernel_ = kernel;
  return robust;
}

Eigen::VectorXd NoiseModel::Whiten(const Eigen::VectorXd& r) const {
  if (r.size() != dim()) {
    throw std::invalid_argument("NoiseModel::Whiten: residual of size " + std::to_string(r.size()) +
                                " for a model of dimension " + std::to_string(dim()));
  }
  if (is_unit_) return r;
  return sqrt_information_ * r;
}

double NoiseModel::Loss(const Eigen::VectorXd& r) const {
  return kernel_.Evaluate(Whiten(r).squaredNorm());
}

std::string NoiseModel::ToString() const {
  std::ostringstream out;
  if (is_unit_) {
    out << "unit(" << dim() << ")";
  } else if (is_diagonal_) {
    out << "diagonal(sigmas";
    for (int k = 0; k < dim(); ++k) out << " " << 1.0 / sqrt_information_(k, k);
    out << ")";
  } else {
    out << "sqrt_information(" << dim() << "x" << dim() << ")";
  }
  if (kernel_.type != RobustKernel::Type::kNone) out << " + " << kernel_.ToString();
  return out.str();
}

}  // namespace ncslam
