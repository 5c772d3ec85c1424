// One factorisation of a symmetric sparse matrix that also reports definiteness and inertia:
// CHOLMOD supernodal LL^T, else CHOLMOD simplicial LDL^T (no pivoting), else Eigen's SparseLU.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>
#include <cmath>
#include <memory>

#include "hot/core/dec.hpp"

namespace hot {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// CHOLMOD's simplicial LDL^T with access to D (the first entry of every column of the simplicial factor).
class CholmodInertiaLDLT : public Eigen::CholmodSimplicialLDLT<SpMat, Eigen::Lower> {
 public:
  // Number of negative pivots, or -1 when the factor is unusable (not LDL^T, zero or non-finite pivot).
  int negative_pivots() const {
    const cholmod_factor* L = this->m_cholmodFactor;
    if (!L || L->is_super || L->is_ll || L->xtype != CHOLMOD_REAL || L->itype != CHOLMOD_INT) return -1;
    const int* p = static_cast<const int*>(L->p);
    const double* x = static_cast<const double*>(L->x);
    int negative = 0;
    for (size_t j = 0; j < L->n; ++j) {
      const double dj = x[p[j]];
      if (!(dj != 0) || !std::isfinite(dj)) return -1;
      if (dj < 0) ++negative;
    }
    return negative;
  }
};

}  // namespace

struct SymmetricFactorization::Impl {
  std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>> llt;
  std::unique_ptr<CholmodInertiaLDLT> ldlt;
  std::unique_ptr<Eigen::SparseLU<SpMat>> lu;
};

SymmetricFactorization::SymmetricFactorization(const SpMat& A, bool allow_lu) : impl_(std::make_unique<Impl>()) {
  size_ = A.rows();
  if (size_ == 0) {
    ok_ = spd_ = true;
    negative_pivots_ = 0;
    method_ = "cholmod-llt";
    return;
  }
  impl_->llt = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>>();
  impl_->llt->cholmod().print = 0;  // "not positive definite" is an answer here, not a warning
  impl_->llt->compute(A);
  if (impl_->llt->info() == Eigen::Success) {
    ok_ = spd_ = true;
    negative_pivots_ = 0;
    method_ = "cholmod-llt";
    return;
  }
  impl_->llt.reset();
  impl_->ldlt = std::make_unique<CholmodInertiaLDLT>();
  impl_->ldlt->cholmod().print = 0;
  impl_->ldlt->compute(A);
  if (impl_->ldlt->info() == Eigen::Success) {
    negative_pivots_ = impl_->ldlt->negative_pivots();
    if (negative_pivots_ >= 0) {
      ok_ = true;
      method_ = "cholmod-ldlt";
      return;
    }
  }
  impl_->ldlt.reset();
  negative_pivots_ = -1;
  method_ = "sparse-lu";
  if (!allow_lu) return;
  impl_->lu = std::make_unique<Eigen::SparseLU<SpMat>>();
  impl_->lu->analyzePattern(A);
  impl_->lu->factorize(A);
  ok_ = impl_->lu->info() == Eigen::Success;
}

SymmetricFactorization::~SymmetricFactorization() = default;

Eigen::VectorXd SymmetricFactorization::solve(const Eigen::VectorXd& b) const {
  if (size_ == 0) return Eigen::VectorXd();
  if (impl_->llt) return impl_->llt->solve(b);
  if (impl_->ldlt) return impl_->ldlt->solve(b);
  if (impl_->lu && ok_) return impl_->lu->solve(b);
  return Eigen::VectorXd::Constant(b.size(), NAN);
}

}  // namespace hot
