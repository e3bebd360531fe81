// Two-node tension-only cables (LS-DYNA *ELEMENT_BEAM with *SECTION_BEAM ELFORM = 6 and
// *MAT_CABLE_DISCRETE_BEAM, docs/theory.md 3.1-3.3): the nylon cords of [KM07].
//
// A CableSet is one part: one law (models::CableLaw), one density, many elements, stored as
// structure of arrays. Each cycle it adds the axial forces f1 = +F n, f2 = -F n
// (n = (x2 - x1)/L) and the internal-energy increment 1/2 (F^n + F^(n+1)) (L^(n+1) - L^n).
//
// Placement:
//   * shared nodes (the paper's way): the cable ends are solid-mesh nodes; add_diagonal_cords()
//     lays the cords along a diagonal family of a structured grid (angle atan(dy / (k dx))).
//   * embedded: the cable ends are extra nodes tied to host hexes by EmbeddedCords
//     (calib/fe/embedded.hpp); make_straight_cords() in that header builds them.
//
// Mass: rho * CA * L0 per element, half to each end (3.2, open point 10.5).
// Stable step: 2 sqrt(m1 m2 / ((m1 + m2) K)) with the nodes' total lumped mass (3.3). An end
// whose lumped mass is zero is a dependent (embedded) node: its mass sits on the host nodes, so
// this set skips that cable and EmbeddedCords::stable_dt() accounts for it with host masses.
//
// Example (cords of a tension specimen, shared nodes):
//   CableSet cords("cords", {250.0, 3.0}, rho);              // E, CA; density g/mm^3
//   add_diagonal_cords(cords, nodes, {.ni = 31, .nj = 9, .k = 3}, [&](int i, int j) { return id(i,
//   j, layer); }); model.add(cords) ...;  cords.force(e), cords.force_on_nodes(nodes, right_face,
//   0)
#pragma once

#include "calib/fe/nodes.hpp"
#include "models/cable.hpp"

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace calib::fe {

class CableSet final : public ForceSet {
 public:
  CableSet(std::string name, models::CableLaw<double> law, double density);

  // Adds a cable between existing nodes; L0 from their reference coordinates. Returns its index.
  Index add(const Nodes& nodes, Index n1, Index n2);

  std::size_t size() const { return n1_.size(); }
  const models::CableLaw<double>& law() const { return law_; }
  double density() const { return rho_; }

  // ForceSet
  std::string name() const override { return name_; }
  void add_mass(std::vector<double>& m) const override;
  void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  double stable_dt(const Nodes& nodes) const override;

  // Per-element data. force() is the axial force of the last add_forces() (N, >= 0).
  Index node1(std::size_t e) const { return n1_[e]; }
  Index node2(std::size_t e) const { return n2_[e]; }
  double reference_length(std::size_t e) const { return L0_[e]; }
  double length(std::size_t e) const { return L_[e]; }
  double force(std::size_t e) const { return F_[e]; }
  double strain(std::size_t e) const {
    return L_[e] / law_.rest_length(L0_[e]) - 1.0;
  }                                                                 // engineering, on L0'
  double stress(std::size_t e) const { return F_[e] / law_.area; }  // engineering, MPa
  std::span<const double> forces() const { return F_; }
  std::span<const Index> nodes1() const { return n1_; }
  std::span<const Index> nodes2() const { return n2_; }
  // Largest tangent stiffness of element e (N/mm), for the stable step of whoever owns its ends.
  double max_stiffness(std::size_t e) const { return law_.max_stiffness(L0_[e]); }
  // Consistent tangent of element e's internal force at the current nodes.x (for the static
  // path, calib/fe/static): with d = x2 - x1, L = |d|, n = d / L, F = law().force(L, L0) the
  // internal force is f_int,1 = -F n, f_int,2 = +F n, and
  //   d f_int / d (x1, x2) = [[Kb, -Kb], [-Kb, Kb]],   Kb = k_t n n^T + (F / L) (I - n n^T),
  // k_t = dF/dL (tangent_stiffness), the standard two-node truss tangent (material part along
  // the cord, geometric "string" part across it; Crisfield 1991, vol. 1, ch. 3; Bonet & Wood
  // 2008, truss example of ch. 7). Zero when slack (F = 0). Returned row-major (3x3).
  std::array<double, 9> stiffness_block(const Nodes& nodes, std::size_t e) const;
  // dF/dL of the law at length L of element e: K (linear) or CA / L0' times the slope of the
  // curve segment that law().force() uses at that strain (tabulated); 0 when the cable is slack.
  // Exactly at the kink (unclipped force 0, e.g. a cord at its rest length in the reference
  // state) the loading branch (right derivative) is returned.
  double tangent_stiffness(std::size_t e, double L) const;
  // Mass of element e (g), rho CA L0.
  double element_mass(std::size_t e) const { return rho_ * law_.area * L0_[e]; }
  double total_mass() const;

  // Internal energy accumulated incrementally since the reference state (mJ), and the closed
  // form sum of law().energy() at the current lengths (equal for an elastic law up to the
  // trapezoidal error; a check, not a second bookkeeping).
  double internal_energy() const { return energy_; }
  // Forget the energy history (previous lengths/forces, accumulated energy) before a fresh run.
  void reset_history();
  double strain_energy() const;

  // Sum over cables of the force component `dir` that the cables exert on the nodes flagged in
  // `on` (node-indexed mask): the cords' share of a reaction or section force.
  double force_on_nodes(const Nodes& nodes, std::span<const char> on, int dir) const;

 private:
  std::string name_;
  models::CableLaw<double> law_;
  double rho_;
  std::vector<Index> n1_, n2_;
  std::vector<double> L0_;  // reference length
  std::vector<double> L_;   // length at the last add_forces (L0 before the first)
  std::vector<double> F_;   // axial force at the last add_forces
  double energy_ = 0.0;
};

// Cords along a diagonal family of a structured in-plane grid (the paper's shared-node layout,
// docs/theory.md 3.4): segment (i, j) -> (i + k, j + 1) for every grid node with the far end
// inside the grid, i.e. straight cords of slope 1/k in index space through every node. With
// `stride` > 1 only the lines c = i - k j with c % stride == 0 are kept (coarser cord spacing);
// `mirror` gives the -theta family (i, j) -> (i - k, j + 1).
struct DiagonalCordGrid {
  int ni = 0;  // grid nodes along i (0 .. ni-1)
  int nj = 0;  // grid nodes along j (0 .. nj-1)
  int k = 3;   // cells along i per cell along j
  int stride = 1;
  bool mirror = false;
};

// Angle of the family to the i axis for cell sizes dx (along i) and dy (along j):
// atan(dy / (k dx)) = 18.43 deg for k = 3 on a square grid.
inline double diagonal_cord_angle(double dx, double dy, int k) { return std::atan(dy / (k * dx)); }

// node_of(i, j) -> Index of the grid node (i, j) in the chosen layer. Returns cables added.
template <class NodeOf>
std::size_t add_diagonal_cords(CableSet& cables, const Nodes& nodes, const DiagonalCordGrid& g,
                               NodeOf node_of) {
  std::size_t added = 0;
  const int s = g.mirror ? -1 : 1;
  for (int j = 0; j + 1 < g.nj; ++j) {
    for (int i = 0; i < g.ni; ++i) {
      const int i2 = i + s * g.k;
      if (i2 < 0 || i2 >= g.ni) continue;
      const int c = i - s * g.k * j;  // line label, constant along a cord
      if (g.stride > 1 && ((c % g.stride) + g.stride) % g.stride != 0) continue;
      cables.add(nodes, node_of(i, j), node_of(i2, j + 1));
      ++added;
    }
  }
  return added;
}

}  // namespace calib::fe
