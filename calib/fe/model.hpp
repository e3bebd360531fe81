// Model: the explicit central-difference integrator (docs/theory.md 6.1) that owns the nodes,
// element sets, constraints and boundary conditions of one FE model and advances it in time.
//
// One cycle (the order of calib/fe/nodes.hpp, steps 5-6 and 8 added here):
//   1. f = 0; each ForceSet adds f_ext - f_int at x^n (and scans its stable step);
//   2. Constraint::transfer_forces(); a = f / m on nodes with mass;
//   3. dt^(n+1/2) = tssfac * min(set and constraint steps) (capped by dt_max);
//      v^(n+1/2) = v^(n-1/2) + a dt_avg, dt_avg = (dt^(n-1/2) + dt^(n+1/2)) / 2, with optional
//      mass-proportional damping (implicit in v: v+ (1 + a dt/2) = v- (1 - a dt/2) + dt f/m);
//   4. boundary conditions on v (prescribed velocity at t^n + dt/2, symmetry, fixed) and their
//      reactions; then Constraint::constrain_velocity() in order (walls, embedded nodes);
//   5. energies at t^n (energy.hpp) and failure checks (non-finite state, step below limit,
//      energy balance error over limit) -> SimulationFailure naming node/element and time;
//   6. x^(n+1) = x^n + v^(n+1/2) dt; Constraint::constrain_position(); t += dt.
// Initial velocities are the first half-step velocities (LS-DYNA convention, 6.1).
//
// Example (quasi-static uniaxial tension of a block, symmetric on three faces):
//   Model model;
//   auto blk = add_block(model.nodes(), {.nx = 4, .ny = 2, .nz = 2, .lx = 4, .ly = 2, .lz = 2});
//   model.add_hexes("rubber", blk.hexes, models::MooneyRivlin027<double>{0.5, 4.2,
//   0.495}, 1.02e-3); model.bc().fix(blk.face(Face::xmin), kDofX);
//   model.bc().fix(blk.face(Face::ymin), kDofY);
//   model.bc().fix(blk.face(Face::zmin), kDofZ);
//   model.bc().prescribe_velocity(blk.face(Face::xmax), 0, smooth_ramp(1.0, 0.2));
//   auto stats = model.run(4.0, Output::every_time(0.05), [&](const Model& m) {
//     curve.push_back({m.time(), m.reaction(blk.face(Face::xmax))[0]});
//   });
#pragma once

#include "calib/fe/boundary.hpp"
#include "calib/fe/energy.hpp"
#include "calib/fe/failure.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace calib::fe {

struct ModelOptions {
  double tssfac = 0.9;  // LS-DYNA default; the paper ran at half the default (6.3)
  double dt_max = std::numeric_limits<double>::infinity();  // ms
  double dt_min = 0.0;                                      // ms; abort below (absolute)
  double dt_min_ratio = 1e-2;        // abort when dt < ratio * first step (element collapsing)
  double mass_damping = 0.0;         // 1/ms, mass-proportional (quasi-static runs only)
  double energy_error_limit = 0.05;  // abort when |balance error| / scale exceeds this; <= 0 off
  double energy_check_floor = 0.0;   // mJ; no balance check while the scale is below this
  long energy_check_start = 100;     // steps; the startup (v^(-1/2) = v^0) error is O(dt / t)
};

// When the run() callback fires: every `steps` cycles or every `dt` ms of model time
// (whichever is set), plus at the start and the end.
struct Output {
  long steps = 0;
  double dt = 0.0;
  static Output every_steps(long n) { return {n, 0.0}; }
  static Output every_time(double dt) { return {0, dt}; }
};

struct RunStats {
  long steps = 0;
  double t_end = 0.0;  // ms reached
  double wall_seconds = 0.0;
  double dt_first = 0.0, dt_last = 0.0, dt_smallest = 0.0;  // ms
  double energy_error = 0.0;                                // relative_error() at the end
  double energy_ratio = 1.0;
};

class Model {
 public:
  explicit Model(ModelOptions options = {}) : opt_(options) {}
  Model(Nodes nodes, ModelOptions options) : nodes_(std::move(nodes)), opt_(options) {}

  Nodes& nodes() { return nodes_; }
  const Nodes& nodes() const { return nodes_; }
  ModelOptions& options() { return opt_; }
  BoundaryConditions& bc() { return bc_; }

  // Sets and constraints are owned by the model; references stay valid for its lifetime.
  template <class S> S& add_set(std::unique_ptr<S> set) {
    S& ref = *set;
    sets_.push_back(std::move(set));
    initialized_ = false;
    return ref;
  }
  template <class C> C& add_constraint(std::unique_ptr<C> c) {
    C& ref = *c;
    constraints_.push_back(std::move(c));
    initialized_ = false;
    return ref;
  }
  HexSet& add_hexes(std::string name, HexConnectivity hexes, RubberLaw law, double rho0,
                    BulkViscosity bulk_viscosity = {});

  const std::vector<std::unique_ptr<ForceSet>>& sets() const { return sets_; }
  const std::vector<std::unique_ptr<Constraint>>& constraints() const { return constraints_; }

  // Initial velocity of a node set (before the first step).
  void set_initial_velocity(const NodeSet& nodes, const std::array<double, 3>& v);

  // Lumped mass (sets, then constraint transfer), time and energies reset to t = 0 with the
  // current x and v. run() and step() call it when needed; call it again after changing a
  // density. Throws SimulationFailure(setup) if a set's reference data are invalid.
  void initialize();

  // One cycle; returns the step dt^(n+1/2) taken: the stable step, or dt_cap if smaller (run()
  // uses it to land on t_end exactly; the too-small-step check applies to the stable step).
  double step(double dt_cap = std::numeric_limits<double>::infinity());

  // Advances to exactly t_end (the last step is shortened), calling `callback` at the output
  // times (the first cycle at or after each), at the start and at the end; the callback may
  // call stop(). Throws SimulationFailure on any failure check.
  RunStats run(double t_end, Output output = {}, const std::function<void(Model&)>& callback = {});
  void stop() { stop_requested_ = true; }

  // After step(): x, v and time() are at t^(n+1) (v at n+1/2), while energies(), reaction()
  // and net_force() belong to the force evaluation at t^n = output_time(), whose positions are
  // position_at_output(). Curves must pair forces with those positions, not with x.
  double time() const { return t_; }
  double output_time() const { return t_ - dt_; }
  double position_at_output(Index node, int d) const {
    return nodes_.x[d][node] - nodes_.v[d][node] * dt_;
  }
  double dt() const { return dt_; }  // last step taken (dt^(n-1/2) after step())
  long steps() const { return nsteps_; }
  const EnergyReport& energies() const { return energy_; }
  double total_mass() const;

  // Sum over the node set of the boundary-condition reaction forces at the last completed
  // cycle (N): the force the supports / prescribed motion exert on the model.
  std::array<double, 3> reaction(const NodeSet& nodes) const;
  // Sum over the node set of the net nodal force f (f_ext - f_int + constraints) of the last
  // cycle, before boundary conditions.
  std::array<double, 3> net_force(const NodeSet& nodes) const;

 private:
  // The stages of step(), in its order (the cycle at the top of this file).
  EnergyIncrement evaluate_forces();                                         // 1-2
  double stable_step();                                                      // 3, checked
  void update_velocities(double dt_avg, double cd);                          // 3
  void apply_constraints(double dt, double dt_avg, EnergyIncrement& cycle);  // 4
  void book_energies(const EnergyIncrement& cycle, double cd);               // 5
  void advance_positions(double dt);                                         // 6
  void check_state() const;

  Nodes nodes_;
  ModelOptions opt_;
  BoundaryConditions bc_;
  std::vector<std::unique_ptr<ForceSet>> sets_;
  std::vector<std::unique_ptr<Constraint>> constraints_;

  bool initialized_ = false;
  bool stop_requested_ = false;
  double t_ = 0.0, dt_ = 0.0, dt_first_ = 0.0, dt_smallest_ = 0.0;
  long nsteps_ = 0;
  EnergyReport energy_;

  // Per-DOF work arrays (SoA like Nodes).
  std::array<std::vector<double>, 3> v_old_, R_, R_prev_, fd_, fd_prev_, f_last_;
  std::array<std::vector<unsigned char>, 3> bc_mask_;
};

}  // namespace calib::fe
