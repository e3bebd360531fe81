// Static equilibrium path of an explicit-engine Model (docs/design.md "Quasi-static tests"): the
// same specimen, built for Model::run, solved as a sequence of equilibrium states instead of a
// slow explicit run (the paper ran its quasi-static tests at 0.5 m/s "because slower loading
// cost too much time").
//
// Quasi-static interpretation of the model's own loading:
//   * pseudo-time t: every prescribed-velocity DOF sits at x0 + integral_0^t v_bc dt, where v_bc
//     is exactly what BoundaryConditions::apply() imposes (so ramps, symmetry planes and "a
//     fixed DOF wins" keep their explicit meaning); fixed and symmetry DOFs stay at x0;
//     symmetry planes must be axis-aligned (an oblique plane throws std::invalid_argument);
//   * no inertia, no bulk viscosity (v = 0): the residual is the net nodal force of all
//     ForceSets on the free DOFs, g = f_int - f_ext = -(sum of ForceSet::add_forces);
//   * EmbeddedCords: dependent nodes are eliminated (x_b from their hosts by
//     constrain_position, forces moved to hosts by transfer_forces), never unknowns;
//   * RigidWall (fixed or prescribed_velocity; free_mass is dynamic and throws): STICK contact.
//     A slave node whose gap has closed is tied to the wall (normal displacement = wall motion,
//     tangential position frozen where it touched), released if the wall would have to pull
//     it. This is the static equivalent of high-friction contact: it is exact for no-slip
//     (FRIC >= 1) and an assumption for the paper's Coulomb 0.778, to be checked against the
//     explicit run (the compression prism's faces barely slide when mu ~ 0.8 holds them).
//     A wall with friction 0 is frictionless instead: only the DOF along its normal (which must
//     be axis-aligned) is tied, and when no BC holds a tangential DOF the in-plane rigid motions
//     are held by a 3-2-1 support of two slave nodes, which carries no load at equilibrium.
//
// Solution: load stepping over output times with step halving on failure and step growth on
// success; each step starts from a tangent (Euler) predictor, kept only if it lowers the free
// residual (near a singular tangent, past a bifurcation, it amplifies round-off off the path),
// and is solved by KINSOL's Newton method with line search (KIN_LINESEARCH; KINSOL user guide
// v6.4, sec. "KINSOL mathematical considerations"). The tangent is sparse and symmetric (the
// F-bar hex forces are the gradient of the discrete energy), assembled from the closed-form
// element stiffnesses of the hexes and cables (StaticTangent::exact, the default) or from
// coloured central differences of the residual (StaticTangent::finite_difference), and
// factorised by CHOLMOD supernodal LLT (LDLT fallback when not positive definite), wrapped as a
// custom SUNLinearSolver; see static_system.hpp.
//
// Example (the Model::run example of calib/fe/model.hpp, solved statically):
//   StaticOptions opt;
//   opt.t_end = 4.0;  opt.output_dt = 0.05;
//   auto stats = solve_static_path(model, opt, [&](Model& m, const StaticState& s) {
//     curve.push_back({s.time(), s.reaction(blk.face(Face::xmax))[0]});
//   });
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/nodes.hpp"

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace calib::fe {

class RigidWall;

// Sparse factorisation behind the custom SUNLinearSolver.
enum class StaticFactorization {
  cholmod_supernodal,  // Eigen::CholmodSupernodalLLT; LDLT (CholmodSimplicialLDLT) if not SPD
  simplicial_ldlt,     // Eigen::SimplicialLDLT (no CHOLMOD), for comparison
};

// Tangent of the residual (static_system.hpp):
//   exact:             HexSet and CableSet element stiffnesses in closed form (hex8_stiffness.hpp,
//                      CableSet::stiffness_block), embedded cord nodes eliminated exactly
//                      (T^T K T with the fixed shape-function weights); coloured central
//                      differences only for force sets the static path does not know;
//   finite_difference: coloured central differences of the whole residual (kept to compare
//                      the two).
enum class StaticTangent { exact, finite_difference };

// Element node lists of a ForceSet the static path does not know (HexSet and CableSet are
// built in): append one std::vector<Index> per element (the nodes it couples) and return true,
// or return false if the set is not yours. Used for the sparsity pattern and its colouring.
using ElementGraphHook = std::function<bool(const ForceSet&, std::vector<std::vector<Index>>&)>;

struct StaticOptions {
  double t_end = 1.0;          // pseudo-time of the last state (ms, the model's loading time)
  double output_dt = 0.0;      // callback every output_dt (0: only at t_end); always also at t = 0
  int initial_substeps = 1;    // load steps per output interval to try first
  int max_step_halvings = 12;  // a step cut below (output interval) / 2^this fails the path

  // Newton (KINSOL). Convergence: ||g_free||_inf <= force_tol * F_ref, F_ref = the largest
  // |net force| seen at any constrained DOF so far on the path (a reaction-level force), but
  // at least the nodal force of a 1e-3 strain (mean tangent diagonal x node spacing), so the
  // test is relative, unit-free, and above round-off at tiny loads.
  double force_tol = 1e-10;
  int max_newton_iterations = 30;
  // KINSOL msbset: Newton iterations between tangent updates. 1 = full Newton (quadratic);
  // > 1 = modified Newton, the factorisation reused while KINSOL's residual monitoring sees
  // progress (KINSOL user guide, KINSetMaxSetupCalls / KINSetMaxSubSetupCalls).
  int max_setup_calls = 1;
  // Modified Newton only: refactorise when an iteration reduces ||g|| by less than this factor
  // (KINSetResMonConstValue).
  double residual_monitor = 0.3;
  // Modified Newton only: factorise at the start of every load step and contact pass (false:
  // keep the last factorisation across steps while it converges).
  bool setup_each_step = false;
  bool tangent_predictor = true;  // Euler predictor from the last tangent (else: last state)

  StaticTangent tangent = StaticTangent::exact;
  // Central-difference step of the coloured tangent, relative to the node spacing.
  double fd_relative_step = 1e-5;
  StaticFactorization factorization = StaticFactorization::cholmod_supernodal;

  int max_contact_passes = 8;      // re-solves of a step after tying / releasing wall nodes
  double contact_gap_tol = 1e-9;   // relative to the node spacing
  ElementGraphHook element_graph;  // sets other than HexSet / CableSet
  int print_level = 0;             // KINSOL print level (0-3) to stderr
  // At every output state, assemble the exact tangent and test its free block for positive
  // definiteness (StaticState::positive_definite; tangent_spectrum.hpp): one assembly and one
  // Cholesky per output point.
  bool check_stability = false;
};

// Per converged load step.
struct StaticStepInfo {
  double t = 0.0;
  double dt = 0.0;
  int newton_iterations = 0;     // KINSOL nni
  int tangent_setups = 0;        // factorisations (KINSOL lsetup calls)
  int residual_evaluations = 0;  // KINSOL nfe (excluding the tangent's FD evaluations)
  int contact_passes = 0;
  double residual = 0.0;                 // final ||g_free||_inf / F_ref
  std::vector<double> residual_history;  // ||g_free||_inf / F_ref after each residual evaluation
  // ||g_free||_inf / F_ref at each accepted Newton iterate where the tangent was rebuilt, and at
  // the converged one: with max_setup_calls = 1 (full Newton) one entry per iteration.
  std::vector<double> iterate_residuals;
};

struct StaticStats {
  int steps = 0;         // converged load steps
  int failed_steps = 0;  // cut and retried
  int newton_iterations = 0;
  int tangent_assemblies = 0;
  int factorizations = 0;  // numeric
  int symbolic_analyses = 0;
  int residual_evaluations = 0;  // all, including FD tangents and predictors
  int tangent_residual_evaluations =
      0;           // of those, inside the tangent (0 for hexes + cables, exact)
  int colors = 0;  // colour groups of the node graph (FD columns = 6 * colors)
  long free_dofs = 0, constrained_dofs = 0, dependent_dofs = 0;
  double wall_seconds = 0.0;
  double tangent_seconds = 0.0;  // tangent assembly (exact or FD, FD residuals included)
  double symbolic_seconds = 0.0;
  double numeric_seconds = 0.0;  // numeric factorisations
  double solve_seconds = 0.0;    // triangular solves
  double residual_seconds =
      0.0;  // residual evaluations by KINSOL and predictors (FD tangent's included)
  bool used_ldlt_fallback = false;
  int ldlt_factorizations = 0;  // of the numeric ones, LDL^T after a failed LLT (not SPD)
  std::vector<StaticStepInfo> step_info;
};

// The converged state handed to the callback. Model::reaction() belongs to the explicit
// integrator (Model has no setter, and its reaction arrays are private), so the static
// reactions live here: R = -(net ForceSet force) on every constrained DOF (prescribed, fixed,
// symmetry, tied to a wall), the force the supports exert on the model; zero on free DOFs.
// Positions are in model.nodes().x (v = 0, so Model::position_at_output() gives them too).
class StaticState {
 public:
  double time() const { return t_; }
  std::array<double, 3> reaction(const NodeSet& nodes) const;
  // Normal force the model exerts on the wall (N, >= 0 in compression; RigidWall::force()'s
  // meaning), summed over the nodes tied to it.
  double wall_force(const RigidWall& wall) const;
  std::size_t wall_contact_count(const RigidWall& wall) const;
  const std::array<std::vector<double>, 3>& reactions() const { return R_; }
  const StaticStepInfo& step() const { return step_; }
  // StaticOptions::check_stability: whether the free block of the tangent at this state is
  // positive definite (a stable equilibrium); empty when not checked.
  std::optional<bool> positive_definite;

  // For the implementation (static_solver.cpp).
  struct WallTies {
    const RigidWall* wall = nullptr;
    std::vector<Index> nodes;
    std::array<double, 3> normal{};
  };
  double t_ = 0.0;
  std::array<std::vector<double>, 3> R_;
  std::vector<WallTies> walls_;
  StaticStepInfo step_;
};

using StaticCallback = std::function<void(Model&, const StaticState&)>;

// Solves the equilibrium path t in (0, t_end], calling `callback` at t = 0 and every output
// time. Leaves the model at the last converged state (nodes.x, v = 0, nodes.f = net force).
// Throws SimulationFailure (time_step_too_small: the load step fell below the halving limit;
// setup: an unsupported constraint / BC) naming the time and the last KINSOL flag.
StaticStats solve_static_path(Model& model, const StaticOptions& options,
                              const StaticCallback& callback = {});

}  // namespace calib::fe
