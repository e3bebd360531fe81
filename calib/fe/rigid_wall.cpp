#include "calib/fe/rigid_wall.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace calib::fe {

RigidWall::RigidWall(std::string name, Options options, std::vector<Index> slave_nodes)
    : name_(std::move(name)), opt_(std::move(options)), slaves_(std::move(slave_nodes)) {
  auto& n = opt_.normal;
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0)) throw std::invalid_argument("RigidWall: zero normal");
  for (double& c : n) c /= len;
  if (!(opt_.friction >= 0.0)) throw std::invalid_argument("RigidWall: friction must be >= 0");
  if (opt_.motion == Motion::free_mass && !(opt_.mass > 0.0))
    throw std::invalid_argument("RigidWall: free wall needs mass > 0");
  reset();
}

void RigidWall::reset() {
  V_ = opt_.motion == Motion::fixed ? 0.0 : opt_.velocity;
  if (opt_.motion == Motion::prescribed_velocity && opt_.velocity_of_time)
    V_ = opt_.velocity_of_time(0.0);
  V_before_ = V_;
  d_ = force_ = force_prev_ = impulse_ = dt_prev_ = 0.0;
  work_ = dissipated_ = friction_ = 0.0;
  ncontact_ = 0;
  vstar_.assign(slaves_.size(), 0.0);
  for (auto* a : {&R_, &R_prev_, &v_half_})
    for (auto& c : *a) c.assign(slaves_.size(), 0.0);
}

double RigidWall::kinetic_energy() const {
  if (opt_.motion != Motion::free_mass) return 0.0;
  const double Vm =
      dt_prev_ > 0.0 ? 0.5 * (V_before_ + V_) : V_;  // mean of the half steps, like the nodes
  return 0.5 * opt_.mass * Vm * Vm;
}

double RigidWall::gap(const Nodes& nodes, Index i) const {
  const auto& n = opt_.normal;
  const auto& p = opt_.point;
  return (nodes.x[0][i] - p[0]) * n[0] + (nodes.x[1][i] - p[1]) * n[1] +
         (nodes.x[2][i] - p[2]) * n[2] - d_;
}

void RigidWall::constrain_velocity(Nodes& nodes, double t, double dt, EnergyIncrement& de) {
  if (!(dt > 0.0)) return;
  const auto& n = opt_.normal;
  const std::size_t ns = slaves_.size();
  const double V_old = V_;  // V^(n-1/2)
  V_before_ = V_old;
  if (opt_.motion == Motion::prescribed_velocity && opt_.velocity_of_time)
    V_ = opt_.velocity_of_time(t + 0.5 * dt);
  // Impulse -> force at t^n with the integrator's averaged step (6.1; v^(-1/2) = v^0 at start).
  const double dt_avg = dt_prev_ > 0.0 ? 0.5 * (dt_prev_ + dt) : dt;

  // First step: the integrator takes v^0 as v^(-1/2) over a virtual step dt (6.1; Model uses
  // dt_avg = dt then). v^0 of the slaves is recovered from the trial velocity and the net force,
  // v^0 = v_trial - dt f/m (exact unless a boundary condition already overwrote the DOF), so the
  // first impact is booked with the same trapezoid as every later one.
  const bool first = !(dt_prev_ > 0.0);
  const double dt_prev = first ? dt : dt_prev_;
  if (first)
    for (std::size_t k = 0; k < ns; ++k) {
      const Index i = slaves_[k];
      for (int d = 0; d < 3; ++d)
        v_half_[d][k] =
            nodes.m[i] > 0.0 ? nodes.v[d][i] - dt * nodes.f[d][i] / nodes.m[i] : nodes.v[d][i];
    }

  // Threshold wall velocity of each slave: contact iff V > v* (header comment).
  for (std::size_t k = 0; k < ns; ++k) {
    const Index i = slaves_[k];
    const double vn = nodes.v[0][i] * n[0] + nodes.v[1][i] * n[1] + nodes.v[2][i] * n[2];
    vstar_[k] = nodes.m[i] > 0.0 ? vn + std::max(gap(nodes, i), 0.0) / dt
                                 : 1e300;  // massless: dependent node
  }

  if (opt_.motion == Motion::free_mass) {
    // Newton on h(V) from V_old: V <- (M V_old + sum m v*) / (M + sum m) over {v* < V}.
    const double M = opt_.mass;
    for (int it = 0; it < 1000; ++it) {
      double sm = 0.0, smv = 0.0;
      for (std::size_t k = 0; k < ns; ++k)
        if (vstar_[k] < V_) sm += nodes.m[slaves_[k]], smv += nodes.m[slaves_[k]] * vstar_[k];
      const double V_new = (M * V_old + smv) / (M + sm);
      if (!(V_new < V_)) break;  // consistent: no node changed side
      V_ = V_new;
    }
  }

  // Apply: normal velocity V - g+/dt, then Coulomb friction limited by the normal impulse.
  const double mu = opt_.friction;
  double J_total = 0.0;
  ncontact_ = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    const Index i = slaves_[k];
    for (int d = 0; d < 3; ++d) R_[d][k] = 0.0;
    if (!(vstar_[k] < V_)) continue;
    const double m = nodes.m[i];
    const double v[3] = {nodes.v[0][i], nodes.v[1][i], nodes.v[2][i]};
    const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    const double dvn = V_ - vstar_[k];  // > 0: v_new.n - v_trial.n
    const double J = m * dvn;
    const double vt[3] = {v[0] - vn * n[0], v[1] - vn * n[1], v[2] - vn * n[2]};
    const double vt_len = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    double scale = 1.0;  // factor on the tangential velocity
    if (mu >= 1.0) {
      scale = 0.0;  // FRIC = 1: no slip
    } else if (mu > 0.0 && vt_len > 0.0) {
      scale = std::max(0.0, 1.0 - mu * J / (m * vt_len));
    }
    const double vn_new = vn + dvn;
    for (int d = 0; d < 3; ++d) {
      const double vd = vn_new * n[d] + scale * vt[d];
      R_[d][k] = m * (vd - v[d]) / dt_avg;
      nodes.v[d][i] = vd;
    }
    J_total += J;
    ++ncontact_;
  }
  impulse_ = J_total;
  force_ = J_total / dt_avg;

  // Trapezoidal work over [t^(n-1), t^n] (header comment).
  double W_nodes = 0.0, W_fric = 0.0;
  for (std::size_t k = 0; k < ns; ++k) {
    double Rm[3], rn = 0.0, un = 0.0, w = 0.0;
    for (int d = 0; d < 3; ++d) {
      Rm[d] = 0.5 * (R_prev_[d][k] + R_[d][k]);
      w += Rm[d] * v_half_[d][k];
      rn += Rm[d] * n[d];
      un += v_half_[d][k] * n[d];
    }
    W_nodes += w * dt_prev;
    W_fric += (w - rn * un) * dt_prev;
  }
  const double W_in =
      opt_.motion == Motion::fixed ? 0.0 : 0.5 * (force_prev_ + force_) * V_old * dt_prev;
  work_ += W_in;
  dissipated_ += W_in - W_nodes;
  friction_ -= W_fric;
  de.external += W_in;
  de.contact += W_in - W_nodes;

  // Roll the state to the next cycle: v^(n+1/2) of the slaves, wall position at t^(n+1).
  for (std::size_t k = 0; k < ns; ++k)
    for (int d = 0; d < 3; ++d) v_half_[d][k] = nodes.v[d][slaves_[k]];
  std::swap(R_prev_, R_);
  force_prev_ = force_;
  dt_prev_ = dt;
  d_ += V_ * dt;
}

}  // namespace calib::fe
