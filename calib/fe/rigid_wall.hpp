// Planar rigid wall, LS-DYNA *RIGIDWALL_PLANAR (fixed) and *RIGIDWALL_PLANAR_MOVING (a wall of
// mass M with initial velocity V0 along its normal), as a kinematic constraint with momentum
// exchange (docs/theory.md 7.5). The drop hammer (M = 12 kg, V0 = 7 m/s) and the gas-gun
// impactor (0.385 kg, 50 m/s) of [KM07] §5; the specimen rests on a fixed wall at the far face.
// Both faces of a compression specimen can be walls (fixed bottom, moving top): two objects.
//
// Geometry: the wall plane passes through `point` (card XT, YT, ZT) displaced by d along the
// unit `normal` (H - T), which points toward the slave nodes. Gap of node i: g_i = (x_i - point).n
// - d.
//
// constrain_velocity (after the nodal velocity update, before the embedded-node kinematics):
//   a slave node contacts if, moving with its trial velocity for dt, it would cross the plane,
//   i.e. V > v*_i with v*_i = v_i.n + max(g_i, 0)/dt. Its normal velocity becomes
//   V - max(g_i, 0)/dt: it lands on the wall at the end of the step (a node already touching
//   moves with the wall, which is the card's "v_i.n = V"). A free wall then takes
//       V = (M V_old + sum_c m_c v*_c) / (M + sum_c m_c)      over the contacting set c,
//   which conserves normal momentum exactly. The set depends on V; this is Newton's method on
//   the convex, increasing h(V) = M (V - V_old) + sum_i m_i max(V - v*_i, 0), started from
//   V_old: it decreases V monotonically and stops, after finitely many steps, at the unique V
//   whose contacting set is consistent.
//   Friction, impulse level (FRIC): 0 < mu < 1 Coulomb, the tangential velocity of a contacting
//   node drops by at most mu J_n / m (J_n its normal impulse), to zero if that suffices;
//   mu >= 1 no slip (LS-DYNA's FRIC = 1); mu = 0 frictionless. The wall moves only along n.
//
// Outputs: force() = sum J_n / dt_avg (= M (V_old - V)/dt_avg for a free wall: the measured
// "load"; dt_avg = (dt^(n-1/2) + dt^(n+1/2))/2 as in the integrator's reactions),
// displacement() = integral of V dt, velocity().
// Energies: the impulses are forces R_i = m_i (v_new - v_trial)/dt_avg at t^n, and their work is
// booked with the trapezoidal rule over [t^(n-1), t^n] like every other force in the integrator
// (docs/theory.md 6.5, calib/fe/energy.hpp), so the balance stays O(dt^2) in sustained contact:
//   W_nodes = sum_i 1/2 (R_i^(n-1) + R_i^n) . v_i^(n-1/2) dt^(n-1/2)   work of the wall on the
//   nodes W_in    = 1/2 (Rn^(n-1) + Rn^n) V^(n-1/2) dt^(n-1/2)           work done by the moving
//   wall external += W_in (0 for a fixed wall)    contact += W_in - W_nodes (dissipated, incl.
//   friction)
// so the wall leaves E_kin + E_int + E_contact - E_ext unchanged, and for a free wall
// kinetic_energy() (1/2 M Vmean^2 at t^n) + work_on_model() stays at 1/2 M V0^2 to O(dt^2).
// On the first step v^0 serves as v^(-1/2) over a step dt (6.1), recovered as
// v_trial - dt f/m. A node whose velocity jumps in one step shows a one-cycle transient in any
// mean-of-half-steps kinetic energy (a quarter of its new kinetic energy for a node struck from
// rest); the books close again the next cycle: that is the measure, not a loss.
//
// Example (drop hammer above a block whose top face is at z = h):
//   RigidWall hammer("hammer", {.point = {0, 0, h}, .normal = {0, 0, -1}, .friction = 0.778,
//                    .motion = RigidWall::Motion::free_mass, .mass = 12e3, .velocity = 7.0},
//                    top_nodes);
//   RigidWall anvil("anvil", {.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.778},
//   bottom_nodes);
#pragma once

#include "calib/fe/nodes.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace calib::fe {

class RigidWall final : public Constraint {
 public:
  enum class Motion {
    fixed,                // *RIGIDWALL_PLANAR
    prescribed_velocity,  // infinite mass moving at velocity(t) along n (displacement-controlled
                          // platen)
    free_mass,            // *RIGIDWALL_PLANAR_MOVING: MASS, V0
  };
  struct Options {
    std::array<double, 3> point{0.0, 0.0, 0.0};
    std::array<double, 3> normal{0.0, 0.0, 1.0};  // normalised on construction
    double friction = 0.0;                        // FRIC
    Motion motion = Motion::fixed;
    double mass = 0.0;      // g, free_mass only
    double velocity = 0.0;  // mm/ms along n: V0 (free_mass) or the constant velocity (prescribed)
    std::function<double(double)>
        velocity_of_time{};  // prescribed only, evaluated at t^n + dt/2; overrides `velocity`
  };

  RigidWall(std::string name, Options options, std::vector<Index> slave_nodes);

  std::string name() const override { return name_; }
  void constrain_velocity(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  // Back to the initial state (position, V0, zero accumulators) for a fresh run of the model.
  void reset();

  const Options& options() const { return opt_; }
  const std::vector<Index>& slave_nodes() const { return slaves_; }
  double velocity() const { return V_; }       // V^(n+1/2), along n
  double displacement() const { return d_; }   // along n, at the end of the last step
  double force() const { return force_; }      // N, >= 0: the specimen pushing on the wall
  double impulse() const { return impulse_; }  // N ms, normal impulse of the last step
  std::size_t contact_count() const { return ncontact_; }
  double kinetic_energy() const;                      // 1/2 M Vmean^2 at t^n (free wall), else 0
  double work_on_model() const { return work_; }      // accumulated W
  double dissipation() const { return dissipated_; }  // accumulated W_in - W_nodes (incl. friction)
  double friction_dissipation() const { return friction_; }  // tangential part of -W_nodes
  // Signed gap of node i at the current x.
  double gap(const Nodes& nodes, Index i) const;

 private:
  std::string name_;
  Options opt_;
  std::vector<Index> slaves_;
  double V_ = 0.0, V_before_ = 0.0, d_ = 0.0;  // V^(n+1/2), V^(n-1/2) of the last step
  double force_ = 0.0, force_prev_ = 0.0, impulse_ = 0.0;
  double dt_prev_ = 0.0;  // dt^(n-1/2): 0 before the first step
  std::size_t ncontact_ = 0;
  double work_ = 0.0, dissipated_ = 0.0, friction_ = 0.0;
  std::vector<double> vstar_;                      // scratch, per slave
  std::array<std::vector<double>, 3> R_, R_prev_;  // contact force per slave at t^n, t^(n-1)
  std::array<std::vector<double>, 3> v_half_;      // v^(n-1/2) per slave (what this wall left)
};

}  // namespace calib::fe
