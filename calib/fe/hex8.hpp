// HexSet: 8-node hexahedra for the near-incompressible rubber (docs/theory.md 4.5).
//
//   * total Lagrangian: the stress of a hyperelastic law is a function of the total F
//     (docs/theory.md 1.7, 4.5), so F = dx/dX is formed from current coordinates and
//     reference-configuration gradients that never change; those (the inverse reference
//     Jacobian and the weight w det J0 at each Gauss point) are computed once at construction
//     and no objective rate is ever needed;
//   * 2x2x2 Gauss points for the isochoric response, element-constant volume ratio
//     theta = v / V0 (F-bar with the exact mean dilatation: de Souza Neto et al. 1996,
//     Simo-Taylor-Pister 1985), F_bar = (theta / J_g)^(1/3) F_g, so PR = 0.495 does not lock
//     and, being fully integrated, there are no hourglass modes (zero hourglass energy);
//   * internal forces are the exact derivative of the discrete energy
//       Pi = sum_g w_g detJ0_g W(C_bar_g)
//     (consistent F-bar linearisation, see hex8.cpp), so energy is conserved to O(dt^2);
//   * bulk viscosity q = rho L (Q1 L eps_kk^2 - Q2 c eps_kk) in compression (docs/theory.md
//     6.4), applied as an element pressure, its work counted in the internal energy and also
//     reported on its own;
//   * stable step dt_e = L / (Q + sqrt(Q^2 + c^2)), c = sqrt((K + 4G/3) / rho) with the
//     small-strain moduli and the current density (docs/theory.md 6.3); L from StepEstimate
//     below (default: the element eigenvalue bound, because LS-DYNA's V / A_max is not
//     conservative for this element).
//
// Every law of models::RubberLaws is supported, chosen per set at run time; the element kernel
// (its stages in hex8_kernel.hpp) is a template on the law's Kernel (no virtual call per Gauss
// point) and runs over batches of kBatch elements in structure-of-arrays layout so that the
// compiler vectorises across elements.
// Element forces go into per-element buffers and are gathered node by node in a fixed order,
// so results are bit-identical for any OpenMP thread count.
//
// Example:
//   calib::fe::Nodes nodes;
//   auto blk = calib::fe::add_block(nodes, {.nx = 4, .ny = 4, .nz = 4, .lx = 10, .ly = 10, .lz =
//   10}); calib::fe::HexSet rubber("rubber", nodes, blk.hexes,
//                            calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495}, 1.02e-3);
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace calib::fe {

// Any law of the open material contract (models/rubber_law.hpp).
using RubberLaw = models::RubberLaw;

// LS-DYNA *CONTROL_BULK_VISCOSITY defaults (docs/theory.md 6.4). q1 = q2 = 0 switches it off.
struct BulkViscosity {
  double q1 = 1.5;
  double q2 = 0.06;
};

// Characteristic length for the stable step (docs/theory.md 6.3).
//   element_bound: L = v / sqrt(2 sum_a |dv/dx_a|^2), the Flanagan-Belytschko (1981) bound on
//                  the element's largest eigenvalue (exact for the dilatational mode, 0.577 h
//                  for a cube). Never above the true critical step (Irons' element bound).
//   lsdyna_face:   L = V / A_max as LS-DYNA (h for a cube). NOT conservative for this fully
//                  integrated element: measured critical steps (power iteration on the kernel,
//                  tests/fe/hex_timestep_test.cpp) are 0.58 h/c for a lone element and 0.82-0.86
//                  h/c for 8x2x2 and 6x6x6 blocks, so TSSFAC 0.9 with it diverges; use it only
//                  for LS-DYNA parity at TSSFAC <= 0.5 (the paper's runs).
//   global_lanczos: the element bound scaled by the ratio r = dt_crit / dt_element of the whole
//                  set, dt_crit = 2 / omega_max of its own lumped-mass system at the current
//                  state, omega_max^2 from a Lanczos run (Paige 1972; Golub & Van Loan 10.1) on
//                  finite differences of the kernel's internal force; refreshed every
//                  GlobalStepOptions::refresh_steps force evaluations or when the element
//                  bound moves by more than `retrigger`, with a safety factor, r >= 1 (never
//                  below the element bound). This is the "global estimator" of Abaqus/Explicit
//                  (Abaqus Analysis User's Guide 6.3.3, "Stability": element-by-element
//                  estimate first, then the continuously updated global estimate) and the
//                  assembled-system counterpart of the element eigenvalue inequality
//                  omega_max <= max_e omega_e (Irons 1970; Belytschko, Liu & Moran,
//                  "Nonlinear finite elements for continua and structures", 2000, 6.3): the set
//                  is one "super-element" with its own mass, so min over sets stays safe when
//                  other sets (cables) and constraints share the nodes. Measured r = 1.4-1.5
//                  for blocks (tests/fe/hex_timestep_test.cpp).
enum class StepEstimate { element_bound, lsdyna_face, global_lanczos };

struct GlobalStepOptions {
  int refresh_steps = 500;  // force evaluations between two Lanczos runs
  int max_iterations = 60;  // Lanczos steps (each one kernel evaluation)
  double tolerance = 1e-4;  // stop when the largest Ritz value moves less than this (relative)
  double safety = 0.95;     // on dt_crit / dt_element (the Ritz value is a lower bound on omega^2)
  double retrigger = 0.05;  // re-run when min dt_element moved by this fraction since the last run
};

// Trilinear shape functions at natural coordinates (docs/theory.md 4.1), LS-DYNA node order.
std::array<double, 8> hex_shape_functions(const std::array<double, 3>& xi);

// Natural coordinates of point p in hex h (Newton on the trilinear map, reference coordinates
// unless `current`); nullopt if Newton fails. The point is inside if all |xi_i| <= 1 (+ tol).
std::optional<std::array<double, 3>> hex_natural_coordinates(const Nodes& nodes, const Hex& h,
                                                             const std::array<double, 3>& p,
                                                             bool current = false);

class HexSet final : public ForceSet {
 public:
  static constexpr int kBatch = 32;  // elements per SoA batch (a few AVX registers per quantity)
  static constexpr int kTail = 8;  // lanes run for a last batch of <= kTail elements (1-hex models)
  // Default of set_min_parallel_batches(): OpenMP only from 128 batches (4096 elements). Below
  // that a step is < 1 ms and the fork/join + barrier, which on a loaded machine waits for a
  // descheduled thread, costs more than it saves; the fit parallelises over runs instead
  // (calib/fit/evaluator.cpp), where nested regions are inactive anyway.
  static constexpr int kMinParallelBatches = 128;

  // Reference geometry is read from nodes.X now; throws SimulationFailure(setup) if an element
  // has a non-positive reference Jacobian at a Gauss point (wrong node order / inverted mesh).
  HexSet(std::string name, const Nodes& nodes, HexConnectivity hexes, RubberLaw law, double rho0,
         BulkViscosity bulk_viscosity = {});

  // ForceSet
  std::string name() const override { return name_; }
  void add_mass(std::vector<double>& m) const override;  // rho0 V0 / 8 per node
  void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  double stable_dt(const Nodes& nodes) const override;  // from the last add_forces scan
  std::string stable_dt_detail() const override;

  // Parameter updates between runs (the fit loop re-uses the mesh). Mass changes with rho0:
  // re-initialise the model after set_density.
  void set_law(const RubberLaw& law) { law_ = law; }
  const RubberLaw& law() const { return law_; }
  // Prony terms on the isochoric stress (models/prony.hpp, docs/theory.md 1.9): internal
  // variables per Gauss point, updated once per add_forces over the physical time
  // time_scale * (t - t_previous) (time_scale > 1: a quasi-static test run faster than the
  // laboratory's, so that the history sees the laboratory's rates). n = 0 switches them off and
  // the kernel is then exactly the elastic one. Resets the history.
  void set_prony(const models::PronySeries<double>& p, double time_scale = 1.0);
  const models::PronySeries<double>& prony() const { return prony_; }
  double prony_time_scale() const { return visco_time_scale_; }
  // Work of the non-equilibrium stress S - S_inf of the Prony terms (the Maxwell arms) on the
  // rubber so far (mJ): dissipated, or held in the arms until they relax. The set's nodal force
  // work is the long-term law's stored energy (models::long_term_material) plus this.
  double viscous_work() const { return visco_work_; }
  void set_density(double rho0) { rho0_ = rho0; }
  double density() const { return rho0_; }
  void set_bulk_viscosity(BulkViscosity bv) { bv_ = bv; }
  BulkViscosity bulk_viscosity() const { return bv_; }
  void set_step_estimate(StepEstimate e) {
    step_estimate_ = e;
    dt_valid_ = false;
    global_valid_ = false;
  }
  void set_global_step_options(const GlobalStepOptions& o) {
    global_opt_ = o;
    global_valid_ = false;
  }
  // global_lanczos: the last measured ratio dt_crit / dt_element (before the safety factor) and
  // how many Lanczos runs / kernel evaluations they took.
  double global_step_ratio() const { return global_ratio_raw_; }
  long global_step_runs() const { return global_runs_; }
  long global_step_evaluations() const { return global_evals_; }
  // 2 / omega_max of this set alone (own lumped mass, no boundary conditions, no bulk
  // viscosity) at the current x, by Lanczos; `element_min` gets min_e dt_e of the element bound
  // at the same state. Leaves the set's energy history untouched. Public for the tests.
  double lanczos_critical_step(const Nodes& nodes, double& element_min, int max_iterations = 60,
                               double tolerance = 1e-4);
  StepEstimate step_estimate() const { return step_estimate_; }
  // Element kernel and force gather use OpenMP only for at least this many batches (results
  // are bit-identical either way).
  void set_min_parallel_batches(int n) { min_parallel_batches_ = n; }
  // Forget the energy history (previous-step forces) before a fresh run.
  void reset_history();

  std::size_t size() const { return hexes_.size(); }
  const HexConnectivity& connectivity() const { return hexes_; }
  const NodeSet& node_list() const { return node_list_; }  // global ids of the set's nodes
  double reference_volume() const;                         // sum of V0
  double bulk_viscosity_work() const { return bv_work_; }  // mJ, dissipated so far

  // --- Output and checks; not in the hot path. ------------------------------------------
  // Gauss-point average of the Cauchy stress per element, Voigt (11, 22, 33, 12, 23, 13), MPa.
  std::vector<std::array<double, 6>> element_cauchy(const Nodes& nodes) const;
  std::vector<double> element_volume_ratio(const Nodes& nodes) const;  // theta = v / V0
  // Stored energy sum_g w detJ0 W(C_bar_g) evaluated with the law's own energy() (Eigen path
  // of models/), i.e. independently of the force kernel: the reference for energy tests.
  double strain_energy(const Nodes& nodes) const;
  // Internal nodal forces (no bulk viscosity) at the current configuration, per global node,
  // added into f (which must be sized to nodes.size()).
  void internal_forces(const Nodes& nodes, std::array<std::vector<double>, 3>& f) const;

 private:
  template <class Kernel>
  void run_kernel(const Kernel& law, const Nodes& nodes, double t, bool with_bv, bool commit);
  // commit: advance the Prony history to t (the one evaluation per step); otherwise read it.
  void run_law_kernel(const Nodes& nodes, double t, bool with_bv, bool commit = false);
  void reset_prony_history();
  // The Prony overstress -DEV(sum h) (PK2 at C_bar, Voigt) of element e at Gauss point q from the
  // committed history (output and the reference force path).
  std::array<double, 6> viscous_pk2(std::size_t e, int q, const double c[6], double theta) const;
  void gather_forces();

  std::string name_;
  HexConnectivity hexes_;
  RubberLaw law_;
  double rho0_;
  BulkViscosity bv_;
  StepEstimate step_estimate_ = StepEstimate::element_bound;
  int min_parallel_batches_ = kMinParallelBatches;
  GlobalStepOptions global_opt_;
  bool global_valid_ = false;
  double global_ratio_ = 1.0, global_ratio_raw_ = 1.0, global_dt_ref_ = 0.0;
  long global_age_ = 0, global_runs_ = 0, global_evals_ = 0;

  // Reference data per batch, SoA: [batch][quantity][lane]. Padding lanes repeat the last
  // element and are never scattered.
  std::vector<double> ref_;   // per batch: 8 GP x (9 J0^-1 + 1 w detJ0) x kBatch
  std::vector<double> vol0_;  // V0 per element (padded)
  std::vector<Index> conn_;   // per batch: 8 x kBatch local node ids (padded)
  std::size_t nbatch_ = 0;

  // Per-element forces and node-wise gather (deterministic assembly).
  std::vector<double> fe_;  // per batch: 24 x kBatch (internal force incl. bulk viscosity)
  NodeSet node_list_;       // local node -> global node
  std::vector<Index> inc_ptr_, inc_slot_;  // CSR: local node -> slots in fe_ (batch, a, lane)
  std::array<std::vector<double>, 3> f_now_, f_prev_;  // set's internal force per local node
  bool have_prev_ = false;

  // Time step scan results (from add_forces at the current configuration).
  std::vector<double> dt_elem_;   // per element (padded)
  std::vector<double> bv_power_;  // per element: q * (-eps_kk) * v, >= 0
  double dt_min_ = 0.0;
  Index dt_elem_min_ = -1;
  bool dt_valid_ = false;
  double bv_work_ = 0.0;
  double last_t_ = 0.0;

  // Prony history (hex8_kernel.hpp ViscoBatch layout), per batch: n x 6 x 8 x kBatch for h, then
  // 6 x 8 x kBatch each for S_D, C_bar and the non-equilibrium stress of the last committed
  // evaluation.
  models::PronySeries<double> prony_;
  double visco_time_scale_ = 1.0;
  std::vector<double> visco_h_, visco_sd_, visco_cb_, visco_sq_, visco_work_elem_;
  bool visco_started_ = false;
  double visco_t_ = 0.0, visco_work_ = 0.0;
};

}  // namespace calib::fe
