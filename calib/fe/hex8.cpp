// The F-bar / mean-dilatation hex kernel (docs/theory.md 4.5, 6.3, 6.4).
//
// Internal force, derived as the exact gradient of Pi = sum_g w detJ0 W(C_bar_g) with
// F_bar = alpha F, alpha = (theta/J)^(1/3), theta = v / V0 (de Souza Neto et al. 1996):
//   delta F_bar = alpha [delta F + (1/3)(delta theta/theta - F^-T : delta F) F],
//   delta v     = sum_g w detJ0 cof(F_g) : delta F_g,       cof(F) = J F^-T,
// so with s_g = S_bar : C_bar (= tr tau_bar, Kirchhoff) and p_bar = sum_g w detJ0 s_g / (3 v):
//   P_eff,g = alpha^2 F S_bar - s_g / (3 J_g) cof(F_g) + p_bar cof(F_g),
//   f_a     = sum_g w detJ0 P_eff,g grad0 N_a(xi_g).
// For the split law this reduces to P_iso(F_g) + J_g p(theta) F_g^-T, the Simo-Taylor-Pister
// (1985) mean-dilatation element; for MAT_027 it is its F-bar analogue. Writing the force as
//   f = f_a + (p_bar - q) dv/dx,   dv/dx_a = sum_g w detJ0 cof(F_g) grad0 N_a
// gives the bulk-viscosity pressure q (6.4) and the volume rate dv/dt = dv/dx . v for free.
//
// Layout: elements in batches of kBatch lanes, every per-element quantity an array over lanes;
// the kernel's stages are the functions of hex8_kernel.hpp, run here batch by batch; an element
// with J <= 0 is recorded in the loop and reported after it.
#include "calib/fe/hex8.hpp"
#include "calib/fe/hex8_gauss.hpp"
#include "calib/fe/hex8_kernel.hpp"

#include "calib/fe/failure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace calib::fe {

using hex8_detail::det3;
using hex8_detail::kFace;
using hex8_detail::kRefPerBatch;
using hex8_detail::kRefPerGp;
using hex8_detail::kSign;
using hex8_detail::NB;
constexpr const hex8_detail::ShapeTable& kT = hex8_detail::kShapeTable;

std::array<double, 8> hex_shape_functions(const std::array<double, 3>& xi) {
  std::array<double, 8> N;
  for (int a = 0; a < 8; ++a)
    N[a] =
        0.125 * (1 + kSign[a][0] * xi[0]) * (1 + kSign[a][1] * xi[1]) * (1 + kSign[a][2] * xi[2]);
  return N;
}

std::optional<std::array<double, 3>> hex_natural_coordinates(const Nodes& nodes, const Hex& h,
                                                             const std::array<double, 3>& p,
                                                             bool current) {
  const auto& c = current ? nodes.x : nodes.X;
  std::array<double, 3> xi{0, 0, 0};
  for (int it = 0; it < 50; ++it) {
    const auto N = hex_shape_functions(xi);
    double r[3] = {-p[0], -p[1], -p[2]}, Jm[3][3] = {};
    for (int a = 0; a < 8; ++a) {
      const double s[3] = {double(kSign[a][0]), double(kSign[a][1]), double(kSign[a][2])};
      const double dN[3] = {0.125 * s[0] * (1 + s[1] * xi[1]) * (1 + s[2] * xi[2]),
                            0.125 * s[1] * (1 + s[0] * xi[0]) * (1 + s[2] * xi[2]),
                            0.125 * s[2] * (1 + s[0] * xi[0]) * (1 + s[1] * xi[1])};
      for (int i = 0; i < 3; ++i) {
        r[i] += N[a] * c[i][h[a]];
        for (int j = 0; j < 3; ++j) Jm[i][j] += c[i][h[a]] * dN[j];
      }
    }
    const double Jf[9] = {Jm[0][0], Jm[0][1], Jm[0][2], Jm[1][0], Jm[1][1],
                          Jm[1][2], Jm[2][0], Jm[2][1], Jm[2][2]};
    const double det = det3(Jf);
    if (!(std::abs(det) > 0)) return std::nullopt;
    // xi -= J^-1 r (Cramer)
    double d[3];
    for (int k = 0; k < 3; ++k) {
      double M[9];
      std::memcpy(M, Jf, sizeof M);
      for (int i = 0; i < 3; ++i) M[3 * i + k] = r[i];
      d[k] = det3(M) / det;
    }
    double step = 0;
    for (int k = 0; k < 3; ++k) {
      xi[k] -= d[k];
      step = std::max(step, std::abs(d[k]));
    }
    if (step < 1e-14) return xi;
  }
  return std::nullopt;
}

HexSet::HexSet(std::string name, const Nodes& nodes, HexConnectivity hexes, RubberLaw law,
               double rho0, BulkViscosity bulk_viscosity)
    : name_(std::move(name)),
      hexes_(std::move(hexes)),
      law_(law),
      rho0_(rho0),
      bv_(bulk_viscosity) {
  const std::size_t ne = hexes_.size();
  nbatch_ = (ne + NB - 1) / NB;
  const std::size_t padded = nbatch_ * NB;
  ref_.assign(nbatch_ * kRefPerBatch, 0.0);
  vol0_.assign(padded, 0.0);
  conn_.assign(nbatch_ * 8 * NB, 0);
  fe_.assign(nbatch_ * 24 * NB, 0.0);
  dt_elem_.assign(padded, std::numeric_limits<double>::infinity());
  bv_power_.assign(padded, 0.0);

  for (std::size_t e = 0; e < ne; ++e)
    for (int a = 0; a < 8; ++a)
      if (hexes_[e][a] < 0 || static_cast<std::size_t>(hexes_[e][a]) >= nodes.size())
        throw SimulationFailure(
            SimulationFailure::Kind::setup, name_, static_cast<std::int64_t>(e), 0.0,
            "HexSet " + name_ + ": element " + std::to_string(e) + " references a missing node");

  // Reference data: computed once, total Lagrangian (see the header).
  for (std::size_t ep = 0; ep < padded; ++ep) {
    const std::size_t e = std::min(ep, ne - 1);  // padding lanes repeat the last element
    const std::size_t b = ep / NB, l = ep % NB;
    for (int a = 0; a < 8; ++a) conn_[(b * 8 + a) * NB + l] = hexes_[e][a];
    double V0 = 0.0;
    for (int q = 0; q < 8; ++q) {
      double Jm[9] = {};
      for (int a = 0; a < 8; ++a)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) Jm[3 * i + j] += nodes.X[i][hexes_[e][a]] * kT.dN[q][a][j];
      const double det = det3(Jm);
      if (!(det > 0))
        throw SimulationFailure(
            SimulationFailure::Kind::setup, name_, static_cast<std::int64_t>(e), 0.0,
            "HexSet " + name_ + ": element " + std::to_string(e) +
                " has a non-positive reference Jacobian (node order or inverted element)");
      // inverse = adj / det; adj_ij = cof_ji
      const double inv[9] = {
          (Jm[4] * Jm[8] - Jm[5] * Jm[7]) / det, (Jm[2] * Jm[7] - Jm[1] * Jm[8]) / det,
          (Jm[1] * Jm[5] - Jm[2] * Jm[4]) / det, (Jm[5] * Jm[6] - Jm[3] * Jm[8]) / det,
          (Jm[0] * Jm[8] - Jm[2] * Jm[6]) / det, (Jm[2] * Jm[3] - Jm[0] * Jm[5]) / det,
          (Jm[3] * Jm[7] - Jm[4] * Jm[6]) / det, (Jm[1] * Jm[6] - Jm[0] * Jm[7]) / det,
          (Jm[0] * Jm[4] - Jm[1] * Jm[3]) / det};
      double* r = &ref_[b * kRefPerBatch + q * kRefPerGp * NB];
      for (int k = 0; k < 9; ++k) r[k * NB + l] = inv[k];
      r[9 * NB + l] = det;  // Gauss weight 1
      V0 += det;
    }
    vol0_[ep] = V0;
  }

  // Deterministic assembly: each local node sums its element slots in increasing slot order.
  node_list_ = nodes_of(hexes_);
  const std::size_t nn = node_list_.size();
  std::vector<Index> local(nodes.size(), -1);
  for (std::size_t i = 0; i < nn; ++i) local[node_list_[i]] = static_cast<Index>(i);
  inc_ptr_.assign(nn + 1, 0);
  for (const Hex& h : hexes_)
    for (Index g : h) ++inc_ptr_[local[g] + 1];
  for (std::size_t i = 0; i < nn; ++i) inc_ptr_[i + 1] += inc_ptr_[i];
  inc_slot_.assign(inc_ptr_[nn], 0);
  std::vector<Index> fill(inc_ptr_.begin(), inc_ptr_.end() - 1);
  for (std::size_t e = 0; e < ne; ++e) {
    const std::size_t b = e / NB, l = e % NB;
    for (int a = 0; a < 8; ++a)
      inc_slot_[fill[local[hexes_[e][a]]]++] = static_cast<Index>((b * 24 + a * 3) * NB + l);
  }
  for (int d = 0; d < 3; ++d) {
    f_now_[d].assign(nn, 0.0);
    f_prev_[d].assign(nn, 0.0);
  }
}

void HexSet::reset_history() {
  have_prev_ = false;
  bv_work_ = 0.0;
  dt_valid_ = false;
  reset_prony_history();
}

void HexSet::set_prony(const models::PronySeries<double>& p, double time_scale) {
  if (!(time_scale > 0.0) || !std::isfinite(time_scale))
    throw std::invalid_argument("HexSet " + name_ + ": Prony time scale must be > 0");
  prony_ = p;
  visco_time_scale_ = time_scale;
  reset_prony_history();
}

void HexSet::reset_prony_history() {
  visco_started_ = false;
  visco_t_ = 0.0;
  visco_work_ = 0.0;
  const std::size_t per = 6 * 8 * NB;
  visco_h_.assign(prony_.active() ? nbatch_ * prony_.n * per : 0, 0.0);
  visco_sd_.assign(prony_.active() ? nbatch_ * per : 0, 0.0);
  visco_sq_.assign(prony_.active() ? nbatch_ * per : 0, 0.0);
  visco_work_elem_.assign(prony_.active() ? nbatch_ * NB : 0, 0.0);
  // C_bar of the reference configuration (I) as the state before the first evaluation.
  visco_cb_.assign(prony_.active() ? nbatch_ * per : 0, 0.0);
  for (std::size_t b = 0; prony_.active() && b < nbatch_; ++b)
    for (int k = 0; k < 3; ++k)
      for (int q = 0; q < 8; ++q)
        for (int l = 0; l < NB; ++l) visco_cb_[b * per + (k * 8 + q) * NB + l] = 1.0;
}

double HexSet::reference_volume() const {
  double v = 0.0;
  for (std::size_t e = 0; e < hexes_.size(); ++e) v += vol0_[e];
  return v;
}

void HexSet::add_mass(std::vector<double>& m) const {
  for (std::size_t e = 0; e < hexes_.size(); ++e)
    for (Index g : hexes_[e]) m[g] += 0.125 * rho0_ * vol0_[e];
}

template <class Kernel>
void HexSet::run_kernel(const Kernel& law, const Nodes& nodes, double t, bool with_bv,
                        bool commit) {
  using namespace hex8_detail;
  const StepInputs step{law.K + 4.0 / 3.0 * law.G,
                        rho0_,
                        1.0 / rho0_,
                        bv_.q1,
                        bv_.q2,
                        step_estimate_ == StepEstimate::lsdyna_face,
                        with_bv};
  const std::size_t ne = hexes_.size();
  std::int64_t bad_elem = std::numeric_limits<std::int64_t>::max();

  // Prony step coefficients: the physical time since the last committed evaluation (none before
  // the first: h starts at 0 there); a probe (commit false) reads the history as it is.
  const bool visco = prony_.active();
  ViscoBatch vb0{};
  if (visco) {
    vb0.n = prony_.n;
    vb0.g = prony_.g_sum();
    vb0.commit = commit;
    const double dtv = commit && visco_started_ ? visco_time_scale_ * (t - visco_t_) : 0.0;
    const auto c = models::prony_step(prony_, dtv);
    for (int i = 0; i < prony_.n; ++i) {
      vb0.a[i] = commit ? c.a[i] : 1.0;
      vb0.c1[i] = commit ? c.c1[i] : 0.0;
      vb0.c0[i] = commit ? c.c0[i] : 0.0;
    }
  }
  const std::size_t per = 6 * 8 * NB;

  // One batch with NL active lanes: NL = kBatch, or kTail for a last batch of at most kTail
  // elements (a one-element model then costs 8 lanes, not 32; per-lane arithmetic is the same).
  const auto batch = [&]<int NL>(std::size_t b) {
    Scratch<NL> s;
    const Index* cn = &conn_[b * 8 * NB];
    const double* ref = &ref_[b * kRefPerBatch];
    const double* V0 = &vol0_[b * NB];
    gather_positions(s, nodes, cn);
    if (with_bv) gather_velocities(s, nodes, cn);
    deformation_gradients(s, ref);
    // J <= 0 (or NaN): stop. Recorded here, thrown after the parallel loop.
    for (int l = 0; l < NL; ++l)
      if (s.bad_J[l] && b * NB + l < ne) {
#pragma omp critical(calib_hex_bad)
        bad_elem = std::min<std::int64_t>(bad_elem, static_cast<std::int64_t>(b * NB + l));
      }
    element_constants(s, law, V0);
    if (visco) {
      ViscoBatch vb = vb0;
      vb.h = &visco_h_[b * prony_.n * per];
      vb.sd = &visco_sd_[b * per];
      vb.cb = &visco_cb_[b * per];
      vb.sq = &visco_sq_[b * per];
      vb.work = &visco_work_elem_[b * NB];
      stress_pieces_viscous(s, law, ref, vb);
    } else {
      stress_pieces(s, law, ref);
    }
    nodal_pieces(s);
    double pm[NL];
    pressure_and_step(s, V0, step, &dt_elem_[b * NB], &bv_power_[b * NB], pm);
    write_forces(s, pm, &fe_[b * 24 * NB]);
  };
  // Small sets run serially: a fork/join costs more than a few batches (results are the same),
  // and on this shared 2-core machine a barrier waits for a descheduled thread (measured: the
  // 1782-hex tension_x specimen at 2 threads under load 7 cost 3.2 ms CPU / 10 ms wall per step
  // against 0.34 ms CPU single-threaded). See HexSet::kMinParallelBatches.
  const std::size_t nfull =
      ne % NB != 0 && ne % NB <= static_cast<std::size_t>(kTail) ? nbatch_ - 1 : nbatch_;
#pragma omp parallel for schedule(static) if (nfull >= \
                                              static_cast <std::size_t>(min_parallel_batches_))
  for (std::size_t b = 0; b < nfull; ++b) batch.template operator()<NB>(b);
  if (nfull < nbatch_) batch.template operator()<kTail>(nfull);

  if (bad_elem != std::numeric_limits<std::int64_t>::max()) {
    std::ostringstream msg;
    msg << "HexSet " << name_ << ": element " << bad_elem << " (nodes";
    for (Index g : hexes_[bad_elem]) msg << ' ' << g;
    msg << ") has a non-positive Jacobian at a Gauss point at t = " << t << " ms";
    throw SimulationFailure(SimulationFailure::Kind::negative_jacobian, name_, bad_elem, t,
                            msg.str());
  }
  if (visco && commit) {
    visco_started_ = true;
    visco_t_ = t;
    double w = 0.0;  // fixed order: the same sum for any thread count
    for (std::size_t e = 0; e < ne; ++e) w += visco_work_elem_[e];
    visco_work_ = w;
  }
}

// The one dispatch from the set's law to its kernel (models/rubber_law.hpp contract).
void HexSet::run_law_kernel(const Nodes& nodes, double t, bool with_bv, bool commit) {
  std::visit(
      [&](const auto& m) {
        using Law = std::decay_t<decltype(m)>;
        run_kernel(typename Law::Kernel(m), nodes, t, with_bv, commit);
      },
      law_);
}

void HexSet::gather_forces() {
  const std::size_t nn = node_list_.size();
#pragma omp parallel for schedule( \
    static) if (nn >= static_cast <std::size_t>(min_parallel_batches_) * NB)
  for (std::size_t i = 0; i < nn; ++i) {
    double f0 = 0, f1 = 0, f2 = 0;
    for (Index k = inc_ptr_[i]; k < inc_ptr_[i + 1]; ++k) {
      const Index sl = inc_slot_[k];
      f0 += fe_[sl];
      f1 += fe_[sl + NB];
      f2 += fe_[sl + 2 * NB];
    }
    f_now_[0][i] = f0;
    f_now_[1][i] = f1;
    f_now_[2][i] = f2;
  }
}

void HexSet::add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) {
  if (hexes_.empty()) return;
  const bool with_bv = bv_.q1 != 0.0 || bv_.q2 != 0.0;
  // Global step estimate: refresh the ratio before the real evaluation (the Lanczos run uses
  // the kernel's buffers). Triggers: first call, age, or the element bound (previous step)
  // moved by more than `retrigger` since the last run.
  if (step_estimate_ == StepEstimate::global_lanczos) {
    const bool moved =
        global_valid_ && dt_valid_ && global_dt_ref_ > 0 &&
        std::abs(dt_min_ / global_ratio_ - global_dt_ref_) > global_opt_.retrigger * global_dt_ref_;
    if (!global_valid_ || global_age_ >= global_opt_.refresh_steps || moved) {
      double elem = 0.0;
      const double crit =
          lanczos_critical_step(nodes, elem, global_opt_.max_iterations, global_opt_.tolerance);
      global_ratio_raw_ = crit / elem;
      global_ratio_ = std::max(1.0, global_opt_.safety * global_ratio_raw_);
      global_valid_ = true;
      global_age_ = 0;
      global_dt_ref_ = -1.0;  // set from this step's element bound below
      ++global_runs_;
    }
    ++global_age_;
  }
  run_law_kernel(nodes, t, with_bv, true);
  gather_forces();

  // Work of the internal forces over the last step, trapezoidal (docs/theory.md 6.5), and the
  // force into the nodal accumulator. Serial: a fixed summation order for any thread count.
  const std::size_t nn = node_list_.size();
  double work = 0.0;
  for (std::size_t i = 0; i < nn; ++i) {
    const Index g = node_list_[i];
    for (int d = 0; d < 3; ++d) {
      const double fn = f_now_[d][i];
      if (have_prev_) work += 0.5 * (f_prev_[d][i] + fn) * nodes.v[d][g] * dt;
      nodes.f[d][g] -= fn;
    }
  }
  std::swap(f_prev_, f_now_);
  have_prev_ = true;
  de.internal += work;

  double bvp = 0.0, dtm = std::numeric_limits<double>::infinity();
  Index arg = -1;
  for (std::size_t e = 0; e < hexes_.size(); ++e) {
    bvp += bv_power_[e];
    if (dt_elem_[e] < dtm) {
      dtm = dt_elem_[e];
      arg = static_cast<Index>(e);
    }
  }
  bv_work_ += bvp * dt;
  if (step_estimate_ == StepEstimate::global_lanczos) {
    if (global_dt_ref_ < 0) global_dt_ref_ = dtm;
    dtm *= global_ratio_;
  }
  dt_min_ = dtm;
  dt_elem_min_ = arg;
  dt_valid_ = true;
  last_t_ = t;
}

// Largest eigenvalue of the symmetric tridiagonal (a, b) (b[k] couples k and k+1) by Sturm
// bisection (Golub & Van Loan 8.4.1): robust, no eigenvectors needed.
static double tridiagonal_max_eigenvalue(const std::vector<double>& a,
                                         const std::vector<double>& b) {
  const std::size_t n = a.size();
  double lo = a[0], hi = a[0];
  for (std::size_t k = 0; k < n; ++k) {  // Gershgorin interval
    const double r = (k > 0 ? std::abs(b[k - 1]) : 0.0) + (k + 1 < n ? std::abs(b[k]) : 0.0);
    lo = std::min(lo, a[k] - r);
    hi = std::max(hi, a[k] + r);
  }
  const auto count_above = [&](double x) {  // eigenvalues > x
    int c = 0;
    double d = 1.0;
    for (std::size_t k = 0; k < n; ++k) {
      d = a[k] - x - (k > 0 ? b[k - 1] * b[k - 1] / d : 0.0);
      if (d == 0.0) d = 1e-300;
      if (d > 0) ++c;
    }
    return c;
  };
  for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(std::abs(hi), std::abs(lo)); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (count_above(mid) >= 1)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

// Lanczos with full reorthogonalisation on A = M^-1/2 K M^-1/2 (M: the set's own lumped mass,
// K: the tangent of the internal force at x by one-sided differences of the kernel, step 1e-6
// of the smallest element size). The largest Ritz value converges from below to omega_max^2
// (Kaniel-Paige), so the step it gives is >= the true critical step: GlobalStepOptions::safety
// covers that and the change of state until the next refresh.
double HexSet::lanczos_critical_step(const Nodes& nodes, double& element_min, int max_iterations,
                                     double tolerance) {
  const std::size_t nn = node_list_.size(), ne = hexes_.size(), n = 3 * nn;
  std::vector<double> mass(nodes.size(), 0.0);
  add_mass(mass);
  std::vector<double> rsm(nn);  // 1 / sqrt(m)
  for (std::size_t i = 0; i < nn; ++i) rsm[i] = 1.0 / std::sqrt(mass[node_list_[i]]);
  double vmin = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < ne; ++e) vmin = std::min(vmin, vol0_[e]);
  const double h = std::cbrt(vmin);
  Nodes probe = nodes;  // only x (and v, unused without bulk viscosity) is read by the kernel
  const auto eval = [&](std::vector<double>& out) {
    run_law_kernel(probe, last_t_, false);
    gather_forces();
    for (std::size_t i = 0; i < nn; ++i)
      for (int d = 0; d < 3; ++d) out[3 * i + d] = f_now_[d][i];
    ++global_evals_;
  };
  std::vector<double> f0(n), f1(n);
  eval(f0);
  element_min = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < ne; ++e)
    element_min = std::min(element_min, dt_elem_[e]);  // L / c (no q)

  const int kmax = std::max(2, std::min<int>(max_iterations, static_cast<int>(n)));
  std::vector<std::vector<double>> Q;
  Q.reserve(kmax + 1);
  std::vector<double> q(n), w(n), alpha, beta;
  // Deterministic start vector with all frequencies (no <random>: same on every platform).
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  double nrm = 0.0;
  for (double& x : q) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    x = static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5;
    nrm += x * x;
  }
  for (double& x : q) x /= std::sqrt(nrm);
  double theta = 0.0, theta_prev = 0.0;
  for (int k = 0; k < kmax; ++k) {
    Q.push_back(q);
    // w = A q by differences: u = M^-1/2 q, K u ~ (f(x + eps u) - f(x)) / eps.
    double umax = 0.0;
    for (std::size_t i = 0; i < nn; ++i)
      for (int d = 0; d < 3; ++d) umax = std::max(umax, std::abs(q[3 * i + d] * rsm[i]));
    const double eps = 1e-6 * h / umax;
    for (std::size_t i = 0; i < nn; ++i)
      for (int d = 0; d < 3; ++d)
        probe.x[d][node_list_[i]] = nodes.x[d][node_list_[i]] + eps * q[3 * i + d] * rsm[i];
    eval(f1);
    for (std::size_t i = 0; i < nn; ++i)
      for (int d = 0; d < 3; ++d) w[3 * i + d] = rsm[i] * (f1[3 * i + d] - f0[3 * i + d]) / eps;
    double a = 0.0;
    for (std::size_t j = 0; j < n; ++j) a += w[j] * q[j];
    alpha.push_back(a);
    // Full reorthogonalisation (twice is enough, Parlett): w -= Q (Q^T w).
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& qj : Q) {
        double c = 0.0;
        for (std::size_t j = 0; j < n; ++j) c += qj[j] * w[j];
        for (std::size_t j = 0; j < n; ++j) w[j] -= c * qj[j];
      }
    double b = 0.0;
    for (double x : w) b += x * x;
    b = std::sqrt(b);
    theta = tridiagonal_max_eigenvalue(alpha, beta);
    if (k >= 4 && std::abs(theta - theta_prev) <= tolerance * theta) break;
    theta_prev = theta;
    if (!(b > 1e-12 * std::abs(theta))) break;  // invariant subspace found: theta is exact
    beta.push_back(b);
    for (std::size_t j = 0; j < n; ++j) q[j] = w[j] / b;
  }
  dt_valid_ = false;  // the scan buffers hold the probe states now
  return theta > 0 ? 2.0 / std::sqrt(theta) : std::numeric_limits<double>::infinity();
}

// dv/dx_a of the current element volume (2x2x2 Gauss, exact for the trilinear hex).
static std::array<std::array<double, 3>, 8> volume_gradient(const Nodes& nodes, const Hex& h) {
  std::array<std::array<double, 3>, 8> b{};
  for (int q = 0; q < 8; ++q) {
    double Jx[9] = {};
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Jx[3 * i + j] += nodes.x[i][h[a]] * kT.dN[q][a][j];
    // d det(Jx) / d x_a,i = sum_j cof(Jx)_ij dN_a/dxi_j
    const double cf[9] = {Jx[4] * Jx[8] - Jx[5] * Jx[7], Jx[5] * Jx[6] - Jx[3] * Jx[8],
                          Jx[3] * Jx[7] - Jx[4] * Jx[6], Jx[2] * Jx[7] - Jx[1] * Jx[8],
                          Jx[0] * Jx[8] - Jx[2] * Jx[6], Jx[1] * Jx[6] - Jx[0] * Jx[7],
                          Jx[1] * Jx[5] - Jx[2] * Jx[4], Jx[2] * Jx[3] - Jx[0] * Jx[5],
                          Jx[0] * Jx[4] - Jx[1] * Jx[3]};
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        b[a][i] += cf[3 * i] * kT.dN[q][a][0] + cf[3 * i + 1] * kT.dN[q][a][1] +
                   cf[3 * i + 2] * kT.dN[q][a][2];
  }
  return b;
}

double HexSet::stable_dt(const Nodes& nodes) const {
  if (dt_valid_) return dt_min_;
  // Before the first force evaluation: same formula without bulk viscosity (rates unknown).
  const double M = std::visit(
      [](const auto& m) { return m.bulk_modulus() + 4.0 / 3.0 * m.shear_modulus(); }, law_);
  double dtm = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < hexes_.size(); ++e) {
    const Hex& h = hexes_[e];
    const double vol = hex_volume(nodes, h, true);
    double amax2 = 0.0;
    for (const auto& f : kFace) {
      double d1[3], d2[3];
      for (int i = 0; i < 3; ++i) {
        d1[i] = nodes.x[i][h[f[2]]] - nodes.x[i][h[f[0]]];
        d2[i] = nodes.x[i][h[f[3]]] - nodes.x[i][h[f[1]]];
      }
      const double cx = d1[1] * d2[2] - d1[2] * d2[1], cy = d1[2] * d2[0] - d1[0] * d2[2],
                   cz = d1[0] * d2[1] - d1[1] * d2[0];
      amax2 = std::max(amax2, 0.25 * (cx * cx + cy * cy + cz * cz));
    }
    const double th = vol / vol0_[e];
    const double c = std::sqrt(M * th / rho0_);
    double L = vol / std::sqrt(amax2);
    if (step_estimate_ !=
        StepEstimate::lsdyna_face) {  // global_lanczos: element bound until the first run
      double bb = 0.0;
      const auto b = volume_gradient(nodes, h);
      for (const auto& ba : b) bb += ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2];
      L = vol / std::sqrt(2.0 * bb);
    }
    dtm = std::min(dtm, L / c);
  }
  return dtm;
}

std::string HexSet::stable_dt_detail() const {
  if (!dt_valid_ || dt_elem_min_ < 0) return {};
  return "HexSet " + name_ + " element " + std::to_string(dt_elem_min_) +
         " (dt_e = " + std::to_string(dt_min_) + " ms)";
}

// ---------------------------------------------------------------------------------------------
// Slow reference paths (Eigen + models/ laws), used for output and as independent checks.
namespace {
using models::Mat3;
struct GpKin {
  Mat3<double> F;
  double J, wd;
  Mat3<double> G0;  // J0^-1
};
}  // namespace

template <class Fn> static void for_each_gp(const Nodes& nodes, const Hex& h, Fn&& fn) {
  GpKin g[8];
  double vol = 0.0, V0 = 0.0;
  for (int q = 0; q < 8; ++q) {
    Mat3<double> J0 = Mat3<double>::Zero(), Jx = Mat3<double>::Zero();
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          J0(i, j) += nodes.X[i][h[a]] * kT.dN[q][a][j];
          Jx(i, j) += nodes.x[i][h[a]] * kT.dN[q][a][j];
        }
    g[q].G0 = J0.inverse();
    g[q].F = Jx * g[q].G0;
    g[q].J = g[q].F.determinant();
    g[q].wd = J0.determinant();
    vol += g[q].wd * g[q].J;
    V0 += g[q].wd;
  }
  const double theta = vol / V0;
  for (int q = 0; q < 8; ++q) fn(q, g[q], theta, vol);
}

std::array<double, 6> HexSet::viscous_pk2(std::size_t e, int q, const double c[6],
                                          double theta) const {
  std::array<double, 6> sv{};
  if (!prony_.active()) return sv;
  const std::size_t b = e / NB, l = e % NB, per = 6 * 8 * NB;
  double H[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < prony_.n; ++i)
    for (int k = 0; k < 6; ++k)
      H[k] += visco_h_[b * prony_.n * per + ((i * 6 + k) * 8 + q) * NB + l];
  double ad[6];
  models::voigt::adjugate_sym(c, ad);
  const double hc =
      H[0] * c[0] + H[1] * c[1] + H[2] * c[2] + 2.0 * (H[3] * c[3] + H[4] * c[4] + H[5] * c[5]);
  for (int k = 0; k < 6; ++k) sv[k] = -(H[k] - hc / (3.0 * theta * theta) * ad[k]);
  return sv;
}

namespace {
// Voigt (11, 22, 33, 12, 23, 13) of a symmetric matrix, and back.
void to_voigt6(const models::Mat3<double>& A, double v[6]) {
  v[0] = A(0, 0), v[1] = A(1, 1), v[2] = A(2, 2), v[3] = A(0, 1), v[4] = A(1, 2), v[5] = A(0, 2);
}
models::Mat3<double> from_voigt6(const std::array<double, 6>& v) {
  models::Mat3<double> A;
  A << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
  return A;
}
}  // namespace

std::vector<std::array<double, 6>> HexSet::element_cauchy(const Nodes& nodes) const {
  std::vector<std::array<double, 6>> out(hexes_.size());
  for (std::size_t e = 0; e < hexes_.size(); ++e) {
    Mat3<double> sum = Mat3<double>::Zero();
    for_each_gp(nodes, hexes_[e], [&](int q, const GpKin& g, double theta, double) {
      const Mat3<double> Fb = std::cbrt(theta / g.J) * g.F;
      sum += std::visit([&](const auto& m) { return m.cauchy(Fb); }, law_);
      if (prony_.active()) {  // sigma_v = F_bar S_v F_bar^T / theta
        double c[6];
        to_voigt6(Fb.transpose() * Fb, c);
        sum += Fb * from_voigt6(viscous_pk2(e, q, c, theta)) * Fb.transpose() / theta;
      }
    });
    const models::Vec6<double> v = models::to_voigt_stress<double>(sum / 8.0);
    for (int k = 0; k < 6; ++k) out[e][k] = v[k];
  }
  return out;
}

std::vector<double> HexSet::element_volume_ratio(const Nodes& nodes) const {
  std::vector<double> out(hexes_.size());
  for (std::size_t e = 0; e < hexes_.size(); ++e)
    out[e] = hex_volume(nodes, hexes_[e], true) / hex_volume(nodes, hexes_[e], false);
  return out;
}

double HexSet::strain_energy(const Nodes& nodes) const {
  double W = 0.0;
  for (const Hex& h : hexes_)
    for_each_gp(nodes, h, [&](int, const GpKin& g, double theta, double) {
      const Mat3<double> Fb = std::cbrt(theta / g.J) * g.F;
      W += g.wd * std::visit([&](const auto& m) { return m.energy(Fb.transpose() * Fb); }, law_);
    });
  return W;
}

void HexSet::internal_forces(const Nodes& nodes, std::array<std::vector<double>, 3>& f) const {
  // Same consistent F-bar force as the kernel, written with Eigen and the models/ pk2.
  for (std::size_t e = 0; e < hexes_.size(); ++e) {
    const Hex& h = hexes_[e];
    GpKin gs[8];
    double th = 0, vol = 0, psum = 0;
    for_each_gp(nodes, h, [&](int q, const GpKin& g, double theta, double v) {
      gs[q] = g;
      th = theta;
      vol = v;
    });
    Mat3<double> Pa[8], cf[8];
    for (int q = 0; q < 8; ++q) {
      const double al2 = std::pow(th / gs[q].J, 2.0 / 3.0);
      const Mat3<double> Cb = al2 * gs[q].F.transpose() * gs[q].F;
      Mat3<double> S = std::visit([&](const auto& m) { return m.pk2(Cb); }, law_);
      if (prony_.active()) {
        double c[6];
        to_voigt6(Cb, c);
        S += from_voigt6(viscous_pk2(e, q, c, th));
      }
      const double sc = (S.array() * Cb.array()).sum();
      psum += gs[q].wd * sc;
      cf[q] = gs[q].J * gs[q].F.inverse().transpose();
      Pa[q] = al2 * gs[q].F * S - sc / (3.0 * gs[q].J) * cf[q];
    }
    const double pbar = psum / (3.0 * vol);
    for (int q = 0; q < 8; ++q) {
      const Mat3<double> P = Pa[q] + pbar * cf[q];
      for (int a = 0; a < 8; ++a) {
        const Eigen::Vector3d dn(kT.dN[q][a][0], kT.dN[q][a][1], kT.dN[q][a][2]);
        const Eigen::Vector3d grad0 = gs[q].G0.transpose() * dn;
        const Eigen::Vector3d fa = gs[q].wd * P * grad0;
        for (int i = 0; i < 3; ++i) f[i][h[a]] += fa[i];
      }
    }
  }
}

}  // namespace calib::fe
