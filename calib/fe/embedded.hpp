// Cord nodes embedded in host hexahedra: the interpolation constraint behind LS-DYNA
// *CONSTRAINED_LAGRANGE_IN_SOLID (CTYPE = 2) and *CONSTRAINED_BEAM_IN_SOLID, implemented as
// docs/theory.md 3.4 "Embedding algorithm". It frees the cord angle from the mesh ([KM07] §1, §8
// name the shared-node layout's limitation): cords may run at any angle through any hex mesh.
//
// Each embedded node b is a material point of one host hex e with fixed natural coordinates
// xi_b (found once, at construction, by Newton on the trilinear map of the reference
// configuration). Then, in the cycle order of calib/fe/nodes.hpp:
//   transfer_mass      m_I += N_I(xi_b) m_b, m_b = 0   (row-sum: total mass and momentum kept)
//   transfer_forces    f_I += N_I(xi_b) f_b, f_b = 0
//   constrain_velocity v_b = sum_I N_I v_I            (run after the rigid walls)
//   constrain_position x_b = sum_I N_I x_I
// The embedded nodes carry zero lumped mass after transfer_mass: the integrator must leave
// nodes with m == 0 unaccelerated (their v, x are overwritten here anyway).
//
// Host connectivity comes as plain arrays (8 node ids per hex, LS-DYNA / VTK corner order:
// 0-3 the xi3 = -1 face counter-clockwise from (-1,-1), 4-7 above them), so this class knows
// nothing of the hex element set.
//
// Example:
//   auto cords = make_straight_cords(nodes, cable_set, {.lo = {0,0,0}, .hi = {75,25,3.3},
//                                     .angle = 0.3217, .spacing = 2.5, .z = {0.4, 1.2},
//                                     .node_spacing = 1.0});
//   EmbeddedCords tie(nodes, hex_conn, cords.nodes);
//   tie.couple(cable_set);   // stable step of the cables from host masses (3.4 step 5)
#pragma once

#include "calib/fe/cable.hpp"
#include "calib/fe/nodes.hpp"

#include <array>
#include <span>
#include <string>
#include <vector>

namespace calib::fe {

// Trilinear shape functions of the 8-node hex and their natural derivatives at xi.
std::array<double, 8> hex_shape(const std::array<double, 3>& xi);
std::array<std::array<double, 3>, 8> hex_shape_derivatives(const std::array<double, 3>& xi);

// Natural coordinates of point p in the hex with corner coordinates Xc (Newton on
// x(xi) = sum N_I(xi) X_I from xi = 0). Returns false if Newton fails to converge;
// inside-ness (|xi_i| <= 1 + tol) is the caller's test.
bool trilinear_natural_coordinates(const std::array<std::array<double, 3>, 8>& Xc,
                                   const std::array<double, 3>& p, std::array<double, 3>& xi,
                                   int max_iterations = 50);

class EmbeddedCords final : public Constraint {
 public:
  struct Options {
    double tolerance = 1e-8;  // accept |xi_i| <= 1 + tolerance (3.4 step 1)
  };

  // Finds the host hex of each embedded node in the reference configuration nodes.X.
  // hex_conn: 8 ids per hex. Throws std::runtime_error naming the first node that lies in no
  // hex, and std::invalid_argument if an embedded node is itself a hex node.
  EmbeddedCords(const Nodes& nodes, std::span<const Index> hex_conn,
                std::span<const Index> embedded_nodes, Options options);
  // Same with default Options (GCC rejects "Options options = {}" for a nested struct with
  // member initialisers inside its enclosing class).
  EmbeddedCords(const Nodes& nodes, std::span<const Index> hex_conn,
                std::span<const Index> embedded_nodes);

  // Copies end nodes and largest stiffness of every cable with at least one embedded end, so
  // stable_dt() can give their step from the host masses. Call once per cable set.
  void couple(const CableSet& cables);

  std::string name() const override { return "embedded_cords"; }
  void transfer_mass(std::vector<double>& m) const override;
  void transfer_forces(Nodes& nodes) const override;
  void constrain_velocity(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  void constrain_position(Nodes& nodes) const override;
  // 3.4 step 5, exactly: a cable's only nonzero eigenvalue on the lumped masses is
  // K * sum_I (w1_I - w2_I)^2 / m_I with w = N(xi) of each end (w = 1 for a free end), so
  // dt = 2 / sqrt(that); for two free ends it is 3.3's 2 sqrt(m1 m2 / ((m1 + m2) K)), and it is
  // never smaller than the doc's conservative "smallest host mass" bound.
  double stable_dt(const Nodes& nodes) const override;

  // Sets x_b, v_b of all embedded nodes from their hosts (e.g. after initial velocities).
  void sync(Nodes& nodes) const;

  std::size_t size() const { return node_.size(); }
  Index node(std::size_t b) const { return node_[b]; }
  Index host(std::size_t b) const { return host_[b]; }
  const std::array<double, 3>& xi(std::size_t b) const { return xi_[b]; }
  const std::array<double, 8>& weights(std::size_t b) const { return N_[b]; }
  const std::array<Index, 8>& host_nodes(std::size_t b) const { return host_nodes_[b]; }

 private:
  struct CoupledCable {
    Index a, b;
    double K;
  };
  // (node, weight) pairs of node id n: its hosts if embedded, itself otherwise.
  void interpolate_velocity(Nodes& nodes) const;
  int stencil(Index n, std::array<Index, 8>& ids, std::array<double, 8>& w) const;

  std::vector<Index> node_;
  std::vector<Index> host_;
  std::vector<std::array<double, 3>> xi_;
  std::vector<std::array<double, 8>> N_;
  std::vector<std::array<Index, 8>> host_nodes_;
  std::vector<Index> slot_;  // node id -> embedded slot or -1
  std::vector<CoupledCable> cables_;
};

// Straight cords at any in-plane angle through a box: lines at angle `angle` (rad, to the x
// axis, in the xy plane) spaced `spacing` apart (perpendicular), offset `phase` from the line
// through the box centre, one family per height in z, each clipped to the box's xy rectangle and
// cut into equal segments no longer than node_spacing. Creates the nodes (in nodes) and cables
// (in cables), returning the new node ids (to embed) and the cable index range.
struct StraightCordLayout {
  std::array<double, 3> lo{};  // box corners (z range only checks the heights)
  std::array<double, 3> hi{};
  double angle = 0.0;
  double spacing = 1.0;
  double phase = 0.0;
  std::vector<double> z;
  double node_spacing = 1.0;
};

struct StraightCords {
  std::vector<Index> nodes;
  std::size_t first_cable = 0;
  std::size_t cable_count = 0;
  std::size_t cord_count = 0;  // straight lines
};

StraightCords make_straight_cords(Nodes& nodes, CableSet& cables, const StraightCordLayout& layout);

}  // namespace calib::fe
