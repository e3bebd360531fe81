// Structured hexahedral blocks and node-set helpers for the specimen builders.
//
// A block is nx x ny x nz trilinear hexes on a box lx x ly x lz at `origin`, appended to an
// existing Nodes (so several blocks, cords and walls can share one model). Connectivity is in
// LS-DYNA node order (docs/theory.md 4.1): nodes 1-4 the bottom face (zeta = -1) counter-
// clockwise seen from +z, nodes 5-8 above them. Node (i,j,k) of the block is
//   first_node + i + (nx+1) * (j + (ny+1) * k),   i along x, j along y, k along z.
//
// Example:
//   calib::fe::Nodes nodes;
//   auto blk = calib::fe::add_block(nodes, {.nx = 10, .ny = 4, .nz = 2, .lx = 25, .ly = 10, .lz =
//   5}); calib::fe::NodeSet left = blk.face(calib::fe::Face::xmin); calib::fe::distort(nodes,
//   blk.interior_nodes(), 0.2 * 2.5, 42);   // patch-test mesh
#pragma once

#include "calib/fe/nodes.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace calib::fe {

using NodeSet = std::vector<Index>;  // global node indices, sorted, unique
using Hex = std::array<Index, 8>;    // LS-DYNA node order
using HexConnectivity = std::vector<Hex>;

enum class Face { xmin, xmax, ymin, ymax, zmin, zmax };

struct BlockSpec {
  int nx = 1, ny = 1, nz = 1;
  double lx = 1.0, ly = 1.0, lz = 1.0;          // mm
  std::array<double, 3> origin{0.0, 0.0, 0.0};  // mm, corner with the smallest coordinates
};

struct Block {
  BlockSpec spec;
  Index first_node = 0;
  HexConnectivity hexes;  // element e = i + nx (j + ny k)

  Index node(int i, int j, int k) const {
    return first_node + static_cast<Index>(i + (spec.nx + 1) * (j + (spec.ny + 1) * k));
  }
  Index element(int i, int j, int k) const {
    return static_cast<Index>(i + spec.nx * (j + spec.ny * k));
  }
  Index node_count() const {
    return static_cast<Index>((spec.nx + 1) * (spec.ny + 1) * (spec.nz + 1));
  }
  NodeSet face(Face f) const;  // all nodes on one face of the box
  NodeSet all_nodes() const;
  NodeSet interior_nodes() const;  // nodes on no face
};

// Appends the block's nodes (X = x, v = 0, m = 0) to `nodes` and returns its connectivity.
Block add_block(Nodes& nodes, const BlockSpec& spec);

// Moves the listed nodes (reference and current coordinates alike) by independent uniform
// random offsets in [-amplitude, amplitude] per component; deterministic for a given seed.
// Keep amplitude below ~0.25 of the element size so no element inverts.
void distort(Nodes& nodes, const NodeSet& which, double amplitude, std::uint32_t seed);

// Applies x = map(X) to reference and current coordinates of the listed nodes (skew, taper...).
void map_nodes(Nodes& nodes, const NodeSet& which,
               const std::function<std::array<double, 3>(std::array<double, 3>)>& map);

// Nodes whose reference coordinates satisfy `pred` (sorted).
NodeSet select_nodes(const Nodes& nodes,
                     const std::function<bool(double X, double Y, double Z)>& pred);

// Sorted union / the nodes referenced by a connectivity.
NodeSet merge(NodeSet a, const NodeSet& b);
NodeSet nodes_of(const HexConnectivity& hexes);

// Signed volume of hex e at the reference configuration (2x2x2 Gauss, exact for trilinear hexes).
double hex_volume(const Nodes& nodes, const Hex& h, bool current = false);

}  // namespace calib::fe
