// The [KM07] section 7 run as text for the validation report: the energy and strain histories
// as CSV, the markdown comparison with the paper's numbers (docs/theory.md table 9) and the
// measurements as JSON (plate_impact_report.cpp).
//
// Example:
//   auto res = calib::specimens::run_plate_impact(material, setup);
//   std::string md = calib::specimens::plate_impact_report(res);
//   nlohmann::json j = calib::specimens::plate_impact_json(res);
#pragma once

#include "validation/plate_impact.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace calib::specimens {

// The paper's numbers (docs/theory.md table 9) and ours, as text.
std::string plate_impact_energy_csv(const PlateImpactResult& r);  // J
std::string plate_impact_strain_csv(const PlateImpactResult& r);
std::string plate_impact_report(const PlateImpactResult& r);  // markdown
// contact_intervals_ms (from first contact), energy_J, peak_strain, max_plastic_strain_*,
// energy_error, wall_s ...
nlohmann::json plate_impact_json(const PlateImpactResult& r);

// Paper values of section 7.3 / 7.4.2 used in the comparison (J, ms, -).
struct PaperPlateImpact {
  double contact1_end = 0.6, contact2_start = 0.68, contact_lost = 1.16;
  double ie_ribbon = 70.0, sliding = 30.0, ke_plate = 10.0, ie_plate = 20.0;
  double sg2_peak = 0.014, max_plastic_distal = 0.048, max_plastic_secondary = 0.02;
};

// Intervals as "a-b, c-d" in ms from t0, 3 decimals ("none" if empty): the report tables'
// notation, shared by the study and the full-scale report.
std::string format_intervals(const std::vector<std::pair<double, double>>& intervals, double t0);

}  // namespace calib::specimens
