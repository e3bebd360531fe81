// One rendering of a Drucker report, shared by `calib drucker` and `calib fit-curve`.
#pragma once

#include "models/drucker.hpp"

#include <nlohmann/json.hpp>

namespace calib::cli {

// {"stable": bool, "uniaxial_tension": null | first unstable nominal strain, ... (six checks),
//  "paper_criterion": {"uniaxial_tension": ..., "uniaxial_compression": ...}}
nlohmann::json drucker_to_json(const models::DruckerReport& r);
void print_drucker_text(const models::DruckerReport& r);

}  // namespace calib::cli
