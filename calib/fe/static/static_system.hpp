// The discrete static problem behind solve_static_path(): unknowns, residual and sparse
// tangent of a Model at a fixed pseudo-time. Public so that tests and benchmarks can check the
// pieces (FD tangent vs directional derivative, linear solver vs Eigen) on real models.
//
// Unknowns: the displacement u = x - x0 of every DOF of every *independent* node (nodes that
// are not embedded-cord dependents), in the order dof(node, d) = 3 * slot(node) + d. Embedded
// nodes are eliminated: their positions follow from the hosts (EmbeddedCords::
// constrain_position) and their forces are moved to the hosts (transfer_forces), exactly the
// explicit cycle's operations (calib/fe/nodes.hpp), so the residual is that of the reduced
// system u_b = N(xi_b) u_hosts (docs/theory.md 3.4).
// Constrained DOFs (prescribed, fixed, symmetry, tied to a wall) stay in the vector with the
// residual row s (u_c - target_c) and tangent row/column s e_c (s: a stiffness-sized scale):
// the pattern, its symbolic factorisation and KINSOL's vector length then never change when
// wall nodes are tied or released, and the matrix stays symmetric.
//
// Tangent (StaticOptions::tangent):
//   exact (default): the closed-form element stiffnesses of every HexSet (hex8_stiffness.hpp,
//     the Hessian of the F-bar energy) and CableSet (CableSet::stiffness_block) scattered into
//     the fixed pattern through a per-element plan of value positions made once. An embedded
//     node b moves as u_b = sum_I N_I(xi_b) u_I (linear, fixed weights: the map of
//     EmbeddedCords::constrain_position and, transposed, transfer_forces), so the reduced
//     tangent is exactly T^T K T: a cable block between ends b and c goes to host pairs (I, J)
//     with weight N_I(xi_b) N_J(xi_c). Sets of other types (none on the quasi-static
//     specimens) get coloured central differences of their own forces only, added in. A model
//     of hexes and cables needs no residual evaluation for its tangent.
//   finite_difference: coloured central differences of the whole residual (Curtis-Powell-Reid
//     1974 grouping): two nodes may be perturbed together when no element couples both to a
//     common node (distance-2 colouring of the node graph), so each colour and direction costs
//     two residual evaluations and gives every column of its nodes without overlap.
// The graph comes from the element node lists of every set (HexSet, CableSet, or
// StaticOptions::element_graph for others), with embedded nodes replaced by their host nodes.
// The tangent is symmetrised, (K + K^T)/2: the exact tangent of the hex (energy gradient) and
// cable is symmetric, so this only removes FD noise (or round-off).
#pragma once

#include "calib/fe/model.hpp"
#include "calib/fe/static/static_solver.hpp"

#include <Eigen/SparseCore>

#include <array>
#include <utility>
#include <vector>

namespace calib::fe {

class EmbeddedCords;
class HexSet;
class CableSet;

class StaticSystem {
 public:
  using SpMat = Eigen::SparseMatrix<double>;

  // Reads sets, constraints and BCs of the model (initialises it if needed); x0 = nodes.x now.
  // Throws SimulationFailure(setup) for unsupported constraints, oblique symmetry planes or
  // BCs on embedded nodes.
  StaticSystem(Model& model, const StaticOptions& options);

  Model& model() { return model_; }
  long size() const { return static_cast<long>(slot_node_.size()) * 3; }
  long dof(Index node, int d) const { return slot_[node] < 0 ? -1 : 3L * slot_[node] + d; }
  Index node_of_dof(long k) const { return slot_node_[k / 3]; }
  bool is_dependent(Index node) const { return slot_[node] < 0; }
  double length_scale() const { return L_; }

  // Constrained DOFs (by BC or by a wall tie) and their target displacements.
  const std::vector<unsigned char>& constrained() const { return constrained_; }
  const std::vector<unsigned char>& bc_constrained() const { return bc_mask_; }
  void set_constrained(long k, bool c) { constrained_[k] = c; }
  Eigen::VectorXd& target() { return target_; }
  const Eigen::VectorXd& target() const { return target_; }
  // Prescribed-velocity displacement: adds integral_{t0}^{t1} v_bc dt into target at BC DOFs.
  void integrate_bc(double t0, double t1, Eigen::VectorXd& disp) const;

  // Net force g = f_int - f_ext (= -sum of ForceSet::add_forces) at every independent DOF for
  // the displacement u (all DOFs taken from u, constrained ones too). Leaves the model at u
  // (nodes.x, dependent nodes placed, v = 0, nodes.f = net force). Returns false if the state
  // is invalid (inverted element, non-finite force); g is then unspecified.
  bool net_force(const Eigen::VectorXd& u, Eigen::VectorXd& g);
  // KINSOL's residual: g on free DOFs, s (u - target) on constrained DOFs.
  bool residual(const Eigen::VectorXd& u, Eigen::VectorXd& F);
  double constraint_scale() const { return s_; }

  // Tangent dg/du at u (exact or coloured central differences, StaticOptions::tangent) into the
  // fixed pattern of matrix(): the free-free block; constrained rows and columns replaced by
  // s e_c. Returns false if the state (or, for FD, a perturbed state) is invalid. Sets the scale
  // s from the mean free diagonal. Leaves the model's positions at u (nodes.f is only updated
  // by the FD variant).
  bool assemble_tangent(const Eigen::VectorXd& u);
  StaticTangent tangent_kind() const { return tangent_; }
  const SpMat& matrix() const { return K_; }
  // Symmetric pattern (all DOF pairs coupled by some element), values zero.
  int colors() const { return ncolor_; }
  const std::vector<std::vector<Index>>& color_groups() const { return groups_; }  // node slots

  // Displacement of the current model state.
  Eigen::VectorXd current_displacement() const;
  const std::array<std::vector<double>, 3>& x0() const { return x0_; }
  double fd_step() const { return h_; }

  struct Counters {
    long residual_evaluations = 0;
    long tangent_residual_evaluations = 0;  // of those, inside assemble_tangent
    long tangent_assemblies = 0;
    double residual_seconds = 0.0, tangent_seconds = 0.0;
  };
  const Counters& counters() const { return counters_; }

 private:
  void build_graph(const StaticOptions& options);
  void build_exact_plan();
  void probe_boundary_conditions();
  void place(const Eigen::VectorXd& u);  // nodes.x (and dependent nodes) at u
  // Net force of all sets, or only of the sets without a closed-form tangent (fd_sets_).
  bool force_of(const Eigen::VectorXd& u, Eigen::VectorXd& g, bool fd_sets_only);
  bool fd_columns(const Eigen::VectorXd& u, bool fd_sets_only);  // writes the FD columns
  bool add_exact_stiffness();
  // Value index of the 3x3 block (row node slot r, column node slot c) and its column stride.
  std::pair<int, int> block(Index r, Index c) const;

  Model& model_;
  std::vector<Index> slot_;       // node -> slot (independent) or -1 (dependent)
  std::vector<Index> slot_node_;  // slot -> node
  std::vector<const EmbeddedCords*> embedded_;
  std::array<std::vector<double>, 3> x0_;
  std::vector<unsigned char> bc_mask_, constrained_;
  Eigen::VectorXd target_;
  double L_ = 1.0, h_ = 1e-5, s_ = 0.0;

  SpMat K_;
  std::vector<long> transpose_of_;  // value index -> index of the transposed entry
  StaticTangent tangent_ = StaticTangent::exact;

  // Exact-tangent plans (value positions in K_, made once).
  struct HexPlan {
    const HexSet* set = nullptr;
    std::vector<int> base;    // per element, 64 blocks (row node a, column node b): a * 8 + b
    std::vector<int> stride;  // per element, 8 column strides (per column node b)
  };
  struct CableEntry {
    int base, stride;
    double coef;  // +-N_I(xi_b) N_J(xi_c): sign + for (end, end), - for the two cross blocks
  };
  struct CablePlan {
    const CableSet* set = nullptr;
    std::vector<int> ptr;  // per cable: entries [ptr[e], ptr[e + 1])
    std::vector<CableEntry> entries;
  };
  std::vector<HexPlan> hex_plans_;
  std::vector<CablePlan> cable_plans_;
  std::vector<ForceSet*> fd_sets_;  // sets without a closed-form tangent
  std::vector<std::vector<Index>> groups_;
  int ncolor_ = 0;

  mutable Nodes probe_;  // scratch for BoundaryConditions::apply probes (v, m only)
  mutable std::array<std::vector<double>, 3> probe_R_;
  Eigen::VectorXd g0_, gp_, gm_, up_;
  Counters counters_;
};

}  // namespace calib::fe
