// Condition numbers of symmetric sparse matrices with Spectra (Lanczos, shift-invert at 0).
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "hot/core/dec.hpp"

namespace hot {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

void finish(ConditionNumber& c) {
  const double top = std::abs(c.lambda_max), bottom = std::abs(c.lambda_min);
  c.kappa = bottom > 0 ? top / bottom : std::numeric_limits<double>::infinity();
  if (c.lambda_max < 0 || c.lambda_min < 0 || c.negative_eigenvalues > 0) c.indefinite = true;
}

// The operator y = A^{-1} x for Spectra's shift-invert mode at sigma = 0, from ONE factorisation that also
// gives the inertia (SymmetricFactorization without LU), else Spectra's own SparseSymShiftSolve (SparseLU).
class ZeroShiftSolve {
 public:
  using Scalar = double;
  explicit ZeroShiftSolve(const SpMat& A) : n_(A.rows()), fac_(A, false) {
    if (fac_.ok()) return;
    lu_ = std::make_unique<Spectra::SparseSymShiftSolve<double>>(A);
    lu_->set_shift(0.0);  // throws std::invalid_argument when A is singular
  }
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double sigma) {
    if (sigma != 0) throw std::invalid_argument("ZeroShiftSolve: only sigma = 0");
  }
  void perform_op(const double* x_in, double* y_out) const {
    if (lu_) {
      lu_->perform_op(x_in, y_out);
      return;
    }
    Eigen::Map<Eigen::VectorXd>(y_out, n_) = fac_.solve(Eigen::Map<const Eigen::VectorXd>(x_in, n_));
  }
  int negative_eigenvalues() const { return lu_ ? -1 : fac_.negative_pivots(); }

 private:
  Eigen::Index n_;
  SymmetricFactorization fac_;
  std::unique_ptr<Spectra::SparseSymShiftSolve<double>> lu_;
};

}  // namespace

ConditionNumber condition_number(const SpMat& A, const ConditionOptions& options) {
  ConditionNumber c;
  const int n = int(A.rows());
  c.size = n;
  if (n == 0) {
    c.kappa = 1;
    c.method = "dense";
    return c;
  }
  if (n < std::max(options.dense_below, 3)) {
    c.method = "dense";
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(A), Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& ev = es.eigenvalues();
    Eigen::Index imax, imin;
    ev.cwiseAbs().maxCoeff(&imax);
    ev.cwiseAbs().minCoeff(&imin);
    c.lambda_max = ev(imax);
    c.lambda_min = ev(imin);
    c.negative_eigenvalues = int((ev.array() < 0).count());
    finish(c);
    return c;
  }
  c.method = "spectra";
  const int nev = 1;
  const int ncv = std::clamp(options.ncv, 2 * nev + 1, n);
  {
    Spectra::SparseSymMatProd<double> op(A);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, nev, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance);
    if (eigs.info() == Spectra::CompInfo::Successful && eigs.eigenvalues().size() > 0) {
      c.lambda_max = eigs.eigenvalues()(0);
    } else {
      c.converged = false;
      c.lambda_max = NAN;
    }
  }
  try {
    ZeroShiftSolve op(A);
    c.negative_eigenvalues = op.negative_eigenvalues();
    Spectra::SymEigsShiftSolver<ZeroShiftSolve> eigs(op, nev, ncv, 0.0);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance);
    if (eigs.info() == Spectra::CompInfo::Successful && eigs.eigenvalues().size() > 0) {
      c.lambda_min = eigs.eigenvalues()(0);
    } else {
      c.converged = false;
      c.lambda_min = NAN;
    }
  } catch (const std::exception&) {
    // No factorisation of A - 0 I (singular A), or the Lanczos iteration broke down on a numerically
    // singular one (Spectra throws when its tridiagonal eigen-decomposition fails).
    c.lambda_min = 0;
  }
  finish(c);
  if (!c.converged) c.kappa = NAN;
  return c;
}

ConditionNumber primal_laplacian_condition(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                           const ConditionOptions& options) {
  return condition_number(primal_dirichlet_system(mesh, cx, geom, {}, {}).A, options);
}

ConditionNumber dual_laplacian_condition(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                         const ConditionOptions& options) {
  return condition_number(dual_dirichlet_system(mesh, cx, geom, {}, {}).A, options);
}

}  // namespace hot
