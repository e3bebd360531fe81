#include "calib/fe/shell.hpp"

#include "calib/fe/failure.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/shell_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace calib::fe {

// ----- plate mesher ---------------------------------------------------------------------------
Plate add_plate(Nodes& nodes, const PlateSpec& s) {
  if (s.nx < 1 || s.ny < 1 || !(s.lx > 0) || !(s.ly > 0))
    throw std::invalid_argument("add_plate: bad spec");
  Plate p;
  p.spec = s;
  p.first_node = static_cast<Index>(nodes.size());
  for (int j = 0; j <= s.ny; ++j)
    for (int i = 0; i <= s.nx; ++i)
      nodes.add(s.origin[0] + s.lx * i / s.nx, s.origin[1] + s.ly * j / s.ny, s.origin[2]);
  p.quads.reserve(static_cast<std::size_t>(s.nx) * s.ny);
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i)
      p.quads.push_back({p.node(i, j), p.node(i + 1, j), p.node(i + 1, j + 1), p.node(i, j + 1)});
  return p;
}

NodeSet Plate::edge(Edge e) const {
  NodeSet out;
  if (e == Edge::xmin || e == Edge::xmax)
    for (int j = 0; j <= spec.ny; ++j) out.push_back(node(e == Edge::xmin ? 0 : spec.nx, j));
  else
    for (int i = 0; i <= spec.nx; ++i) out.push_back(node(i, e == Edge::ymin ? 0 : spec.ny));
  std::sort(out.begin(), out.end());
  return out;
}

NodeSet Plate::boundary() const {
  NodeSet out = edge(Edge::xmin);
  for (Edge e : {Edge::xmax, Edge::ymin, Edge::ymax}) out = merge(out, edge(e));
  return out;
}

NodeSet Plate::all_nodes() const {
  NodeSet out;
  for (int j = 0; j <= spec.ny; ++j)
    for (int i = 0; i <= spec.nx; ++i) out.push_back(node(i, j));
  return out;
}

NodeSet nodes_of(const QuadConnectivity& quads) {
  NodeSet out;
  out.reserve(quads.size() * 4);
  for (const auto& q : quads) out.insert(out.end(), q.begin(), q.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

ShellRotationState::ShellRotationState(std::size_t n) : inertia(n, 0.0), fixed(n, 0) {
  for (auto* a : {&w, &mom, &theta})
    for (auto& c : *a) c.assign(n, 0.0);
}

// ----- shell set ---------------------------------------------------------------------------------
namespace {

// Through-thickness rules of docs/theory.md 5.3 on zeta in [-1, 1], ascending zeta.
void thickness_rule(ThicknessRule rule, int nip, std::array<double, 5>& z,
                    std::array<double, 5>& w) {
  if (rule == ThicknessRule::gauss) {
    switch (nip) {
      case 1:
        z = {0};
        w = {2};
        return;
      case 2:
        z = {-1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
        w = {1, 1};
        return;
      case 3:
        z = {-std::sqrt(0.6), 0, std::sqrt(0.6)};
        w = {5.0 / 9, 8.0 / 9, 5.0 / 9};
        return;
      case 5: {
        const double a = std::sqrt(5.0 - 2.0 * std::sqrt(10.0 / 7.0)) / 3.0,
                     b = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
        const double wa = (322.0 + 13.0 * std::sqrt(70.0)) / 900.0,
                     wb = (322.0 - 13.0 * std::sqrt(70.0)) / 900.0;
        z = {-b, -a, 0, a, b};
        w = {wb, wa, 128.0 / 225.0, wa, wb};
        return;
      }
      default: break;
    }
  } else {
    switch (nip) {
      case 3:
        z = {-1, 0, 1};
        w = {1.0 / 3, 4.0 / 3, 1.0 / 3};
        return;
      case 5: {
        const double a = std::sqrt(3.0 / 7.0);
        z = {-1, -a, 0, a, 1};
        w = {0.1, 49.0 / 90, 32.0 / 45, 49.0 / 90, 0.1};
        return;
      }
      default: break;
    }
  }
  throw std::invalid_argument("ShellSet: unsupported nip " + std::to_string(nip) +
                              " for this rule (Gauss 1,2,3,5; Lobatto 3,5)");
}

// Characteristic length of 6.3 (ISDO 0: area / longest side; 1: area / longest diagonal).
inline double shell_length(const double x[4][3], double area, int isdo) {
  auto dist2 = [&](int a, int b) {
    double s = 0;
    for (int d = 0; d < 3; ++d) s += (x[a][d] - x[b][d]) * (x[a][d] - x[b][d]);
    return s;
  };
  double lmax2;
  if (isdo == 1)
    lmax2 = std::max(dist2(0, 2), dist2(1, 3));
  else
    lmax2 = std::max({dist2(0, 1), dist2(1, 2), dist2(2, 3), dist2(3, 0)});
  return area / std::sqrt(lmax2);
}

}  // namespace

ShellSet::ShellSet(std::string name, const Nodes& nodes, QuadConnectivity quads,
                   const models::J2Material& material, ShellOptions options,
                   std::shared_ptr<ShellRotationState> rotations)
    : name_(std::move(name)),
      quads_(std::move(quads)),
      mat_(material),
      law_(material),
      opt_(options),
      rot_(std::move(rotations)) {
  if (!rot_) throw std::invalid_argument("ShellSet: no rotation state");
  if (!(opt_.thickness > 0)) throw std::invalid_argument("ShellSet: thickness must be > 0");
  if (!(mat_.rho > 0) || !(mat_.E > 0))
    throw std::invalid_argument("ShellSet: density and E must be > 0");
  if (opt_.isdo != 0 && opt_.isdo != 1)
    throw std::invalid_argument("ShellSet: isdo must be 0 or 1");
  nip_ = opt_.nip;
  thickness_rule(opt_.rule, nip_, zeta_, weight_);
  const std::size_t ne = quads_.size(), n = nodes.size();
  if (rot_->size() < n)
    throw std::invalid_argument("ShellSet: rotation state smaller than the node count");
  for (const auto& q : quads_)
    for (Index i : q)
      if (i < 0 || static_cast<std::size_t>(i) >= n)
        throw std::invalid_argument("ShellSet: node index out of range");
  c_ = std::sqrt(mat_.E / (mat_.rho * (1.0 - mat_.nu * mat_.nu)));
  for (auto* a : {&s11_, &s22_, &s12_, &ep_}) a->assign(ne * nip_, 0.0);
  sy_.assign(ne * nip_, law_.yield_stress(0.0));
  qx_.assign(ne, 0.0);
  qy_.assign(ne, 0.0);
  for (auto& a : hg_) a.assign(ne, 0.0);
  for (auto& a : strain_) a.assign(ne, 0.0);
  for (auto& a : R_) a.assign(ne, 0.0);
  area_.assign(ne, 0.0);
  dt_e_.assign(ne, 0.0);
  ref_area_.assign(ne, 0.0);
  fe_.assign(ne * 36, 0.0);
  for (auto& a : f_prev_) a.assign(n, 0.0);
  for (auto& a : f_now_) a.assign(n, 0.0);
  for (auto& a : fx_prev_) a.assign(n, 0.0);
  for (auto& a : fx_now_) a.assign(n, 0.0);
  touched_ = nodes_of(quads_);
  scan_geometry(nodes);
  // Rotary inertia (5.8), from the reference geometry, added once at construction.
  const double t = opt_.thickness, kappa = opt_.shear_factor, nu = mat_.nu;
  const double g = kappa / (2.0 * (1.0 + nu));
  rot_ratio_.assign(ne, 1.0);
  kdrill_.assign(ne, 0.0);
  for (std::size_t e = 0; e < ne; ++e) {
    ref_area_[e] = area_[e];
    const double Ls = c_ * dt_e_[e];
    const double need =
        1.1 * (g * Ls * Ls + t * t / (3.0 * (1.0 - nu))) / (4.0 / (1.0 - nu * nu) - 4.0 * g);
    const double alpha = std::max(t * t / 12.0, opt_.rotary_scale * need);
    rot_ratio_[e] = std::min(1.0, std::sqrt(alpha / need));
    kdrill_[e] = opt_.drill * mat_.E * t * area_[e] * alpha / ((1.0 - nu * nu) * Ls * Ls);
    const double m4 = mat_.rho * t * area_[e] / 4.0;
    for (Index i : quads_[e]) rot_->inertia[i] += m4 * alpha;
  }
  for (std::size_t e = 0; e < ne; ++e) dt_e_[e] *= rot_ratio_[e];
  dt_min_ = *std::min_element(dt_e_.begin(), dt_e_.end());
}

void ShellSet::scan_geometry(const Nodes& nodes) {
  const std::size_t ne = quads_.size();
  double dtmin = 1e300;
  Index who = -1;
  int warped = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    double x[4][3];
    for (int I = 0; I < 4; ++I)
      for (int d = 0; d < 3; ++d) x[I][d] = nodes.x[d][quads_[e][I]];
    ShellFrame F;
    if (!make_frame(x, F)) {
      std::ostringstream msg;
      msg << "shell set '" << name_ << "': degenerate element " << e;
      throw SimulationFailure(SimulationFailure::Kind::setup, name_, static_cast<std::int64_t>(e),
                              0.0, msg.str());
    }
    double xl[4], yl[4], zl[4], xc[3] = {0, 0, 0};
    for (int I = 0; I < 4; ++I)
      for (int d = 0; d < 3; ++d) xc[d] += 0.25 * x[I][d];
    for (int I = 0; I < 4; ++I) {
      double r[3] = {x[I][0] - xc[0], x[I][1] - xc[1], x[I][2] - xc[2]};
      xl[I] = F.e[0][0] * r[0] + F.e[0][1] * r[1] + F.e[0][2] * r[2];
      yl[I] = F.e[1][0] * r[0] + F.e[1][1] * r[1] + F.e[1][2] * r[2];
      zl[I] = F.e[2][0] * r[0] + F.e[2][1] * r[1] + F.e[2][2] * r[2];
    }
    const double A = 0.5 * ((xl[2] - xl[0]) * (yl[3] - yl[1]) - (xl[3] - xl[1]) * (yl[2] - yl[0]));
    if (!(A > 0)) {
      std::ostringstream msg;
      msg << "shell set '" << name_ << "': element " << e << " has non-positive area " << A;
      throw SimulationFailure(SimulationFailure::Kind::setup, name_, static_cast<std::int64_t>(e),
                              0.0, msg.str());
    }
    area_[e] = A;
    dt_e_[e] = shell_length(x, A, opt_.isdo) / c_;
    if (dt_e_[e] < dtmin) {
      dtmin = dt_e_[e];
      who = static_cast<Index>(e);
    }
    const double wmax =
        std::max({std::abs(zl[0]), std::abs(zl[1]), std::abs(zl[2]), std::abs(zl[3])}) /
        std::sqrt(A);
    max_warp_ = std::max(max_warp_, wmax);
    if (wmax > opt_.warp_tolerance) ++warped;
  }
  n_warped_ = warped;
  dt_min_ = dtmin;
  dt_elem_ = who;
}

void ShellSet::add_mass(std::vector<double>& m) const {
  const double rt = mat_.rho * opt_.thickness;
  for (std::size_t e = 0; e < quads_.size(); ++e)
    for (Index i : quads_[e]) m[i] += rt * ref_area_[e] / 4.0;
}

void ShellSet::reset_history() {
  for (auto* a : {&s11_, &s22_, &s12_, &ep_, &qx_, &qy_}) std::fill(a->begin(), a->end(), 0.0);
  std::fill(sy_.begin(), sy_.end(), law_.yield_stress(0.0));
  for (auto& a : hg_) std::fill(a.begin(), a.end(), 0.0);
  for (auto& a : strain_) std::fill(a.begin(), a.end(), 0.0);
  for (auto& a : f_prev_) std::fill(a.begin(), a.end(), 0.0);
  for (auto& a : fx_prev_) std::fill(a.begin(), a.end(), 0.0);
  e_hg_ = e_int_ = e_ext_ = 0.0;
}

double ShellSet::stable_dt(const Nodes&) const { return dt_min_; }

std::string ShellSet::stable_dt_detail() const {
  return "element " + std::to_string(dt_elem_) + " (shell length / c, ISDO " +
         std::to_string(opt_.isdo) + ")";
}

std::array<double, 3> ShellSet::stress(Index e, int g) const {
  const std::size_t k = static_cast<std::size_t>(e) * nip_ + g;
  return {s11_[k], s22_[k], s12_[k]};
}

std::array<double, 3> ShellSet::surface_strain(Index e, int side) const {
  const double z = 0.5 * opt_.thickness * (side > 0 ? 1.0 : -1.0);
  // Local tensor components at the surface.
  const double exx = strain_[0][e] + z * strain_[3][e];
  const double eyy = strain_[1][e] + z * strain_[4][e];
  const double exy = 0.5 * (strain_[2][e] + z * strain_[5][e]);
  // eps_ij = sum_ab R_ai R_bj eps_ab, a, b in {1, 2} (the local in-plane axes).
  const double r1x = R_[0][e], r1y = R_[1][e], r2x = R_[3][e], r2y = R_[4][e];
  auto comp = [&](double ai, double bi, double aj, double bj) {
    // ai = R_1i, bi = R_2i
    return ai * aj * exx + (ai * bj + bi * aj) * exy + bi * bj * eyy;
  };
  return {comp(r1x, r2x, r1x, r2x), comp(r1y, r2y, r1y, r2y), 2.0 * comp(r1x, r2x, r1y, r2y)};
}

ShellSet::KernelConstants ShellSet::kernel_constants(double t) const {
  const double th = opt_.thickness, E = mat_.E, nu = mat_.nu, G = E / (2.0 * (1.0 + nu)),
               kappa = opt_.shear_factor;
  KernelConstants C;
  C.p = pressure_ ? pressure_(t) : 0.0;
  C.kGt = kappa * G * th;
  C.cB = opt_.hg_bending * E * th * th * th / 192.0;
  C.cW = opt_.hg_transverse * kappa * G * th * th * th / 12.0;
  C.cM = opt_.hg_membrane * E * th / 8.0;
  C.nu_el = law_.poisson_ratio();
  C.c0_el = law_.youngs_modulus() / (1.0 - C.nu_el * C.nu_el);
  C.G_el = law_.shear_modulus();
  return C;
}

// Through-thickness integration (5.3) and resultants (5.4): N = sum sigma w t/2,
// M = sum z sigma w t/2 (M conjugate to kappa: power = A (N.d_m + M.kappa + Q.gamma)).
// Elastic points (most of the plate, most of the time) are done here: the trial stress and
// yield test are PiecewiseLinearJ2::update_plane_stress's own expressions (same result to
// the bit), with sigma_y(eps_p) cached per point (sy_, it changes only on a plastic step)
// instead of a table search, a call and a zero-initialised result with a 3x3 tangent per
// point; plastic points go through the law's return map.
[[gnu::always_inline]] inline void ShellSet::integrate_thickness(std::size_t e, const ShellRates& r,
                                                                 double dt,
                                                                 const KernelConstants& C,
                                                                 double N[3], double M[3]) {
  const double th = opt_.thickness;
  for (int g = 0; g < nip_; ++g) {
    const std::size_t k = e * nip_ + g;
    const double z = 0.5 * th * zeta_[g], wt = 0.5 * th * weight_[g];
    const double de0 = (r.dxx + z * r.kxx) * dt, de1 = (r.dyy + z * r.kyy) * dt,
                 de2 = (r.gxy + z * r.kxy) * dt;
    const double t0 = s11_[k] + C.c0_el * (de0 + C.nu_el * de1),
                 t1 = s22_[k] + C.c0_el * (C.nu_el * de0 + de1), t2 = s12_[k] + C.G_el * de2;
    const double sum_tr = t0 + t1, dif_tr = t1 - t0, sy = sy_[k];
    const double a_tr = sum_tr * sum_tr / 6.0, b_tr = 0.5 * dif_tr * dif_tr + 2.0 * t2 * t2;
    double sig[3] = {t0, t1, t2};
    if (!(0.5 * (a_tr + b_tr) - sy * sy / 3.0 <= 0.0)) {
      const models::PlaneStressState st{models::Vec3<double>(s11_[k], s22_[k], s12_[k]), ep_[k]};
      const auto res = law_.update_plane_stress(st, models::Vec3<double>(de0, de1, de2), false);
      for (int c = 0; c < 3; ++c) sig[c] = res.stress[c];
      ep_[k] = res.eps_p;
      sy_[k] = law_.yield_stress(res.eps_p);
    }
    s11_[k] = sig[0];
    s22_[k] = sig[1];
    s12_[k] = sig[2];
    for (int c = 0; c < 3; ++c) {
      N[c] += wt * sig[c];
      M[c] += wt * z * sig[c];
    }
  }
}

// Hourglass control (5.5): gamma projection [FB81 eq. 72], stiffness form; the hourglass
// stresses of element e advanced by dt and their forces added to fl, ml.
[[gnu::always_inline]] inline void ShellSet::hourglass_forces(std::size_t e, const ShellElement& el,
                                                              const KernelConstants& KC, double dt,
                                                              double fl[4][3], double ml[4][3],
                                                              double& hg_work) {
  const double A = el.A, th = opt_.thickness, kappa = opt_.shear_factor;
  const double(*vl)[3] = el.vl;
  const double(*wl)[3] = el.wl;
  double gam[4], BB;
  hourglass_shape(el.xl, el.yl, el.B1, el.B2, gam, BB);
  double qd[5] = {0, 0, 0, 0, 0};
  for (int I = 0; I < 4; ++I) {
    qd[0] += gam[I] * wl[I][0];
    qd[1] += gam[I] * wl[I][1];
    qd[2] += gam[I] * vl[I][2];
    qd[3] += gam[I] * vl[I][0];
    qd[4] += gam[I] * vl[I][1];
  }
  const double chiang = opt_.chiang_bending ? 1.0 + 2.0 * kappa * A / (3.0 * th * th) : 1.0;
  const double C[5] = {KC.cB * A * BB * chiang, KC.cB * A * BB * chiang, KC.cW * BB, KC.cM * A * BB,
                       KC.cM * A * BB};
  double Qh[5];
  for (int c = 0; c < 5; ++c) {
    const double old = hg_[c][e];
    Qh[c] = old + dt * C[c] * qd[c];
    hg_[c][e] = Qh[c];
    hg_work += 0.5 * (old + Qh[c]) * qd[c] * dt;
  }
  for (int I = 0; I < 4; ++I) {
    ml[I][0] += gam[I] * Qh[0];
    ml[I][1] += gam[I] * Qh[1];
    fl[I][2] += gam[I] * Qh[2];
    fl[I][0] += gam[I] * Qh[3];
    fl[I][1] += gam[I] * Qh[4];
  }
}

// Drilling stabilisation (see ShellOptions::drill): relative drilling rate w3_I - Omega.
[[gnu::always_inline]] inline void ShellSet::drilling_forces(std::size_t e, const ShellElement& el,
                                                             double dt, double fl[4][3],
                                                             double ml[4][3], double& hg_work) {
  const double* B1 = el.B1;
  const double* B2 = el.B2;
  const double(*vl)[3] = el.vl;
  const double(*wl)[3] = el.wl;
  double Om = 0.0;
  for (int I = 0; I < 4; ++I) Om += 0.5 * (B1[I] * vl[I][1] - B2[I] * vl[I][0]);
  double msum = 0.0;
  for (int I = 0; I < 4; ++I) {
    const double rate = wl[I][2] - Om, old = hg_[5 + I][e];
    const double mz = old + dt * kdrill_[e] * rate;
    hg_[5 + I][e] = mz;
    hg_work += 0.5 * (old + mz) * rate * dt;
    ml[I][2] += mz;
    msum += mz;
  }
  // Power sum_I m_I (w3_I - Omega): the -msum Omega part acts on the translations.
  for (int I = 0; I < 4; ++I) {
    fl[I][0] += 0.5 * msum * B2[I];
    fl[I][1] -= 0.5 * msum * B1[I];
  }
}

// Element e at x^n with v^(n-1/2), w^(n-1/2): its stages in order, results into fe_, R_, area_,
// dt_e_. Returns false (nothing updated) for a degenerate or inverted element. C by value: a
// local copy the compiler knows no store in the loop can touch, so it keeps the constants in
// registers and compiles the loop as with plain locals (a reference reloads them after every
// store to a double array, and the schedule, and with it the FMA contractions, changes).
[[gnu::always_inline]] inline bool ShellSet::element_forces(std::size_t e, const Nodes& nodes,
                                                            double dt, const KernelConstants C,
                                                            double& hg_work, double& warp,
                                                            int& warped) {
  const Quad& q = quads_[e];
  const auto& W = rot_->w;
  double x[4][3], v[4][3], w[4][3];
  for (int I = 0; I < 4; ++I)
    for (int d = 0; d < 3; ++d) {
      x[I][d] = nodes.x[d][q[I]];
      v[I][d] = nodes.v[d][q[I]];
      w[I][d] = W[d][q[I]];
    }
  ShellFrame F;
  if (!make_frame(x, F)) return false;
  double xl[4], yl[4], zl[4], vl[4][3], wl[4][3];
  to_local(x, v, w, F, xl, yl, zl, vl, wl);
  double A, B1[4], B2[4];
  if (!shape_gradients(xl, yl, A, B1, B2)) return false;
  const ShellRates r = shell_rates(B1, B2, vl, wl);
  const ShellElement el{A, xl, yl, B1, B2, vl, wl};

  // Transverse shear: elastic, constant through the thickness, resultant Q = kappa G t gamma
  // (kappa applied once, to the resultant).
  qx_[e] += C.kGt * r.gxz * dt;
  qy_[e] += C.kGt * r.gyz * dt;
  strain_[0][e] += r.dxx * dt;
  strain_[1][e] += r.dyy * dt;
  strain_[2][e] += r.gxy * dt;
  strain_[3][e] += r.kxx * dt;
  strain_[4][e] += r.kyy * dt;
  strain_[5][e] += r.kxy * dt;
  double N[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  integrate_thickness(e, r, dt, C, N, M);
  double fl[4][3], ml[4][3];
  resultant_forces(A, B1, B2, N, M, qx_[e], qy_[e], fl, ml);
  hourglass_forces(e, el, C, dt, fl, ml, hg_work);
  if (kdrill_[e] > 0) drilling_forces(e, el, dt, fl, ml, hg_work);

  // Back to global: f = R^T f_local. Pressure p A/4 along e3.
  const auto& R = F.e;
  double* out = &fe_[e * 36];
  for (int I = 0; I < 4; ++I) {
    for (int d = 0; d < 3; ++d) {
      out[9 * I + d] = R[0][d] * fl[I][0] + R[1][d] * fl[I][1] + R[2][d] * fl[I][2];
      out[9 * I + 3 + d] = R[0][d] * ml[I][0] + R[1][d] * ml[I][1] + R[2][d] * ml[I][2];
      out[9 * I + 6 + d] = 0.25 * C.p * A * R[2][d];
    }
  }
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) R_[3 * a + d][e] = R[a][d];
  area_[e] = A;
  dt_e_[e] = shell_length(x, A, opt_.isdo) / c_ * rot_ratio_[e];
  const double wmax =
      std::max({std::abs(zl[0]), std::abs(zl[1]), std::abs(zl[2]), std::abs(zl[3])}) / std::sqrt(A);
  warp = std::max(warp, wmax);
  if (wmax > opt_.warp_tolerance) ++warped;
  return true;
}

// The kernel (docs/theory.md 5.1-5.5). One pass over elements writes each element's local
// results into fe_ (no scatter conflicts, so the loop is OpenMP-parallel), a second pass
// scatters them to the nodes.
void ShellSet::add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) {
  const std::size_t ne = quads_.size();
  const KernelConstants C = kernel_constants(t);
  double hg_work = 0.0, warp = 0.0;
  int warped = 0;
  bool bad = false;
  Index bad_e = -1;

#pragma omp parallel for schedule(static) reduction(+ : hg_work, warped) reduction(max : warp) if (ne > 4000)
  for (std::size_t e = 0; e < ne; ++e) {
    if (!element_forces(e, nodes, dt, C, hg_work, warp, warped)) {
#pragma omp critical
      {
        bad = true;
        bad_e = static_cast<Index>(e);
      }
    }
  }
  if (bad) {
    std::ostringstream msg;
    msg << "shell set '" << name_ << "': element " << bad_e
        << " degenerate or inverted at t = " << t << " ms";
    throw SimulationFailure(SimulationFailure::Kind::negative_jacobian, name_, bad_e, t, msg.str());
  }
  double dtmin = 1e300;
  Index who = -1;
  for (std::size_t e = 0; e < ne; ++e)
    if (dt_e_[e] < dtmin) {
      dtmin = dt_e_[e];
      who = static_cast<Index>(e);
    }
  dt_min_ = dtmin;
  dt_elem_ = who;
  n_warped_ = warped;
  max_warp_ = std::max(max_warp_, warp);
  scatter(nodes, dt, hg_work, de);
}

// Scatter of fe_ to the set's nodes, then the trapezoidal work sums of 6.5 over them.
void ShellSet::scatter(Nodes& nodes, double dt, double hg_work, EnergyIncrement& de) {
  const std::size_t ne = quads_.size();
  const auto& W = rot_->w;
  for (Index i : touched_) {
    for (auto& a : f_now_) a[i] = 0.0;
    for (auto& a : fx_now_) a[i] = 0.0;
  }
  for (std::size_t e = 0; e < ne; ++e) {
    const double* in = &fe_[e * 36];
    for (int I = 0; I < 4; ++I) {
      const Index n = quads_[e][I];
      for (int d = 0; d < 3; ++d) {
        f_now_[d][n] += in[9 * I + d];
        f_now_[3 + d][n] += in[9 * I + 3 + d];
        fx_now_[d][n] += in[9 * I + 6 + d];
      }
    }
  }
  double w_int = 0.0, w_ext = 0.0;
  for (Index i : touched_) {
    for (int d = 0; d < 3; ++d) {
      nodes.f[d][i] += fx_now_[d][i] - f_now_[d][i];
      rot_->mom[d][i] -= f_now_[3 + d][i];
      w_int += 0.5 * (f_prev_[d][i] + f_now_[d][i]) * nodes.v[d][i] * dt;
      w_int += 0.5 * (f_prev_[3 + d][i] + f_now_[3 + d][i]) * W[d][i] * dt;
      w_ext += 0.5 * (fx_prev_[d][i] + fx_now_[d][i]) * nodes.v[d][i] * dt;
    }
  }
  std::swap(f_prev_, f_now_);
  std::swap(fx_prev_, fx_now_);
  e_hg_ += hg_work;
  e_int_ += w_int - hg_work;
  e_ext_ += w_ext;
  de.internal += w_int - hg_work;
  de.hourglass += hg_work;
  de.external += w_ext;
}

// ----- rotations ---------------------------------------------------------------------------------
void ShellRotations::fix(const NodeSet& nodes) {
  for (Index i : nodes) st_->fixed.at(static_cast<std::size_t>(i)) = 1;
}

void ShellRotations::constrain_velocity(Nodes&, double t, double dt, EnergyIncrement& de) {
  auto& S = *st_;
  const bool first = t == 0.0 || dt_prev_ <= 0.0;
  const double dt_avg = first ? dt : 0.5 * (dt_prev_ + dt);
  const double cd = damping_ * dt_avg * 0.5, da = 1.0 / (1.0 + cd), db = 1.0 - cd;
  double ke_old = 0.0, ke = 0.0, loss = 0.0;
  const std::size_t n = S.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double I = S.inertia[i];
    if (!(I > 0)) continue;
    double w2old = 0.0, w2m = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double wo = S.w[d][i];
      double wn =
          cd > 0 ? (db * wo + dt_avg * S.mom[d][i] / I) * da : wo + dt_avg * S.mom[d][i] / I;
      if (S.fixed[i]) wn = 0.0;
      S.w[d][i] = wn;
      S.theta[d][i] += wn * dt;
      const double wm = 0.5 * (wo + wn);
      w2old += wo * wo;
      w2m += wm * wm;
      if (cd > 0 && !S.fixed[i]) loss += damping_ * I * wm * wm * dt_avg;
    }
    ke_old += 0.5 * I * w2old;
    ke += 0.5 * I * w2m;
  }
  for (auto& c : S.mom) std::fill(c.begin(), c.end(), 0.0);
  if (first) ke_ = ke_old;  // w^0 is taken as w^(-1/2) (6.1): its energy is the reference
  de.internal += (ke - ke_) + loss;
  ke_ = ke;
  e_damp_ += loss;
  dt_prev_ = dt;
}

// ----- nodal loads
// ---------------------------------------------------------------------------------
NodalLoads::NodalLoads(std::string name, NodeSet nodes, std::array<double, 3> force,
                       std::array<double, 3> moment, std::function<double(double)> scale,
                       std::shared_ptr<ShellRotationState> rotations)
    : name_(std::move(name)),
      nodes_(std::move(nodes)),
      F_(force),
      M_(moment),
      s_(std::move(scale)),
      rot_(std::move(rotations)) {
  if (!s_) throw std::invalid_argument("NodalLoads: no scale function");
  if (!rot_ && (M_[0] != 0 || M_[1] != 0 || M_[2] != 0))
    throw std::invalid_argument("NodalLoads: moments need a rotation state");
}

void NodalLoads::add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) {
  const double s = s_(t), sm = 0.5 * (s_prev_ + s);
  double w = 0.0;
  for (Index i : nodes_)
    for (int d = 0; d < 3; ++d) {
      nodes.f[d][i] += s * F_[d];
      w += sm * F_[d] * nodes.v[d][i] * dt;
      if (rot_) {
        rot_->mom[d][i] += s * M_[d];
        w += sm * M_[d] * rot_->w[d][i] * dt;
      }
    }
  s_prev_ = s;
  work_ += w;
  de.external += w;
}

// ----- convenience -------------------------------------------------------------------------------
Shells add_shells(Model& model, std::string name, QuadConnectivity quads,
                  const models::J2Material& material, ShellOptions options, ShellRotations* share) {
  ShellRotations* rot = share;
  if (!rot) {
    auto st = std::make_shared<ShellRotationState>(model.nodes().size());
    rot = &model.add_constraint(std::make_unique<ShellRotations>(name + "/rotations", st));
  }
  auto& set = model.add_set(std::make_unique<ShellSet>(
      std::move(name), model.nodes(), std::move(quads), material, options, rot->shared_state()));
  return {set, *rot};
}

void clamp(Model& model, Shells& shells, const NodeSet& nodes) {
  model.bc().fix(nodes, kDofAll);
  shells.rotations.fix(nodes);
}

}  // namespace calib::fe
