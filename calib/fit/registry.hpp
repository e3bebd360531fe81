// Specimen registry: the names a fit definition may use for "specimen", each mapped to a
// factory that turns the experiment's "settings" object into a Simulator
//   MaterialSet -> simulated y at the requested abscissae (+ run statistics),
// so that the closed-form homogeneous responses, the FE homogeneous block and the paper's
// virtual tests (specimens/specimen.hpp) plug into the fit loop the same way (DESIGN.md:
// "a specimen knows nothing of Ceres").
//
// Contract of a Simulator:
//   - pure: the same MaterialSet and x give the same y (the fit caches by parameter vector,
//     and computes finite differences from pairs of calls);
//   - callable concurrently from several threads (the fit runs finite-difference columns in
//     parallel with OpenMP): no shared mutable state;
//   - x is in the specimen's abscissa quantity (x_quantity; the fit converts strain <-> stretch),
//     returned y in internal units (stress MPa, force N) of y_quantity;
//   - throws fe::SimulationFailure (or any std::runtime_error) when a run fails: the fit then
//     rejects the trial point (ceres cost function returns false) and counts it.
// A factory validates its settings and throws std::invalid_argument for unknown keys or bad
// values; it must not simulate (the definition is validated before any simulation).
//
// Built in (default_registry()):
//   homogeneous           closed-form MR nominal stress; settings {mode, compressible (true)}
//   fe_homogeneous_block  specimens/homogeneous_block.hpp; {mode, cells, transits, output_points}
//   cord_sheet_analytic   rubber uniaxial (incompressible closed form) + affine tension-only
//                         cords; {cords_per_mm2, layers_note}: a cheap cord-dominated test in
//                         which cord E and area enter only as E*A (identifiability tests)
//   tension_x, tension_y, compression_prism, compression_cylinder, drop_hammer, gas_gun
//                         specimens::simulate; settings {setup: fast|paper, speed, cords:
//                         none|shared_node|embedded, solver: explicit|static, refine,
//                         output_points, mass_damping, friction, cord_layers, ramp_time}
//
// Example:
//   auto reg = calib::fit::default_registry();
//   auto sim = reg.at("homogeneous").make({{"mode", "uniaxial"}});
//   auto out = sim(calib::models::MaterialSet{}, {1.5, 2.0});   // out.y
#pragma once

#include "models/material_set.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace calib::fit {

struct SimOutput {
  std::vector<double> y;
  long steps = 0;             // explicit cycles (0 for closed forms)
  double wall_seconds = 0.0;
  double volume_fraction = 0.0;  // cords built (reduced density for the cards), 0 if none
};

using Simulator = std::function<SimOutput(const models::MaterialSet&, const std::vector<double>& x)>;

struct SpecimenKind {
  std::string name;
  std::string description;
  std::string x_quantity;  // "stretch", "strain" or "displacement"
  std::string y_quantity;  // "stress" or "force"
  std::function<Simulator(const nlohmann::json& settings)> make;
};

class SpecimenRegistry {
 public:
  void add(SpecimenKind kind);                       // replaces a kind of the same name
  const SpecimenKind& at(const std::string& name) const;  // throws std::invalid_argument listing names
  bool has(const std::string& name) const { return kinds_.count(name) != 0; }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, SpecimenKind> kinds_;
};

// A fresh registry with the built-in kinds (a value: no global state).
SpecimenRegistry default_registry();

// Throws std::invalid_argument if `settings` is not an object or has a key outside `allowed`.
void check_keys(const nlohmann::json& settings, const std::vector<std::string>& allowed, const std::string& where);

}  // namespace calib::fit
