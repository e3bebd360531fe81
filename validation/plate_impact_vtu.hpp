// The plate of the plate impact as ParaView frames: fe::VtuFrame writes hexes and lines only,
// so the shells are written here as VTK_QUAD cells with their surface strains, beside a .pvd
// collection of the frames (run_plate_impact() with PlateImpactRunOptions::vtu_dir; written with
// calib/io/atomic_file.hpp). Internal to validation/.
#pragma once

#include "validation/plate_impact_model.hpp"

#include <string>
#include <utility>
#include <vector>

namespace calib::specimens::detail {

// The plate's current state as a VTK unstructured grid: displacement, plastic strain of the
// outermost Gauss points (distal, near) and the distal total strain.
std::string plate_vtu(const PlateImpactModel& b);
// A ParaView collection of (time, file) frames.
std::string pvd(const std::vector<std::pair<double, std::string>>& frames);

}  // namespace calib::specimens::detail
