// Kinematic boundary conditions applied to the half-step velocities v^(n+1/2) (docs/theory.md
// 6.1): prescribed velocity histories on node sets, symmetry planes, fixed DOFs, applied in
// that order (a fixed DOF wins). Each records the reaction force it needs,
//   R = m (v_bc - v_free) / dt_avg   (v_free: the velocity the unconstrained update gave),
// i.e. the force the support exerts on the model at t^n; the Model sums R over node sets
// (specimen end loads) and counts its work as external work (prescribed-motion work, 6.5).
//
// Example:
//   bc.fix(blk.face(Face::xmin), kDofX);
//   bc.prescribe_velocity(blk.face(Face::xmax), 0, smooth_ramp(0.5, 0.2));  // 0.5 mm/ms after 0.2
//   ms
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"

#include <array>
#include <functional>
#include <vector>

namespace calib::fe {

inline constexpr unsigned kDofX = 1u, kDofY = 2u, kDofZ = 4u, kDofAll = 7u;

using VelocityHistory = std::function<double(double t)>;  // mm/ms at time t (ms)

// v(t) = v_final * (1 - cos(pi t / t_ramp)) / 2 for t < t_ramp, then v_final: velocity and
// acceleration continuous at t = 0, so the loading starts without a shock wave.
VelocityHistory smooth_ramp(double v_final, double t_ramp);
// A single smooth velocity pulse of peak v_peak and duration tau: v = v_peak sin^2(pi t / tau).
VelocityHistory smooth_pulse(double v_peak, double tau);

class BoundaryConditions {
 public:
  void fix(const NodeSet& nodes, unsigned dofs);
  // Returns the index of the condition.
  int prescribe_velocity(const NodeSet& nodes, int dof, VelocityHistory v);
  // Plane through the nodes with unit normal n: the normal velocity component is removed.
  void symmetry_plane(const NodeSet& nodes, const std::array<double, 3>& normal);

  // Overwrites constrained components of nodes.v (which hold v_free on entry) for the step
  // centred at t_mid, and writes the reaction into R (3 x n, zero elsewhere).
  void apply(Nodes& nodes, double t_mid, double dt_avg,
             std::array<std::vector<double>, 3>& R) const;
  // 1 where any condition constrains the DOF (masks damping, checks), per component.
  void constrained_mask(std::size_t n, std::array<std::vector<unsigned char>, 3>& mask) const;
  bool empty() const { return fixed_.empty() && prescribed_.empty() && planes_.empty(); }

 private:
  struct Fixed {
    NodeSet nodes;
    unsigned dofs;
  };
  struct Prescribed {
    NodeSet nodes;
    int dof;
    VelocityHistory v;
  };
  struct Plane {
    NodeSet nodes;
    std::array<double, 3> n;
  };
  std::vector<Fixed> fixed_;
  std::vector<Prescribed> prescribed_;
  std::vector<Plane> planes_;
};

}  // namespace calib::fe
