#include "calib/fe/static/tangent_spectrum.hpp"

#include "calib/fe/failure.hpp"
#include "calib/fe/static/static_system.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace calib::fe {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Ldlt = Eigen::SimplicialLDLT<SpMat, Eigen::Lower>;

Inertia inertia_of(const Eigen::VectorXd& d, double zero_tol) {
  Inertia in;
  const double big = d.size() > 0 ? d.cwiseAbs().maxCoeff() : 0.0;
  for (long k = 0; k < d.size(); ++k) {
    if (std::abs(d[k]) <= zero_tol * big)
      ++in.zero;
    else if (d[k] < 0)
      ++in.negative;
    else
      ++in.positive;
  }
  return in;
}

// A - sigma I (A already weighted), lower triangle only.
SpMat shifted(const SpMat& A, double sigma) {
  SpMat S = A;
  for (long j = 0; j < S.outerSize(); ++j) S.coeffRef(j, j) -= sigma;
  return S;
}

}  // namespace

std::optional<Inertia> sylvester_inertia(const SpMat& A, double zero_tol) {
  Ldlt f(A);
  if (f.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd d = f.vectorD();
  if (!d.allFinite()) return std::nullopt;
  return inertia_of(d, zero_tol);
}

bool is_positive_definite(const SpMat& A) {
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> llt;
  llt.cholmod().print = 0;  // "not positive definite" is an answer here, not a warning
  llt.cholmod().quick_return_if_not_posdef = 1;
  llt.compute(A);
  return llt.info() == Eigen::Success;
}

Spectrum lowest_eigenpairs(const SpMat& A0, const Eigen::VectorXd& w, const SpectrumOptions& opt) {
  const long n = A0.rows();
  if (A0.cols() != n || (w.size() != 0 && w.size() != n))
    throw std::invalid_argument("lowest_eigenpairs: size mismatch");
  if (n == 0) return {};
  // Symmetric scaling A = W^-1/2 A0 W^-1/2: same inertia, standard problem (A x = lambda x,
  // phi = W^-1/2 x).
  Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
  if (w.size() == n) {
    if (!(w.minCoeff() > 0))
      throw std::invalid_argument("lowest_eigenpairs: weights must be positive");
    s = w.cwiseSqrt().cwiseInverse();
  }
  SpMat A = s.asDiagonal() * SpMat(A0.selfadjointView<Eigen::Lower>()) * s.asDiagonal();
  A.makeCompressed();

  Spectrum out;
  const auto in0 = sylvester_inertia(A);
  double diag_mean = 0.0;
  for (long j = 0; j < n; ++j) diag_mean += std::abs(A.coeff(j, j));
  diag_mean /= static_cast<double>(n);
  if (!(diag_mean > 0)) diag_mean = 1.0;

  // Shift below the lowest eigenvalue: A - sigma I positive definite (no negative pivot). Start
  // a little below zero (the lowest eigenvalue of a stable tangent is small against the mean
  // diagonal) and move down geometrically.
  double sigma = -1e-4 * diag_mean;
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> fac;
  fac.cholmod().print = 0;
  fac.cholmod().quick_return_if_not_posdef = 1;
  fac.analyzePattern(A);
  for (int k = 0;; ++k) {
    fac.factorize(shifted(A, sigma));  // succeeds iff A - sigma I is positive definite
    if (fac.info() == Eigen::Success) break;
    if (k == 60) throw std::runtime_error("lowest_eigenpairs: no shift below the spectrum found");
    sigma *= 4.0;
  }
  out.inertia = in0.value_or(Inertia{});
  out.shift = sigma;

  // Subspace iteration on B = (A - sigma I)^-1 (largest eigenvalues theta = 1 / (lambda - sigma)).
  const int want = std::max(1, std::min<int>(opt.count, static_cast<int>(n)));
  const int p = std::min<int>(static_cast<int>(n), want + 4);
  std::mt19937 rng(12345);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd Q(n, p), Z(n, p);
  for (long i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) Q(i, j) = nd(rng);
  Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Q).householderQ() * Eigen::MatrixXd::Identity(n, p);
  Eigen::VectorXd theta;
  Eigen::MatrixXd X;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    Z = fac.solve(Q);
    Eigen::MatrixXd H = Q.transpose() * Z;
    H = 0.5 * (H + H.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
    // Descending theta.
    theta = es.eigenvalues().reverse();
    const Eigen::MatrixXd S = es.eigenvectors().rowwise().reverse();
    X = Q * S;
    const Eigen::MatrixXd ZS = Z * S;
    double worst = 0.0;
    for (int j = 0; j < want; ++j)
      worst = std::max(worst, (ZS.col(j) - theta[j] * X.col(j)).norm() / std::abs(theta[j]));
    out.iterations = it;
    out.max_residual = worst;
    if (worst <= opt.tol) {
      out.converged = true;
      break;
    }
    Q = Eigen::HouseholderQR<Eigen::MatrixXd>(ZS).householderQ() * Eigen::MatrixXd::Identity(n, p);
  }
  for (int j = 0; j < want; ++j) {
    out.values.push_back(sigma + 1.0 / theta[j]);
    Eigen::VectorXd phi = s.cwiseProduct(X.col(j));  // W^-1/2 x: phi^T W phi = x^T x = 1
    phi /= std::sqrt(phi.dot((w.size() == n ? w : Eigen::VectorXd::Ones(n)).cwiseProduct(phi)));
    out.vectors.push_back(std::move(phi));
  }
  return out;
}

SpMat free_block(const StaticSystem& sys, std::vector<long>& dofs) {
  const long N = sys.size();
  std::vector<long> row(N, -1);
  dofs.clear();
  for (long k = 0; k < N; ++k)
    if (!sys.constrained()[k]) {
      row[k] = static_cast<long>(dofs.size());
      dofs.push_back(k);
    }
  const SpMat& K = sys.matrix();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(K.nonZeros());
  for (long j = 0; j < K.outerSize(); ++j) {
    if (row[j] < 0) continue;
    for (SpMat::InnerIterator it(K, j); it; ++it)
      if (row[it.row()] >= row[j])
        t.emplace_back(row[it.row()], row[j], it.value());  // lower triangle
  }
  SpMat F(static_cast<long>(dofs.size()), static_cast<long>(dofs.size()));
  F.setFromTriplets(t.begin(), t.end());
  return F;
}

TangentStability tangent_stability(StaticSystem& sys, const Eigen::VectorXd& u,
                                   const SpectrumOptions& opt) {
  if (!sys.assemble_tangent(u))
    throw SimulationFailure(
        SimulationFailure::Kind::setup, "tangent_stability", -1, 0.0,
        "tangent_stability: invalid state (inverted element or non-finite tangent)");
  std::vector<long> dofs;
  const SpMat K = free_block(sys, dofs);
  const auto& m = sys.model().nodes().m;
  double mean = 0.0;
  long cnt = 0;
  for (double v : m)
    if (v > 0) mean += v, ++cnt;
  mean = cnt > 0 ? mean / cnt : 1.0;
  Eigen::VectorXd w(static_cast<long>(dofs.size()));
  for (std::size_t r = 0; r < dofs.size(); ++r) {
    const double mi = m.empty() ? 0.0 : m[sys.node_of_dof(dofs[r])];
    w[static_cast<long>(r)] = mi > 0 ? mi : mean;
  }
  const Spectrum sp = lowest_eigenpairs(K, w, opt);
  TangentStability st;
  st.inertia = sp.inertia;
  st.omega2 = sp.values;
  st.free_dofs = static_cast<long>(dofs.size());
  st.converged = sp.converged;
  for (const auto& v : sp.vectors) {
    Eigen::VectorXd full = Eigen::VectorXd::Zero(sys.size());
    for (std::size_t r = 0; r < dofs.size(); ++r) full[dofs[r]] = v[static_cast<long>(r)];
    st.modes.push_back(std::move(full));
  }
  return st;
}

}  // namespace calib::fe
