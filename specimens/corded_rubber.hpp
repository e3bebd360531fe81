// The cord-reinforced rubber as every built model of this project holds it: the virtual tests
// (specimens::Built, specimen.hpp) and the impact cases (PlateImpactModel,
// validation/plate_impact_model.hpp) share it. A hex set of the rubber law, the cables of the
// cords (docs/theory.md 3.4), and the bookkeeping of the reduced density (3.5): r = sum(L0) CA /
// V_rubber of the cords actually built, and the density that both parts get. How that density
// is set differs: rho0 / (1 + r) for the laboratory specimens, the measured mass over
// V_rubber (1 + r) for the ribbon.
//
// Shared-node cords of a structured block, the paper's layout ([KM07] §8: "the cords are
// attached only in the common nodes"): in each of `layers` node planes nearest to equal z
// spacing (layer_planes(), meshes.hpp), two-node cables along the diagonal family
// (i, j) -> (i + k, j + 1), every stride-th line (fe::add_diagonal_cords): angle
// atan(dy / (k dx)), spacing stride / k cells in y.
//
// Example:
//   const fe::Block blk = fe::add_block(nodes, {.nx = 33, .ny = 9, .nz = 6, ...});
//   auto seg = calib::specimens::shared_node_cords(nodes, blk, law, {.layers = 4});
//   for (auto [a, b] : seg.pairs) cords.add(nodes, a, b);
#pragma once

#include "calib/fe/cable.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"
#include "models/cable.hpp"

#include <utility>
#include <vector>

namespace calib::specimens {

struct CordedRubber {
  fe::HexSet* rubber = nullptr;
  fe::CableSet* cords = nullptr;  // nullptr without (load-carrying) cords
  double rubber_volume = 0.0;     // mm^3
  double cord_length = 0.0;       // mm, sum of L0 of the cords built
  double volume_fraction = 0.0;   // r = cord_length CA / rubber_volume
  double reduced_density = 0.0;   // g/mm^3, of rubber and cords alike
  double cord_angle_deg = 0.0;    // of the cords built (0 without cords)
};

struct SharedNodeCordLayout {
  int layers = 0;  // cord layers through the block's depth (z)
  int k = 3;       // cells along x per cell along y
  int stride = 3;  // keep every stride-th diagonal line
};

// Node pairs of the cables in the order fe::add_diagonal_cords lays them, with their
// reference lengths L0 (fe::CableSet::reference_length).
struct CordSegments {
  std::vector<std::pair<fe::Index, fe::Index>> pairs;
  std::vector<double> lengths;  // mm
};

// The shared-node cords of `blk` (see above). `law` is only the cables' law while laying them.
CordSegments shared_node_cords(const fe::Nodes& nodes, const fe::Block& blk,
                               const models::CableLaw<double>& law,
                               const SharedNodeCordLayout& layout);

}  // namespace calib::specimens
