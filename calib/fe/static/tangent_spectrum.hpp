// Stability of an equilibrium state of the static path: the inertia (counts of negative and
// positive eigenvalues) and the lowest eigenpairs of the free-free block of the tangent.
//
// An equilibrium on the static path is stable while the tangent of the free DOFs is positive
// definite; where its lowest eigenvalue crosses zero the path bifurcates (or has a limit point),
// and past it the state is a saddle of the energy that an explicit run leaves along the
// crossing mode (docs/prism-bifurcation.md). Two tools:
//
//   sylvester_inertia(A)   Sylvester's law of inertia: A = P^T L D L^T P (Eigen::SimplicialLDLT,
//       AMD ordering, no pivoting) has the inertia of D. No pivoting is safe where A is near
//       definite (the use here: a tangent that lost one or a few eigenvalues); a zero pivot makes
//       the factorisation fail, reported as std::nullopt (shift and retry).
//   lowest_eigenpairs(A, w, ...)   the algebraically lowest eigenpairs of A phi = lambda W phi,
//       W = diag(w) (w > 0; empty: identity), by shift-invert subspace iteration with
//       Rayleigh-Ritz (Saad, "Numerical methods for large eigenvalue problems", 2nd ed., ch. 5
//       and 4.2): the shift sigma is moved below the lowest eigenvalue until CHOLMOD's
//       supernodal Cholesky of A - sigma W succeeds (positive definite), then
//       B = (A - sigma W)^-1 W is iterated on a block of count + 4 vectors, so that repeated
//       eigenvalues (the two buckling directions of a square prism) come out as a pair.
//   tangent_stability(sys, u)   both on the free block of StaticSystem's exact tangent at u,
//       weighted by the lumped nodal masses: the eigenvalues are omega^2 (rad^2/ms^2 in the
//       model's mm, ms, g units), the squared frequencies of small oscillations about the state,
//       and the modes are the shapes an explicit run would amplify once omega^2 < 0.
//
// Example:
//   StaticSystem sys(model, {});
//   const auto st = tangent_stability(sys, sys.current_displacement(), {.count = 2});
//   if (st.inertia.negative > 0) { /* the state is unstable; st.modes[0] is the worst mode */ }
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <optional>
#include <vector>

namespace calib::fe {

class StaticSystem;

struct Inertia {
  long negative = 0, zero = 0, positive = 0;
};

// Inertia of the symmetric matrix A (both triangles stored or only the lower one: the lower is
// read). A pivot |d| <= zero_tol * max |d| counts as zero. std::nullopt if the factorisation fails.
std::optional<Inertia> sylvester_inertia(const Eigen::SparseMatrix<double>& A,
                                         double zero_tol = 1e-13);

// Whether the symmetric A (lower triangle read) is positive definite: CHOLMOD's supernodal
// Cholesky succeeds (every pivot > 0). Several times faster than the simplicial LDLT of
// sylvester_inertia() on a specimen tangent, for a yes/no guard or a bisection on the critical
// load.
bool is_positive_definite(const Eigen::SparseMatrix<double>& A);

struct SpectrumOptions {
  int count = 1;             // lowest eigenpairs wanted
  int max_iterations = 200;  // subspace iterations
  double tol = 1e-9;         // relative residual ||A x - lambda W x|| / (|lambda - sigma| ||W x||)
};

struct Spectrum {
  Inertia inertia;                       // of A itself (shift 0)
  std::vector<double> values;            // lowest `count`, ascending
  std::vector<Eigen::VectorXd> vectors;  // W-normalised: x^T W x = 1
  double shift = 0.0;                    // sigma used
  int iterations = 0;
  double max_residual = 0.0;  // of the returned pairs, in the measure of `tol`
  bool converged = false;
};

// Lowest eigenpairs of A phi = lambda diag(w) phi. Throws std::runtime_error if A (or a shifted
// copy) cannot be factorised at all.
Spectrum lowest_eigenpairs(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& w,
                           const SpectrumOptions& opt = {});

// The free-free block of the tangent in sys.matrix() (constrained rows and columns dropped);
// `dofs` receives the system DOF of each row.
Eigen::SparseMatrix<double> free_block(const StaticSystem& sys, std::vector<long>& dofs);

struct TangentStability {
  Inertia inertia;             // of the free block
  std::vector<double> omega2;  // lowest eigenvalues of K_ff phi = omega^2 M_ff phi, ascending
  std::vector<Eigen::VectorXd>
      modes;  // system-sized (sys.size()), zero on constrained DOFs, M-normalised
  long free_dofs = 0;
  bool converged = false;
};

// Assembles the tangent at u with the system's current constrained set (sys.constrained()) and
// returns its inertia and `opt.count` lowest mass-weighted eigenpairs (lumped masses of
// model().nodes().m; a node without mass gets the mean). Throws SimulationFailure if the state is
// invalid (inverted element).
TangentStability tangent_stability(StaticSystem& sys, const Eigen::VectorXd& u,
                                   const SpectrumOptions& opt = {});

}  // namespace calib::fe
