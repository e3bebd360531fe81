#include "calib/fe/cable.hpp"

#include <algorithm>
#include <stdexcept>

namespace calib::fe {

namespace {
double distance(const std::array<std::vector<double>, 3>& x, Index a, Index b) {
  const double dx = x[0][b] - x[0][a], dy = x[1][b] - x[1][a], dz = x[2][b] - x[2][a];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
}  // namespace

CableSet::CableSet(std::string name, models::CableLaw<double> law, double density)
    : name_(std::move(name)), law_(std::move(law)), rho_(density) {
  if (!(rho_ >= 0.0)) throw std::invalid_argument("CableSet: density must be >= 0");
}

Index CableSet::add(const Nodes& nodes, Index n1, Index n2) {
  const auto n = static_cast<Index>(nodes.size());
  if (n1 < 0 || n2 < 0 || n1 >= n || n2 >= n || n1 == n2)
    throw std::invalid_argument("CableSet::add: bad node ids");
  const double L0 = distance(nodes.X, n1, n2);
  law_.validate(L0);
  n1_.push_back(n1);
  n2_.push_back(n2);
  L0_.push_back(L0);
  // Energy increments are measured from the reference state (internal_energy() doc), so the
  // "previous" length and force start at L0 whatever the current x.
  L_.push_back(L0);
  F_.push_back(law_.force(L0, L0));
  return static_cast<Index>(n1_.size() - 1);
}

void CableSet::add_mass(std::vector<double>& m) const {
  // 3.2: rho CA L0 per element, half to each end.
  for (std::size_t e = 0; e < size(); ++e) {
    const double half = 0.5 * element_mass(e);
    m[n1_[e]] += half;
    m[n2_[e]] += half;
  }
}

double CableSet::total_mass() const {
  double s = 0.0;
  for (std::size_t e = 0; e < size(); ++e) s += element_mass(e);
  return s;
}

void CableSet::add_forces(Nodes& nodes, double /*t*/, double /*dt*/, EnergyIncrement& de) {
  auto& x = nodes.x;
  auto& f = nodes.f;
  double dE = 0.0;
  for (std::size_t e = 0; e < size(); ++e) {
    const Index a = n1_[e], b = n2_[e];
    const double d0 = x[0][b] - x[0][a], d1 = x[1][b] - x[1][a], d2 = x[2][b] - x[2][a];
    const double L = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    const double F = law_.force(L, L0_[e]);
    // 3.1: trapezoidal work of the axial force over this step's length change.
    dE += 0.5 * (F_[e] + F) * (L - L_[e]);
    L_[e] = L;
    F_[e] = F;
    if (F == 0.0 || L == 0.0) continue;
    const double s = F / L;  // F n = F d / L
    f[0][a] += s * d0;
    f[1][a] += s * d1;
    f[2][a] += s * d2;
    f[0][b] -= s * d0;
    f[1][b] -= s * d1;
    f[2][b] -= s * d2;
  }
  energy_ += dE;
  de.internal += dE;
}

double CableSet::stable_dt(const Nodes& nodes) const {
  double dt = 1e300;
  for (std::size_t e = 0; e < size(); ++e) {
    const double m1 = nodes.m[n1_[e]], m2 = nodes.m[n2_[e]];
    // Zero mass = dependent (embedded) end, whose step EmbeddedCords::stable_dt() gives.
    if (!(m1 > 0.0) || !(m2 > 0.0)) continue;
    const double K = max_stiffness(e);
    if (!(K > 0.0)) continue;
    dt = std::min(dt, 2.0 * std::sqrt(m1 * m2 / ((m1 + m2) * K)));  // 3.3
  }
  return dt;
}

double CableSet::tangent_stiffness(std::size_t e, double L) const {
  const double L0 = L0_[e];
  const double Lr = law_.rest_length(L0);
  // Unclipped force and its slope on the branch models::CableLaw::force() evaluates.
  double Fu = 0.0, slope = 0.0;
  if (!law_.tabulated()) {
    slope = law_.stiffness(L0);
    Fu = law_.F0 + slope * (L - Lr);
  } else {
    // The segment curve_sigma() picks at this strain (end lines extrapolated).
    const double eps = (L - Lr) / Lr;
    const auto& es = law_.curve_strain;
    const auto& ss = law_.curve_stress;
    std::size_t i = 1;
    while (i + 1 < es.size() && eps > es[i]) ++i;
    slope = law_.area * (ss[i] - ss[i - 1]) / (es[i] - es[i - 1]) / Lr;
    Fu = law_.area * law_.curve_sigma(eps);
  }
  if (Fu > 0.0) return slope;
  // Exactly at the kink of max(Fu, 0) (a cord at its rest length: every cord of the reference
  // state) take the loading branch, the right derivative: the first Newton step of a tension
  // test then sees the cords instead of finding them by overshooting. Slack otherwise.
  if (Fu == 0.0 && slope > 0.0) return slope;
  return 0.0;
}

std::array<double, 9> CableSet::stiffness_block(const Nodes& nodes, std::size_t e) const {
  const auto& x = nodes.x;
  const Index a = n1_[e], b = n2_[e];
  const double d[3] = {x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]};
  const double L = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  std::array<double, 9> K{};
  if (L == 0.0) return K;  // add_forces applies no force either
  const double F = law_.force(L, L0_[e]);
  const double kt = tangent_stiffness(e, L), sg = F / L;
  if (!(F > 0.0) && !(kt > 0.0)) return K;  // slack
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double nn = d[i] * d[j] / (L * L);
      K[3 * i + j] = kt * nn + sg * ((i == j ? 1.0 : 0.0) - nn);
    }
  return K;
}

void CableSet::reset_history() {
  for (std::size_t e = 0; e < size(); ++e) {
    L_[e] = L0_[e];
    F_[e] = law_.force(L0_[e], L0_[e]);
  }
  energy_ = 0.0;
}

double CableSet::strain_energy() const {
  double s = 0.0;
  for (std::size_t e = 0; e < size(); ++e) s += law_.energy(L_[e], L0_[e]);
  return s;
}

double CableSet::force_on_nodes(const Nodes& nodes, std::span<const char> on, int dir) const {
  const auto& x = nodes.x;
  double s = 0.0;
  for (std::size_t e = 0; e < size(); ++e) {
    const Index a = n1_[e], b = n2_[e];
    if (!on[a] && !on[b]) continue;
    const double L = distance(x, a, b);
    if (L == 0.0) continue;
    const double comp = F_[e] * (x[dir][b] - x[dir][a]) / L;  // F n_dir: force on end a
    if (on[a]) s += comp;
    if (on[b]) s -= comp;
  }
  return s;
}

}  // namespace calib::fe
