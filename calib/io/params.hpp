// Material parameter files: the JSON that `calib fit` writes as params.json and that
// `calib simulate`, `calib export` and `calib validate` read.
//
//   { "A1": 0.5, "A2": {"value": 4.2, ...}, "nu": 0.495, "cord_E": 250, "cord_area": 3,
//     "cord_angle_deg": 18.43, "rho0": 1.02e-3, "form": "mat027" }
//
// Values are plain numbers or {"value": x} objects; the keys may also sit under "parameters".
// Units: calib::units (MPa, mm^2, degrees, g/mm^3). Missing keys keep [KM07] Table 1.
#pragma once

#include "models/material_set.hpp"

#include <string>

namespace calib::io {

// Throws InputError naming the file and the offending key.
models::MaterialSet read_material_params(const std::string& file);

}  // namespace calib::io
