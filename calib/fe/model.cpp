#include "calib/fe/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace calib::fe {

HexSet& Model::add_hexes(std::string name, HexConnectivity hexes, RubberLaw law, double rho0,
                         BulkViscosity bv) {
  return add_set(
      std::make_unique<HexSet>(std::move(name), nodes_, std::move(hexes), law, rho0, bv));
}

void Model::set_initial_velocity(const NodeSet& nodes, const std::array<double, 3>& v) {
  for (Index n : nodes)
    for (int d = 0; d < 3; ++d) nodes_.v[d][n] = v[d];
}

double Model::total_mass() const {
  double m = 0.0;
  for (double mi : nodes_.m) m += mi;
  return m;
}

void Model::initialize() {
  const std::size_t n = nodes_.size();
  nodes_.m.assign(n, 0.0);
  for (auto& s : sets_) {
    s->add_mass(nodes_.m);
    if (auto* h = dynamic_cast<HexSet*>(s.get())) h->reset_history();
  }
  for (auto& c : constraints_) c->transfer_mass(nodes_.m);
  for (auto* a : {&v_old_, &R_, &R_prev_, &fd_, &fd_prev_, &f_last_})
    for (auto& comp : *a) comp.assign(n, 0.0);
  bc_.constrained_mask(n, bc_mask_);
  t_ = 0.0;
  dt_ = 0.0;
  dt_first_ = 0.0;
  dt_smallest_ = 0.0;
  nsteps_ = 0;
  energy_ = EnergyReport{};
  energy_.internal_per_set.assign(sets_.size(), 0.0);
  energy_.contact_per_constraint.assign(constraints_.size(), 0.0);
  double ek = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) ek += 0.5 * nodes_.m[i] * nodes_.v[d][i] * nodes_.v[d][i];
  energy_.kinetic = ek;
  energy_.initial = ek;  // internal energy is counted from the reference state (0)
  energy_.scale = std::abs(ek);
  initialized_ = true;
}

// 1. forces at x^n (sets also scan their stable step here); 2. dependent-node forces to their
// masters, then the finiteness check of the net force.
[[gnu::always_inline]] inline EnergyIncrement Model::evaluate_forces() {
  const std::size_t n = nodes_.size();
  auto& f = nodes_.f;
  for (auto& comp : f) std::fill(comp.begin(), comp.end(), 0.0);
  EnergyIncrement cycle;
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    EnergyIncrement de;
    sets_[k]->add_forces(nodes_, t_, dt_, de);
    energy_.internal_per_set[k] += de.internal;
    cycle.internal += de.internal;
    cycle.hourglass += de.hourglass;
    cycle.external += de.external;
    cycle.contact += de.contact;
  }
  for (auto& c : constraints_) c->transfer_forces(nodes_);
  for (int d = 0; d < 3; ++d) f_last_[d] = f[d];
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(f[d][i])) {
        std::ostringstream msg;
        msg << "non-finite force at node " << i << " (component " << d << ", f = " << f[d][i]
            << ") at t = " << t_ << " ms";
        throw SimulationFailure(SimulationFailure::Kind::not_finite, "nodes",
                                static_cast<std::int64_t>(i), t_, msg.str());
      }
  return cycle;
}

// 3. the stable step tssfac * min over sets and constraints (capped by dt_max), checked against
// the limits. The name of the controlling set / constraint is only built when a failure is
// reported: s->name() and stable_dt_detail() format strings (std::to_string) and cost more than
// the rest of the step for a one-element model.
[[gnu::always_inline]] inline double Model::stable_step() {
  double dt_new = opt_.dt_max;
  int who_set = -1, who_con = -1;
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const double d = opt_.tssfac * sets_[k]->stable_dt(nodes_);
    if (d < dt_new) {
      dt_new = d;
      who_set = static_cast<int>(k);
    }
  }
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const double d = opt_.tssfac * constraints_[k]->stable_dt(nodes_);
    if (d < dt_new) {
      dt_new = d;
      who_con = static_cast<int>(k);
    }
  }
  const auto who = [&]() -> std::string {
    if (who_con >= 0) return constraints_[who_con]->name();
    if (who_set < 0) return {};
    const auto& s = sets_[who_set];
    const std::string detail = s->stable_dt_detail();
    return s->name() + (detail.empty() ? "" : ": " + detail);
  };
  if (!(dt_new > 0) || !std::isfinite(dt_new)) {
    const std::string w = who();
    throw SimulationFailure(SimulationFailure::Kind::time_step_too_small, w, -1, t_,
                            "time step " + std::to_string(dt_new) +
                                " ms is not positive and finite at t = " + std::to_string(t_) +
                                " ms (" + w + ")");
  }
  if (nsteps_ == 0) dt_first_ = dt_new;
  if (dt_new < opt_.dt_min || dt_new < opt_.dt_min_ratio * dt_first_) {
    const std::string w = who();
    std::ostringstream msg;
    msg << "time step " << dt_new << " ms fell below the limit (dt_min " << opt_.dt_min << " ms, "
        << opt_.dt_min_ratio << " x first step " << dt_first_ << " ms) at t = " << t_
        << " ms; controlled by " << w;
    throw SimulationFailure(SimulationFailure::Kind::time_step_too_small, w, -1, t_, msg.str());
  }
  return dt_new;
}

// 3. v^(n+1/2) = v^(n-1/2) + dt_avg f / m, with the implicit mass-proportional damping of
// ModelOptions::mass_damping (cd = c dt_avg / 2) on the unconstrained DOFs.
[[gnu::always_inline]] inline void Model::update_velocities(double dt_avg, double cd) {
  const std::size_t n = nodes_.size();
  const auto& f = nodes_.f;
  const double damp_a = 1.0 / (1.0 + cd), damp_b = (1.0 - cd);
  for (int d = 0; d < 3; ++d) {
    auto& v = nodes_.v[d];
    v_old_[d] = v;
    const auto& mask = bc_mask_[d];
    for (std::size_t i = 0; i < n; ++i) {
      const double m = nodes_.m[i];
      if (!(m > 0)) continue;  // dependent (embedded) nodes: set by their constraint
      const double acc = f[d][i] / m;
      if (cd > 0 && !mask[i])
        v[i] = (damp_b * v[i] + dt_avg * acc) * damp_a;
      else
        v[i] += dt_avg * acc;
    }
  }
}

// 4. boundary conditions (with reactions), then constraints; their energy increments join the
// cycle's.
[[gnu::always_inline]] inline void Model::apply_constraints(double dt, double dt_avg,
                                                            EnergyIncrement& cycle) {
  for (int d = 0; d < 3; ++d) std::fill(R_[d].begin(), R_[d].end(), 0.0);
  bc_.apply(nodes_, t_ + 0.5 * dt, dt_avg, R_);
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    EnergyIncrement de;
    constraints_[k]->constrain_velocity(nodes_, t_, dt, de);
    energy_.contact_per_constraint[k] += de.contact + de.external;
    cycle.contact += de.contact;
    cycle.external += de.external;
    cycle.hourglass += de.hourglass;
    cycle.internal += de.internal;
  }
}

// 5. energies at t^n: trapezoidal work over [t^(n-1), t^n] with du = v^(n-1/2) dt^(n-1/2).
[[gnu::always_inline]] inline void Model::book_energies(const EnergyIncrement& cycle, double cd) {
  const std::size_t n = nodes_.size();
  double ek = 0.0, w_reac = 0.0, w_damp = 0.0;
  for (int d = 0; d < 3; ++d) {
    const auto& v = nodes_.v[d];
    const auto& vo = v_old_[d];
    const auto& mask = bc_mask_[d];
    for (std::size_t i = 0; i < n; ++i) {
      const double vm = 0.5 * (v[i] + vo[i]);
      ek += 0.5 * nodes_.m[i] * vm * vm;
      const double du = vo[i] * dt_;
      w_reac += 0.5 * (R_prev_[d][i] + R_[d][i]) * du;
      fd_[d][i] = (cd > 0 && !mask[i]) ? -opt_.mass_damping * nodes_.m[i] * vm : 0.0;
      w_damp -= 0.5 * (fd_prev_[d][i] + fd_[d][i]) * du;
    }
  }
  if (nsteps_ == 0) {
    w_reac = 0.0;
    w_damp = 0.0;
  }
  energy_.kinetic = ek;
  energy_.internal += cycle.internal;
  energy_.hourglass += cycle.hourglass;
  energy_.contact += cycle.contact;
  energy_.external += cycle.external + w_reac;
  energy_.damping += w_damp;
  energy_.scale =
      std::max({energy_.scale,
                std::abs(ek) + std::abs(energy_.internal) + std::abs(energy_.hourglass) +
                    std::abs(energy_.contact) + std::abs(energy_.damping),
                std::abs(energy_.external)});
  std::swap(R_prev_, R_);
  std::swap(fd_prev_, fd_);
}

// 6. x^(n+1) = x^n + dt v^(n+1/2), then the constraints' position corrections.
[[gnu::always_inline]] inline void Model::advance_positions(double dt) {
  const std::size_t n = nodes_.size();
  for (int d = 0; d < 3; ++d) {
    auto& x = nodes_.x[d];
    const auto& v = nodes_.v[d];
    for (std::size_t i = 0; i < n; ++i) x[i] += v[i] * dt;
  }
  for (auto& c : constraints_) c->constrain_position(nodes_);
}

// One cycle: the stages above in order (the cycle at the top of model.hpp), inlined so that a
// one-element model (the fit's homogeneous block) pays no call per stage.
double Model::step(double dt_cap) {
  if (!initialized_) initialize();
  EnergyIncrement cycle = evaluate_forces();
  const double dt_stable = stable_step();
  const double dt_new = std::min(dt_stable, dt_cap);
  const double dt_avg = nsteps_ == 0 ? dt_new : 0.5 * (dt_ + dt_new);  // v^(-1/2) = v^0 (6.1)
  const double cd = opt_.mass_damping * dt_avg * 0.5;
  update_velocities(dt_avg, cd);
  apply_constraints(dt_new, dt_avg, cycle);
  book_energies(cycle, cd);
  check_state();
  advance_positions(dt_new);
  t_ += dt_new;
  dt_ = dt_new;
  dt_smallest_ = nsteps_ == 0 ? dt_stable : std::min(dt_smallest_, dt_stable);
  ++nsteps_;
  return dt_new;
}

void Model::check_state() const {
  const std::size_t n = nodes_.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(nodes_.v[d][i]) || !std::isfinite(nodes_.x[d][i])) {
        std::ostringstream msg;
        msg << "non-finite state at node " << i << " (component " << d << ", v = " << nodes_.v[d][i]
            << ", x = " << nodes_.x[d][i] << ", f = " << f_last_[d][i] << ") at t = " << t_
            << " ms";
        throw SimulationFailure(SimulationFailure::Kind::not_finite, "nodes",
                                static_cast<std::int64_t>(i), t_, msg.str());
      }
  if (opt_.energy_error_limit > 0 && nsteps_ >= opt_.energy_check_start &&
      energy_.scale > opt_.energy_check_floor &&
      energy_.relative_error() > opt_.energy_error_limit) {
    std::ostringstream msg;
    msg << "energy balance error " << energy_.balance_error() << " mJ ("
        << 100 * energy_.relative_error() << " % of " << energy_.scale << " mJ, limit "
        << 100 * opt_.energy_error_limit << " %) at t = " << t_ << " ms: kinetic "
        << energy_.kinetic << ", internal " << energy_.internal << ", external " << energy_.external
        << ", contact " << energy_.contact << ", damping " << energy_.damping;
    throw SimulationFailure(SimulationFailure::Kind::energy_balance, "model", -1, t_, msg.str());
  }
}

RunStats Model::run(double t_end, Output output, const std::function<void(Model&)>& callback) {
  if (!initialized_) initialize();
  stop_requested_ = false;
  const auto t0 = std::chrono::steady_clock::now();
  const long n0 = nsteps_;
  double next_out = t_ + output.dt;
  long last_out_step = nsteps_;
  if (callback) callback(*this);
  // Stop within a relative 1e-12 of t_end rather than take a round-off-sized last step.
  while (t_end - t_ > 1e-12 * std::max(1.0, std::abs(t_end)) && !stop_requested_) {
    step(t_end - t_);
    bool out = false;
    if (output.steps > 0 && nsteps_ - last_out_step >= output.steps) out = true;
    if (output.dt > 0 && t_ >= next_out) {
      out = true;
      while (next_out <= t_) next_out += output.dt;
    }
    if (callback && out && t_end - t_ > 1e-12 * std::max(1.0, std::abs(t_end))) {
      last_out_step = nsteps_;
      callback(*this);
    }
  }
  if (callback) callback(*this);
  RunStats st;
  st.steps = nsteps_ - n0;
  st.t_end = t_;
  st.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.dt_first = dt_first_;
  st.dt_last = dt_;
  st.dt_smallest = dt_smallest_;
  st.energy_error = energy_.relative_error();
  st.energy_ratio = energy_.ratio();
  return st;
}

std::array<double, 3> Model::reaction(const NodeSet& nodes) const {
  std::array<double, 3> r{0, 0, 0};
  for (Index i : nodes)
    for (int d = 0; d < 3; ++d) r[d] += R_prev_[d][i];  // swapped: R_prev_ holds the last cycle
  return r;
}

std::array<double, 3> Model::net_force(const NodeSet& nodes) const {
  std::array<double, 3> r{0, 0, 0};
  for (Index i : nodes)
    for (int d = 0; d < 3; ++d) r[d] += f_last_[d][i];
  return r;
}

}  // namespace calib::fe
