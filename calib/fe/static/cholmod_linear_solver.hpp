// The static path's linear solver: an Eigen/CHOLMOD sparse Cholesky of the tangent, exposed to
// KINSOL as a custom SUNLinearSolver (SUNDIALS 6.4 user guide, "The SUNLinearSolver API":
// a generic object = ops table + content; KINSOL calls setup when it wants a new Jacobian and
// solve every Newton iteration).
//
// Why a custom solver: Debian's KINSOL offers SUNSparseMatrix + SUNLinSol_KLU, and KLU (made
// for circuit matrices) takes ~0.6 s per factorisation of the 7 350-dof tension_x tangent
// against ~0.1 s for CHOLMOD supernodal LLT (docs/design.md "What sets the speed").
//
// Why type SUNLINEARSOLVER_DIRECT with an empty shell SUNMatrix, not a matrix-free type:
// kinsol_ls.c (v6.4.1) rejects MATRIX_EMBEDDED solvers in KINSetLinearSolver, and any
// ITERATIVE / MATRIX_ITERATIVE type switches KINSOL to its inexact-Newton logic, where the
// Jacobian is refreshed by step length (sthrsh) and msbset / residual monitoring (modified
// Newton, the factorisation reuse we want) are disabled (kinsol.c KINSolInit, KINStop). A DIRECT
// solver needs a non-NULL SUNMatrix, so KINSOL gets a content-free shell whose only ops are
// getid / zero / destroy; the real matrix is an Eigen::SparseMatrix that we own, filled by our
// KINSOL Jacobian function (KINSetJacFn) and factorised in this solver's setup.
//
// Factorisation: the tangent of the F-bar hex + cables is symmetric (forces are the exact
// energy gradient). CholmodSupernodalLLT first; if CHOLMOD reports it not positive definite
// (a buckling / limit point, or stray FD noise on a nearly singular matrix), CHOLMOD's
// simplicial LDL^T of the same pattern (indefinite but nonsingular is fine for Newton).
// The symbolic analysis (AMD ordering, supernodes) is done once per pattern and reused by
// every numeric refactorisation (Eigen's analyzePattern / factorize split).
#pragma once

#include "calib/fe/static/static_solver.hpp"
#include "calib/fe/static/sundials_raii.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <memory>
#include <optional>

namespace calib::fe {

class CholmodLinearSolver {
 public:
  using SpMat = Eigen::SparseMatrix<double>;  // column-major, full symmetric pattern stored

  // `matrix` is read at every setup(); it must outlive this object and keep its pattern
  // (call pattern_changed() after changing it).
  CholmodLinearSolver(SUNContext ctx, const SpMat* matrix, StaticFactorization kind);
  CholmodLinearSolver(const CholmodLinearSolver&) = delete;
  CholmodLinearSolver& operator=(const CholmodLinearSolver&) = delete;

  SUNLinearSolver get() const { return ls_.get(); }
  // A content-free SUNMatrix for KINSetLinearSolver (see the header comment).
  SUNMatrix shell_matrix() const { return shell_.get(); }

  // Direct C++ use (also what the SUNLinearSolver ops call). factorize() returns false if the
  // matrix is singular for both LLT and LDLT.
  bool factorize();
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  void pattern_changed() { analysed_ = false; }
  bool factorized() const { return factorized_; }

  struct Stats {
    int symbolic = 0, numeric = 0, solves = 0;
    double symbolic_seconds = 0.0, numeric_seconds = 0.0, solve_seconds = 0.0;
    bool ldlt_fallback = false;  // the last factorisation used LDLT
    int ldlt_factorizations = 0;
  };
  const Stats& stats() const { return stats_; }

 private:
  static int op_setup(SUNLinearSolver S, SUNMatrix A);
  static int op_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol);
  static SUNLinearSolver_Type op_gettype(SUNLinearSolver S);
  static SUNLinearSolver_ID op_getid(SUNLinearSolver S);
  static int op_initialize(SUNLinearSolver S);
  static sunindextype op_lastflag(SUNLinearSolver S);
  static int op_free(SUNLinearSolver S);

  const SpMat* A_;
  StaticFactorization kind_;
  // Eigen's CHOLMOD wrappers each own a cholmod_common; unique_ptr so this class stays movable-free
  // but cheap to construct, and the LDLT is created only when first needed.
  std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>> llt_;
  std::unique_ptr<Eigen::CholmodSimplicialLDLT<SpMat, Eigen::Lower>> ldlt_;
  std::unique_ptr<Eigen::SimplicialLDLT<SpMat, Eigen::Lower>> eigen_ldlt_;
  bool analysed_ = false, ldlt_analysed_ = false, use_ldlt_ = false, factorized_ = false;
  long last_flag_ = 0;
  mutable Stats stats_;  // solve() counts its calls
  sundials::LinearSolver ls_;
  sundials::Matrix shell_;
};

}  // namespace calib::fe
