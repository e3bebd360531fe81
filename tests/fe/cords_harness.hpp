// Shared by the cord tests: the paper's cord and rubber constants, and a bare central-difference
// loop over ForceSets and Constraints in the documented cycle order of calib/fe/nodes.hpp, for the
// cord tests that need no hex element (cable networks, embedding transfer, wall momentum exchange
// on free nodes). Whole-model tests use fe::Model.
#pragma once

#include "calib/fe/nodes.hpp"
#include "models/mooney_rivlin.hpp"

#include <cmath>
#include <vector>

namespace cords_test {

using calib::fe::Constraint;
using calib::fe::EnergyIncrement;
using calib::fe::ForceSet;
using calib::fe::Nodes;

// [KM07] Table 1: cord modulus (MPa) and area (mm^2), and the rubber matrix; both parts at the
// reduced density rho0 / (1 + r) with r = 0.49 (0.67 rho0, g/mm^3).
inline constexpr double kE = 250.0, kA = 3.0, kRho = 0.67 * 1.02e-3;
inline const calib::models::MooneyRivlin027<double> kRubber{0.5, 4.2, 0.495};

struct Harness {
  Nodes& nodes;
  std::vector<ForceSet*> sets;
  std::vector<Constraint*> constraints;
  EnergyIncrement total{};
  double t = 0.0;
  double dt_prev = 0.0;

  void init_mass() {
    for (auto& m : nodes.m) m = 0.0;
    for (auto* s : sets) s->add_mass(nodes.m);
    for (auto* c : constraints) c->transfer_mass(nodes.m);
  }

  double kinetic_energy() const {
    double k = 0.0;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      k += 0.5 * nodes.m[i] *
           (nodes.v[0][i] * nodes.v[0][i] + nodes.v[1][i] * nodes.v[1][i] +
            nodes.v[2][i] * nodes.v[2][i]);
    return k;
  }

  void step(double dt) {
    for (auto& f : nodes.f) std::fill(f.begin(), f.end(), 0.0);
    for (auto* s : sets) s->add_forces(nodes, t, dt_prev, total);
    for (auto* c : constraints) c->transfer_forces(nodes);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!(nodes.m[i] > 0.0)) continue;  // dependent node: set by its constraint
      for (int d = 0; d < 3; ++d) nodes.v[d][i] += nodes.f[d][i] / nodes.m[i] * dt;
    }
    for (auto* c : constraints) c->constrain_velocity(nodes, t, dt, total);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (int d = 0; d < 3; ++d) nodes.x[d][i] += nodes.v[d][i] * dt;
    for (auto* c : constraints) c->constrain_position(nodes);
    t += dt;
    dt_prev = dt;
  }
};

}  // namespace cords_test
