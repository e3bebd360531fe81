// The static-equilibrium path of the virtual laboratory (Setup::solver ==
// Solver::static_equilibrium): specimens::simulate() dispatches here. Internal to specimens/ (not
// part of the public API).
//
// The model is specimens::build()'s, unchanged; calib/fe/static (static_solver.hpp) solves it as
// a sequence of equilibrium states along the same prescribed motion: every prescribed-velocity
// DOF and the platen sit at the integral of their explicit velocity, so pseudo-time t is the
// explicit run's time and the curve is sampled at the same nominal strains. Differences from the
// explicit run, by construction: no inertia (no grip-node inertia in the tension reaction, no
// kinetic energy: the kinetic_internal column is 0) and STICK wall contact (the explicit walls
// have Coulomb friction Setup::friction = 0.778, [KM07] §5); Setup::friction = 0 gives
// frictionless walls on both paths (calib/fe/static/static_solver.hpp). What both paths measure
// alike is specimen_measures.hpp.
#pragma once

#include "specimens/specimen.hpp"

namespace calib::specimens::detail {

// Quasi-static tests only (impacts are dynamic: std::invalid_argument).
Result simulate_static(const models::MaterialSet& material, const Setup& setup,
                       const SimulateOptions& options);

}  // namespace calib::specimens::detail
