// The parameter studies of [KM07] section 7.4 on the plate impact: the runs they need and
// their tables beside the paper's quoted statements (plate_impact_study.cpp).
//
// Example:
//   using namespace calib::specimens;
//   std::vector<PlateImpactResult> runs;
//   for (const auto& s : plate_impact_study_setups(Study::friction, PlateImpactSetup::paper()))
//     runs.push_back(run_plate_impact(material, s));
//   std::string md = plate_impact_study_md(Study::friction, runs, {});
#pragma once

#include "validation/plate_impact.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace calib::specimens {

// Section 7.4 studies: velocity (55, 75, 95, 135 m/s at mu 0.778) and friction (0.6, 0.778, 0.95
// at 135 m/s). study_setups gives the runs; plate_impact_study_md the table with the paper's
// statements of 7.4.1 / 7.4.2 beside ours (quoted text only, no digitised curves).
enum class Study { velocity, friction };
std::vector<PlateImpactSetup> plate_impact_study_setups(Study study, const PlateImpactSetup& base);
std::string plate_impact_study_md(Study study, const std::vector<PlateImpactResult>& runs,
                                  const std::vector<double>& cpu_seconds);
nlohmann::json plate_impact_study_json(Study study, const std::vector<PlateImpactResult>& runs);

}  // namespace calib::specimens
