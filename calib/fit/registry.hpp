// Specimen registry: the names a fit definition may use for "specimen", each mapped to a
// factory that turns the experiment's "settings" object into a Simulator
//   MaterialSet -> simulated y at the requested abscissae (+ run statistics),
// so that the closed-form homogeneous responses, the FE homogeneous block and the paper's
// virtual tests (specimens/specimen.hpp) plug into the fit loop the same way (docs/design.md:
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
//     rejects the trial point (ceres cost function returns false) and counts it;
//   - a run that is no longer quasi-static from some abscissa on says so in
//     SimOutput::quasi_static_until (the fit's guard, definition.hpp "quasi_static").
// A factory validates its settings and throws std::invalid_argument for unknown keys or bad
// values; it must not simulate (the definition is validated before any simulation).
//
// Built in (default_registry()):
//   homogeneous           closed-form nominal stress of the material's rubber law
//                         (models/rubber_law.hpp); settings {mode, compressible (true)}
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

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace calib::fit {

struct SimOutput {
  std::vector<double> y;
  long steps = 0;  // explicit cycles (0 for closed forms)
  double wall_seconds = 0.0;
  double volume_fraction = 0.0;  // cords built (reduced density for the cards), 0 if none
  // Quasi-static specimens (specimens::RunStats::verdict): the abscissa (x's quantity) of the
  // first output point at which the run is no longer quasi-static, +infinity while it stays so;
  // why (the criterion and its measured value); and whether the curve ends there (the static
  // path's Newton failed: the y past it are the last value, not a result).
  double quasi_static_until = std::numeric_limits<double>::infinity();
  std::string quasi_static_reason;
  bool ends_early = false;
};

using Simulator =
    std::function<SimOutput(const models::MaterialSet&, const std::vector<double>& x)>;

struct SpecimenKind {
  std::string name;
  std::string description;
  std::string x_quantity;  // "stretch", "strain" or "displacement"
  std::string y_quantity;  // "stress" or "force"
  std::function<Simulator(const nlohmann::json& settings)> make;
};

class SpecimenRegistry {
 public:
  void add(SpecimenKind kind);  // replaces a kind of the same name
  const SpecimenKind& at(
      const std::string& name) const;  // throws std::invalid_argument listing names
  bool has(const std::string& name) const { return kinds_.count(name) != 0; }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, SpecimenKind> kinds_;
};

// A fresh registry with the built-in kinds (a value: no global state).
SpecimenRegistry default_registry();

// Throws std::invalid_argument if `settings` is not an object or has a key outside `allowed`.
void check_keys(const nlohmann::json& settings, const std::vector<std::string>& allowed,
                const std::string& where);

// v.get<T>() for an integral T, with the range check nlohmann leaves out: it converts a JSON
// number by static_cast, so 1e300 or -1e20 read as int is undefined behaviour (UBSan, found by
// tests/fuzz/fuzz_fit_definition on "max_iterations": 1e300) and 2.5 silently becomes 2.
// Throws std::invalid_argument "<what> must be an integer in [min, max]" for a number that is
// not integral or that T cannot hold; a non-number goes to get<T>() (nlohmann type_error).
template <class T> T integer_value(const nlohmann::json& v, const std::string& what) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  bool ok = true;
  if (v.is_number_unsigned())
    ok = std::in_range<T>(v.get<std::uint64_t>());
  else if (v.is_number_integer())
    ok = std::in_range<T>(v.get<std::int64_t>());
  else if (v.is_number_float()) {
    const double d = v.get<double>();
    ok = d == std::floor(d) && d >= static_cast<double>(std::numeric_limits<T>::min()) &&
         d <= static_cast<double>(std::numeric_limits<T>::max());
  }
  if (!ok)
    throw std::invalid_argument(
        what + " must be an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
        std::to_string(std::numeric_limits<T>::max()) + "], got " + v.dump());
  return v.get<T>();
}

}  // namespace calib::fit
