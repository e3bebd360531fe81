// What both paths of the virtual laboratory (the explicit run, specimen_simulate.cpp, and the
// static path, static_simulate.cpp) measure and report in the same way, so that their curves and
// statistics have one definition. Internal to specimens/.
#pragma once

#include "calib/fe/vtu.hpp"
#include "specimens/specimen.hpp"

#include <vector>

namespace calib::specimens::detail {

// Cord force through the mid-plane of the gauge (reference coordinates), along the load: the
// cords' part of the section force ([KM07] Fig. 6a records the middle cross-section).
double cord_mid_section_force(const Built& b);

// One frame of the rubber (Cauchy stress per hex) and the cords into a PVD series.
void write_vtu_frame(fe::PvdSeries& series, const Built& b, const std::vector<fe::Index>& conn,
                     double t);

// The curve of a quasi-static test from its output points: strain = displacement / gauge length,
// nominal stress = force / area0, then force, displacement, time, the cords' mid-section force
// (tension) or the support's force (compression), and the kinetic / internal energy check.
Curve quasi_static_curve(const Built& b, const std::vector<double>& time,
                         const std::vector<double>& disp, const std::vector<double>& force,
                         const std::vector<double>& cord, const std::vector<double>& support,
                         const std::vector<double>& kinetic_internal);

// The built model's size and cord bookkeeping into the run statistics.
void record_model(const Built& b, RunStats& st);

}  // namespace calib::specimens::detail
