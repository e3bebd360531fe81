// The nodal state that every part of the explicit engine reads and writes, and the two
// interfaces through which element sets and constraints plug into the integrator.
//
// Structure of arrays: x[0][i], x[1][i], x[2][i] are the coordinates of node i, so that element
// kernels gather and scatter with unit stride per component. Units: calib::units (mm, ms, g, N).
//
// One explicit cycle (central differences, docs/theory.md 6.1), as the integrator runs it:
//   1. f = 0; every ForceSet adds f_ext - f_int into f (and its internal-energy increment);
//   2. every Constraint::transfer_forces() moves dependent-node forces to their masters
//      (embedded cords), then a = f / m on free nodes;
//   3. v(n+1/2) = v(n-1/2) + a dt; boundary conditions; then Constraint::constrain_velocity()
//      in order (rigid walls with momentum exchange, embedded-node kinematics);
//   4. x(n+1) = x(n) + v(n+1/2) dt; Constraint::constrain_position() (embedded nodes).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace calib::fe {

using Index = std::int32_t;

struct Nodes {
  std::array<std::vector<double>, 3> X;  // reference coordinates
  std::array<std::vector<double>, 3> x;  // current coordinates
  std::array<std::vector<double>, 3> v;  // velocities (half-step v^(n+1/2) between cycles)
  std::array<std::vector<double>, 3> f;  // net force accumulator for the current cycle
  std::vector<double> m;                 // lumped mass (sum over all sets, after transfer)

  std::size_t size() const { return m.size(); }

  Index add(double X0, double Y0, double Z0) {
    for (int d = 0; d < 3; ++d) {
      const double c = d == 0 ? X0 : d == 1 ? Y0 : Z0;
      X[d].push_back(c);
      x[d].push_back(c);
      v[d].push_back(0.0);
      f[d].push_back(0.0);
    }
    m.push_back(0.0);
    return static_cast<Index>(m.size() - 1);
  }
};

// Energy increments reported by one set during one cycle (mJ).
struct EnergyIncrement {
  double internal = 0.0;   // work of internal forces (strain energy change, incl. bulk viscosity)
  double hourglass = 0.0;  // hourglass-control work
  double external = 0.0;   // work of applied loads / prescribed motion / walls on the model
  double contact = 0.0;    // contact / wall work incl. friction, dissipated or stored
};

// An element set (hexes, cables, shells ...): adds its lumped mass once, and each cycle its
// forces. Virtual dispatch is per set per cycle, never per element.
class ForceSet {
 public:
  virtual ~ForceSet() = default;
  virtual std::string name() const = 0;
  virtual void add_mass(std::vector<double>& m) const = 0;
  // Adds (external - internal) forces at the current configuration to nodes.f.
  // dt is the step that led to the current x (for rates, bulk viscosity, energy increments).
  virtual void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) = 0;
  // Largest stable step of this set at the current configuration (before the safety factor).
  virtual double stable_dt(const Nodes& nodes) const = 0;
  // Which element controls stable_dt (for the "time step too small" failure message, so it can
  // name the element). Added by the explicit-engine issue; default: nothing to say.
  virtual std::string stable_dt_detail() const { return {}; }
};

// A kinematic constraint (embedded nodes, rigid walls, ties). Default hooks do nothing.
class Constraint {
 public:
  virtual ~Constraint() = default;
  virtual std::string name() const = 0;
  virtual void transfer_mass(std::vector<double>& /*m*/) const {}
  virtual void transfer_forces(Nodes& /*nodes*/) const {}
  virtual void constrain_velocity(Nodes& /*nodes*/, double /*t*/, double /*dt*/,
                                  EnergyIncrement& /*de*/) {}
  virtual void constrain_position(Nodes& /*nodes*/) const {}
  virtual double stable_dt(const Nodes& /*nodes*/) const { return 1e300; }
};

}  // namespace calib::fe
