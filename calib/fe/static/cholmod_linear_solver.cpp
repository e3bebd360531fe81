#include "calib/fe/static/cholmod_linear_solver.hpp"

#include <chrono>

namespace calib::fe {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

CholmodLinearSolver* self(SUNLinearSolver S) {
  return static_cast<CholmodLinearSolver*>(S->content);
}

// Shell SUNMatrix ops: KINSOL's DIRECT path calls SUNMatZero before the Jacobian function
// (kinsol_ls.c kinLsSetup) and SUNMatGetID in kinLsInitialize; nothing else touches it.
SUNMatrix_ID shell_getid(SUNMatrix) { return SUNMATRIX_CUSTOM; }
int shell_zero(SUNMatrix) { return 0; }
void shell_destroy(SUNMatrix A) { SUNMatFreeEmpty(A); }
}  // namespace

CholmodLinearSolver::CholmodLinearSolver(SUNContext ctx, const SpMat* matrix,
                                         StaticFactorization kind)
    : A_(matrix), kind_(kind) {
  // SUNLinSolNewEmpty allocates the generic object and a zeroed ops table (SUNLinearSolver API:
  // "implementing a custom SUNLinearSolver"); content points back at this C++ object, which is
  // neither copyable nor movable, so the pointer stays valid for the object's life.
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw std::runtime_error("SUNLinSolNewEmpty failed");
  ls_.reset(S);
  S->content = this;
  S->ops->gettype = op_gettype;
  S->ops->getid = op_getid;
  S->ops->initialize = op_initialize;
  S->ops->setup = op_setup;
  S->ops->solve = op_solve;
  S->ops->lastflag = op_lastflag;
  S->ops->free = op_free;

  SUNMatrix M = SUNMatNewEmpty(ctx);
  if (!M) throw std::runtime_error("SUNMatNewEmpty failed");
  shell_.reset(M);
  M->ops->getid = shell_getid;
  M->ops->zero = shell_zero;
  M->ops->destroy = shell_destroy;
}

namespace {
// Fill-reducing ordering: METIS nested dissection and AMD both, CHOLMOD keeping the one with
// the least fill (cholmod_common nmethods / method[], CHOLMOD user guide, cholmod_analyze).
// CHOLMOD's default (nmethods = 0) stops at AMD unless its fill is extreme; on the specimen
// tangents METIS gives 16-30 % less fill and 1.5-1.9x faster numeric factorisations
// (tests/fe_static/bench_tangent.cpp: tension_x 148 -> 98 ms, tension_y 181 -> 100 ms,
// prism 107 -> 55 ms CPU). The analysis is done once per pattern, so its extra cost
// (~20 ms) does not matter.
void order_for_fill(cholmod_common& c) {
  c.nmethods = 2;
  c.method[0].ordering = CHOLMOD_METIS;
  c.method[1].ordering = CHOLMOD_AMD;
  c.postorder = 1;
}
}  // namespace

bool CholmodLinearSolver::factorize() {
  factorized_ = false;
  if (kind_ == StaticFactorization::simplicial_ldlt) {
    if (!eigen_ldlt_) eigen_ldlt_ = std::make_unique<Eigen::SimplicialLDLT<SpMat, Eigen::Lower>>();
    if (!analysed_) {
      const auto t0 = Clock::now();
      eigen_ldlt_->analyzePattern(*A_);
      stats_.symbolic_seconds += seconds_since(t0);
      ++stats_.symbolic;
      analysed_ = true;
    }
    const auto t0 = Clock::now();
    eigen_ldlt_->factorize(*A_);
    stats_.numeric_seconds += seconds_since(t0);
    ++stats_.numeric;
    factorized_ = eigen_ldlt_->info() == Eigen::Success;
    return factorized_;
  }

  if (!llt_) {
    llt_ = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>>();
    // "not positive definite" is an expected outcome here (we fall back to LDLT), not a
    // warning for stderr (cholmod_common.print: 0 = print nothing).
    llt_->cholmod().print = 0;
    order_for_fill(llt_->cholmod());
  }
  if (!analysed_) {
    const auto t0 = Clock::now();
    llt_->analyzePattern(*A_);
    stats_.symbolic_seconds += seconds_since(t0);
    ++stats_.symbolic;
    analysed_ = true;
    ldlt_analysed_ = false;
  }
  {
    const auto t0 = Clock::now();
    llt_->factorize(*A_);
    stats_.numeric_seconds += seconds_since(t0);
    ++stats_.numeric;
  }
  if (llt_->info() == Eigen::Success) {
    use_ldlt_ = false;
    stats_.ldlt_fallback = false;
    factorized_ = true;
    return true;
  }
  // Not positive definite: CHOLMOD simplicial LDL^T (its own symbolic analysis, also kept).
  if (!ldlt_) {
    ldlt_ = std::make_unique<Eigen::CholmodSimplicialLDLT<SpMat, Eigen::Lower>>();
    ldlt_->cholmod().print = 0;
    order_for_fill(ldlt_->cholmod());
  }
  if (!ldlt_analysed_) {
    const auto t0 = Clock::now();
    ldlt_->analyzePattern(*A_);
    stats_.symbolic_seconds += seconds_since(t0);
    ++stats_.symbolic;
    ldlt_analysed_ = true;
  }
  const auto t0 = Clock::now();
  ldlt_->factorize(*A_);
  stats_.numeric_seconds += seconds_since(t0);
  ++stats_.numeric;
  ++stats_.ldlt_factorizations;
  use_ldlt_ = true;
  stats_.ldlt_fallback = true;
  factorized_ = ldlt_->info() == Eigen::Success;
  return factorized_;
}

bool CholmodLinearSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  if (!factorized_) return false;
  const auto t0 = Clock::now();
  if (kind_ == StaticFactorization::simplicial_ldlt)
    x = eigen_ldlt_->solve(b);
  else if (use_ldlt_)
    x = ldlt_->solve(b);
  else
    x = llt_->solve(b);
  stats_.solve_seconds += seconds_since(t0);
  ++stats_.solves;
  return x.allFinite();
}

// --- SUNLinearSolver ops (SUNDIALS 6.4 SUNLinearSolver API, return codes SUNLS_*) ---------
SUNLinearSolver_Type CholmodLinearSolver::op_gettype(SUNLinearSolver) {
  return SUNLINEARSOLVER_DIRECT;
}
SUNLinearSolver_ID CholmodLinearSolver::op_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int CholmodLinearSolver::op_initialize(SUNLinearSolver S) {
  self(S)->last_flag_ = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
sunindextype CholmodLinearSolver::op_lastflag(SUNLinearSolver S) { return self(S)->last_flag_; }

int CholmodLinearSolver::op_setup(SUNLinearSolver S, SUNMatrix) {
  // A singular tangent is "recoverable" for KINSOL's purposes only in the sense that the load
  // step will be cut by our driver; report a package failure so KINSOL stops this solve.
  CholmodLinearSolver* s = self(S);
  s->last_flag_ = s->factorize() ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;
  return static_cast<int>(s->last_flag_);
}

int CholmodLinearSolver::op_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  // Direct solve: KINSOL's tolerance argument is meaningless here (kinLsSolve passes it to
  // every solver type).
  CholmodLinearSolver* s = self(S);
  const long n = N_VGetLength(b);
  Eigen::Map<const Eigen::VectorXd> bb(N_VGetArrayPointer(b), n);
  Eigen::VectorXd xx;
  if (!s->solve(bb, xx)) {
    s->last_flag_ = SUNLS_PACKAGE_FAIL_REC;
    return SUNLS_PACKAGE_FAIL_REC;
  }
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) = xx;
  s->last_flag_ = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int CholmodLinearSolver::op_free(SUNLinearSolver S) {
  // The content is the owning C++ object (not malloc'ed): free only the generic shell.
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace calib::fe
