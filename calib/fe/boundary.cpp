#include "calib/fe/boundary.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace calib::fe {

VelocityHistory smooth_ramp(double v_final, double t_ramp) {
  if (!(t_ramp > 0)) return [v_final](double) { return v_final; };
  return [v_final, t_ramp](double t) {
    if (t <= 0) return 0.0;
    if (t >= t_ramp) return v_final;
    return v_final * 0.5 * (1.0 - std::cos(std::numbers::pi * t / t_ramp));
  };
}

VelocityHistory smooth_pulse(double v_peak, double tau) {
  return [v_peak, tau](double t) {
    if (t <= 0 || t >= tau) return 0.0;
    const double s = std::sin(std::numbers::pi * t / tau);
    return v_peak * s * s;
  };
}

void BoundaryConditions::fix(const NodeSet& nodes, unsigned dofs) {
  fixed_.push_back({nodes, dofs & kDofAll});
}

int BoundaryConditions::prescribe_velocity(const NodeSet& nodes, int dof, VelocityHistory v) {
  if (dof < 0 || dof > 2) throw std::invalid_argument("prescribe_velocity: dof must be 0, 1 or 2");
  prescribed_.push_back({nodes, dof, std::move(v)});
  return static_cast<int>(prescribed_.size()) - 1;
}

void BoundaryConditions::symmetry_plane(const NodeSet& nodes, const std::array<double, 3>& n) {
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) throw std::invalid_argument("symmetry_plane: zero normal");
  planes_.push_back({nodes, {n[0] / len, n[1] / len, n[2] / len}});
}

// R accumulates m (v_after - v_before) / dt_avg for every change made here, so a DOF touched by
// several conditions gets the total change (its reaction is what the last condition needed).
void BoundaryConditions::apply(Nodes& nodes, double t_mid, double dt_avg,
                               std::array<std::vector<double>, 3>& R) const {
  const double inv_dt = dt_avg > 0 ? 1.0 / dt_avg : 0.0;
  for (const auto& p : prescribed_) {
    const double v = p.v(t_mid);
    auto& vd = nodes.v[p.dof];
    for (Index n : p.nodes) {
      R[p.dof][n] += nodes.m[n] * (v - vd[n]) * inv_dt;
      vd[n] = v;
    }
  }
  for (const auto& pl : planes_)
    for (Index n : pl.nodes) {
      const double vn = nodes.v[0][n] * pl.n[0] + nodes.v[1][n] * pl.n[1] + nodes.v[2][n] * pl.n[2];
      for (int d = 0; d < 3; ++d) {
        R[d][n] -= nodes.m[n] * vn * pl.n[d] * inv_dt;
        nodes.v[d][n] -= vn * pl.n[d];
      }
    }
  for (const auto& f : fixed_)
    for (int d = 0; d < 3; ++d) {
      if (!(f.dofs & (1u << d))) continue;
      for (Index n : f.nodes) {
        R[d][n] -= nodes.m[n] * nodes.v[d][n] * inv_dt;
        nodes.v[d][n] = 0.0;
      }
    }
}

void BoundaryConditions::constrained_mask(std::size_t n,
                                          std::array<std::vector<unsigned char>, 3>& mask) const {
  for (auto& m : mask) m.assign(n, 0);
  for (const auto& p : prescribed_)
    for (Index i : p.nodes) mask[p.dof][i] = 1;
  for (const auto& pl : planes_)
    for (Index i : pl.nodes)
      for (int d = 0; d < 3; ++d)
        if (pl.n[d] != 0.0) mask[d][i] = 1;
  for (const auto& f : fixed_)
    for (int d = 0; d < 3; ++d)
      if (f.dofs & (1u << d))
        for (Index i : f.nodes) mask[d][i] = 1;
}

}  // namespace calib::fe
