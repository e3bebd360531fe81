// [KM07] section 8's full-scale tyre fragment on the plate-impact model: the set-up
// (PlateImpactSetup::full_scale(), declared with the set-up in plate_impact_model.hpp and
// defined in full_scale.cpp) and its report.
//
// Example:
//   auto s = calib::specimens::PlateImpactSetup::full_scale();
//   auto res = calib::specimens::run_plate_impact(material, s);   // cord area scaled by beta
//   std::string md = calib::specimens::full_scale_report(res, beta, cpu_seconds);
#pragma once

#include "validation/plate_impact.hpp"

#include <string>

namespace calib::specimens {

// The full-scale case (section 8) as text: the model, our assumptions, energies and timing.
std::string full_scale_report(const PlateImpactResult& r, double cord_beta, double cpu_seconds);

}  // namespace calib::specimens
