// Material parameter files: the JSON that `calib fit` writes as params.json (and `calib
// fit-curve --out` writes) and that `calib simulate`, `calib export` and `calib validate` read.
//
//   { "A1": 0.5, "A2": {"value": 4.2, ...}, "nu": 0.495, "cord_E": 250, "cord_area": 3,
//     "cord_angle_deg": 18.43, "rho0": 1.02e-3, "form": "mat027" }
//
// Values are plain numbers or {"value": x} objects; the keys may also sit under "parameters".
// Units: calib::units (MPa, mm^2, degrees, g/mm^3). A1 and A2 are required (a rubber run with a
// silently defaulted constant is a wrong run); the other keys default to [KM07] Table 1.
// Other keys (fit statistics, R^2, ...) are ignored.
//
// Prony terms (models/prony.hpp): "prony_terms": n (integer 0..4, default 0) and then
// prony_g1..prony_g<n>, prony_tau1_ms..prony_tau<n>_ms are required; terms beyond n are ignored.
//
// Ranges checked (InputError(bad_parameter) naming the key): 2(A1 + A2) > 0 (initial shear
// modulus), -1 < nu < 0.5, cord_E >= 0, cord_area >= 0, rho0 > 0, |cord_angle_deg| <= 90, and
// models::prony_error's rules (g_i >= 0, sum g_i < 1 reported at prony_g1, tau_i > 0, a split
// law: reported at form).
#pragma once

#include "models/material_set.hpp"

#include <string>

namespace calib::io {

// Throws InputError naming the file, the line and char of a JSON syntax error, or the key
// ("/A1", "/parameters/cord_area") of a missing, mistyped or out-of-range value.
// require_rubber = false lets A1/A2 be absent (callers that take them from elsewhere, such as
// `calib export --params p.json --A1 .. --A2 ..`).
models::MaterialSet read_material_params(const std::string& file, bool require_rubber = true);

}  // namespace calib::io
