// The homogeneous compression path of a block (or any hex mesh) between frictionless platens and
// the stability of its tangent along it (docs/prism-bifurcation.md). Shared by the default-suite
// test (bifurcation_test.cpp) and the table executable (prism_bifurcation.cpp).
//
// Frictionless platens = only the normal (z) DOF of the nodes on z = 0 and z = H constrained.
// The in-plane rigid motions (x, y translation and rotation about z) are then free: they are held
// by a statically determinate 3-2-1 support (node P nearest the axis: x and y; node Q farthest
// from P in x: y), which carries no load at equilibrium and leaves the inertia of the tangent on
// the deformation modes unchanged (a rigid motion r is in the kernel of the free tangent at an
// equilibrium with only z reactions, so K on {pins = 0} has the inertia of K on the quotient).
//
// The homogeneous state x = c + l2 (X - c) in-plane, z = lambda Z (lambda = 1 - strain, l2 the
// free lateral stretch of the law, models/homogeneous.hpp) is an exact discrete equilibrium of the
// F-bar hex mesh: every element has the same F (F_bar = F), the interior nodal forces cancel and
// the lateral faces are traction free. equilibrium_residual() checks that.
#pragma once

#include "calib/fe/hex8_stiffness.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/static/static_system.hpp"
#include "calib/fe/static/tangent_spectrum.hpp"
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

namespace calib::fe::test {

// C10 0.8, C01 3.1 MPa, nu 0.495, split form (the user's case of docs/prism-bifurcation.md).
inline models::MooneyRivlinSplit<double> bifurcation_law() {
  return models::MooneyRivlinSplit<double>::from_nu(0.8, 3.1, 0.495);
}

class HomogeneousCompression {
 public:
  // `model` holds one HexSet (built by the caller, initialised or not) and no BCs; bottom / top:
  // the nodes on z = 0 and z = H.
  HomogeneousCompression(Model& model, const NodeSet& bottom, const NodeSet& top, double H,
                         const models::MooneyRivlinSplit<double>& law)
      : model_(model), law_(law), H_(H) {
    sys_ = std::make_unique<StaticSystem>(model_, StaticOptions{});
    const auto& X = sys_->x0();
    for (Index i : bottom) sys_->set_constrained(sys_->dof(i, 2), true);
    for (Index i : top) sys_->set_constrained(sys_->dof(i, 2), true);
    double cx = 0, cy = 0;
    for (Index i : bottom) cx += X[0][i], cy += X[1][i];
    cx /= static_cast<double>(bottom.size()), cy /= static_cast<double>(bottom.size());
    Index P = bottom.front(), Q = bottom.front();
    double best = std::numeric_limits<double>::infinity(), far = -1;
    for (Index i : bottom) {
      const double d = std::hypot(X[0][i] - cx, X[1][i] - cy);
      if (d < best) best = d, P = i;
    }
    for (Index i : bottom) {
      const double d = std::abs(X[0][i] - X[0][P]);
      if (d > far) far = d, Q = i;
    }
    c_ = {X[0][P], X[1][P]};
    pins_ = {sys_->dof(P, 0), sys_->dof(P, 1), sys_->dof(Q, 1)};
    for (long k : pins_) sys_->set_constrained(k, true);
  }

  StaticSystem& system() { return *sys_; }
  double height() const { return H_; }

  // Lateral stretch and nominal stress (MPa, compression positive) of the law at `strain`.
  models::HomogeneousState<double> closed_form(double strain) const {
    return models::homogeneous_compressible(models::Mode::uniaxial, law_, 1.0 - strain);
  }

  Eigen::VectorXd displacement(double strain) const {
    const double lam = 1.0 - strain, l2 = closed_form(strain).l2;
    const auto& X = sys_->x0();
    Eigen::VectorXd u(sys_->size());
    for (long k = 0; k < sys_->size(); k += 3) {
      const Index i = sys_->node_of_dof(k);
      u[k] = (l2 - 1.0) * (X[0][i] - c_[0]);
      u[k + 1] = (l2 - 1.0) * (X[1][i] - c_[1]);
      u[k + 2] = (lam - 1.0) * X[2][i];
    }
    return u;
  }

  // max |net force| on free DOFs / max |net force| on constrained DOFs at the homogeneous state.
  double equilibrium_residual(double strain) {
    Eigen::VectorXd g;
    if (!sys_->net_force(displacement(strain), g)) return std::numeric_limits<double>::infinity();
    double gf = 0, gc = 0;
    for (long k = 0; k < g.size(); ++k)
      (sys_->constrained()[k] ? gc : gf) =
          std::max(sys_->constrained()[k] ? gc : gf, std::abs(g[k]));
    return gc > 0 ? gf / gc : gf;
  }

  // Nominal stress from the platen reaction (sum of the z net forces on the top face / A0).
  double reaction_stress(double strain, const NodeSet& top, double area0) {
    Eigen::VectorXd g;
    sys_->net_force(displacement(strain), g);
    double f = 0;
    for (Index i : top) f += g[sys_->dof(i, 2)];
    return f / area0;
  }

  // Inertia of the free tangent at `strain` (std::nullopt: LDLT failed).
  std::optional<Inertia> inertia(double strain) {
    if (!sys_->assemble_tangent(displacement(strain))) return std::nullopt;
    std::vector<long> dofs;
    return sylvester_inertia(free_block(*sys_, dofs));
  }

  TangentStability stability(double strain, int count) {
    return tangent_stability(*sys_, displacement(strain), {.count = count});
  }

  // Whether the free tangent at `strain` is positive definite (CHOLMOD supernodal Cholesky).
  bool positive_definite(double strain) {
    if (!sys_->assemble_tangent(displacement(strain))) return false;
    std::vector<long> dofs;
    return is_positive_definite(free_block(*sys_, dofs));
  }

  // First strain in [lo, hi] at which the free tangent is no longer positive definite, by
  // bisection to `tol` (requires definiteness at lo and not at hi; NaN otherwise).
  double critical_strain(double lo, double hi, double tol) {
    if (!positive_definite(lo) || positive_definite(hi))
      return std::numeric_limits<double>::quiet_NaN();
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      (positive_definite(mid) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

 private:
  Model& model_;
  models::MooneyRivlinSplit<double> law_;
  double H_;
  std::unique_ptr<StaticSystem> sys_;
  std::array<double, 2> c_{};
  std::vector<long> pins_;
};

// Bulk (lattice) stability of the element: an infinite periodic mesh of identical hx x hy x hz
// hexes, all at the homogeneous state of `strain`. A displacement Bloch wave
// u_node = a exp(i k . X_node) has the energy a^H K(k) a with the 3 x 3 Hermitian
//   K(k) = sum_{a,b} K^e_ab exp(i k . (X_b - X_a))   (K^e: the element tangent, hex8_stiffness.hpp)
// per element, so the lattice is stable iff K(k) is positive definite for every k of the
// Brillouin zone |k_d h_d| <= pi (k = 0 is the rigid translation). Returns the smallest
// eigenvalue of K(k) over a grid of n^3 wave vectors (k_d h_d = pi j / n, j = 0..n, k != 0;
// symmetric, so one octant suffices) and the wave vector where it is attained.
// It involves one element and no assembly, inertia or eigen solver: an independent reference
// for the assembled prism's tangent.
struct LatticeStability {
  double min_eigenvalue = 0.0;  // N/mm, the smallest over the grid
  std::array<double, 3> kh{};   // k_d h_d where it is attained
};
inline LatticeStability lattice_stability(const models::MooneyRivlinSplit<double>& law, double hx,
                                          double hy, double hz, double strain, int n = 8) {
  const double lam = 1.0 - strain,
               l2 = models::homogeneous_compressible(models::Mode::uniaxial, law, lam).l2;
  // LS-DYNA node order: bottom face counter-clockwise, then top (hex8.hpp).
  const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  HexCoords X{}, x{};
  const double h[3] = {hx, hy, hz}, st[3] = {l2, l2, lam};
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) X[a][d] = corner[a][d] * h[d], x[a][d] = st[d] * X[a][d];
  HexMatrix K{};
  const RubberLaw rl = law;
  if (!hex_element_stiffness(rl, X, x, K)) return {std::numeric_limits<double>::quiet_NaN(), {}};
  LatticeStability best{std::numeric_limits<double>::infinity(), {}};
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int l = 0; l <= n; ++l) {
        if (i == 0 && j == 0 && l == 0) continue;
        const double kh[3] = {std::numbers::pi * i / n, std::numbers::pi * j / n,
                              std::numbers::pi * l / n};
        Eigen::Matrix3cd Kk = Eigen::Matrix3cd::Zero();
        for (int a = 0; a < 8; ++a)
          for (int b = 0; b < 8; ++b) {
            double ph = 0;
            for (int d = 0; d < 3; ++d) ph += kh[d] * (corner[b][d] - corner[a][d]);
            const std::complex<double> e = std::polar(1.0, ph);
            for (int p = 0; p < 3; ++p)
              for (int q = 0; q < 3; ++q) Kk(p, q) += K[(3 * a + p) * 24 + 3 * b + q] * e;
          }
        const double ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3cd>(0.5 * (Kk + Kk.adjoint()))
                              .eigenvalues()[0];
        if (ev < best.min_eigenvalue) best = {ev, {kh[0], kh[1], kh[2]}};
      }
  return best;
}

// First strain in [lo, hi] at which lattice_stability() turns negative, by bisection to `tol`.
inline double lattice_critical_strain(const models::MooneyRivlinSplit<double>& law, double hx,
                                      double hy, double hz, double lo, double hi, double tol,
                                      int n = 8) {
  auto neg = [&](double e) { return lattice_stability(law, hx, hy, hz, e, n).min_eigenvalue < 0; };
  if (neg(lo) || !neg(hi)) return std::numeric_limits<double>::quiet_NaN();
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (neg(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace calib::fe::test
