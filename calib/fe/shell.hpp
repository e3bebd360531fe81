// Belytschko-Tsay shells (LS-DYNA ELFORM 2, [BLT84], [LST Belytschko-Tsay shell]) with MAT_024
// plane-stress J2 plasticity at NIP points through the thickness (docs/theory.md 5.1-5.8), and
// the nodal rotational degrees of freedom they need.
//
// The integrator (model.hpp, nodes.hpp) has translational DOFs only. The rotations live here:
//   ShellRotationState  nodal angular velocity w (global, rad/ms), the moment accumulator of the
//                       current cycle, the rotary inertia, rotational fixity, and the additive
//                       rotation vector (output only); shared (std::shared_ptr) by
//   ShellSet            a ForceSet: at x^n, from v^(n-1/2), w^(n-1/2) and dt^(n-1/2) it updates the
//                       stresses, adds -f_int (+ pressure) to nodes.f and -m_int to the moment
//                       accumulator; adds the translational lumped mass rho t A / 4 (5.8);
//   ShellRotations      a Constraint: in constrain_velocity (it receives dt^(n+1/2)) it advances
//                       w^(n+1/2) = w^(n-1/2) + dt_avg M / I with the integrator's dt_avg =
//                       (dt^(n-1/2) + dt^(n+1/2)) / 2 (dt_avg = dt on the first step, 6.1), then
//                       applies the rotational BCs, then clears the moment accumulator.
//
// Energies (the balance of energy.hpp must close, 6.5):
//   - ShellSet reports as `internal` the trapezoidal work of its internal forces AND moments,
//     1/2 (f^(n-1) + f^n) . v^(n-1/2) dt + 1/2 (m^(n-1) + m^n) . w^(n-1/2) dt, minus the hourglass
//     part, which goes to `hourglass` (per element 1/2 (Q^(n-1) + Q^n) . qdot dt, 5.5); the
//     pressure work goes to `external`.
//   - The rotational kinetic energy 1/2 I |w_mean|^2 (w_mean = (w^(n-1/2) + w^(n+1/2)) / 2, the
//     same convention as the Model's translational kinetic energy) is invisible to the Model's
//     `kinetic`. ShellRotations therefore reports its CHANGE each cycle as `internal` of its
//     EnergyIncrement (plus the work dissipated by the optional angular damping). So
//     Model::energies().internal = sum over sets of internal_per_set (deformation energy)
//     + rotational kinetic energy change (+ angular-damping loss); internal_per_set[shell set]
//     is the plate deformation energy proper; ShellRotations::kinetic_energy() gives the
//     rotational kinetic energy for per-part reports (Fig. 16 of [KM07]: add it to plate KE).
//     Initial angular velocities are allowed; their kinetic energy is then not in
//     energies().initial, only its change is booked (the balance still closes).
//   Rotational DOFs in Nodes/Model (Nodes::w, Nodes::mom, Nodes::inertia, rotational BC masks,
//   a kinetic energy with the rotary part) would make this bookkeeping unnecessary.
//
// Example (clamped square plate, 1.6 mm 2024 aluminium):
//   Model model;
//   Plate plate = add_plate(model.nodes(), {.nx = 40, .ny = 40, .lx = 260, .ly = 260});
//   Shells sh = add_shells(model, "plate", plate.quads, models::paper_plate_material(), {.thickness
//   = 1.6}); clamp(model, sh, plate.boundary()); model.run(3.5); auto eps =
//   sh.set.surface_strain(e, -1);   // global (exx, eyy, gxy) on the -z (distal) face
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"
#include "models/j2_plasticity.hpp"
#include "models/material_set.hpp"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace calib::fe {

class Model;
struct ShellRates;

using Quad = std::array<Index, 4>;  // counter-clockwise seen from the +normal side
using QuadConnectivity = std::vector<Quad>;

// ----- structured plate mesher -------------------------------------------------------------
struct PlateSpec {
  int nx = 1, ny = 1;
  double lx = 1.0, ly = 1.0;  // mm
  std::array<double, 3> origin{0.0, 0.0,
                               0.0};  // corner with the smallest x, y; plate in z = origin[2]
};

enum class Edge { xmin, xmax, ymin, ymax };

struct Plate {
  PlateSpec spec;
  Index first_node = 0;
  QuadConnectivity quads;  // element e = i + nx j, nodes (i,j) (i+1,j) (i+1,j+1) (i,j+1): normal +z
  Index node(int i, int j) const { return first_node + static_cast<Index>(i + (spec.nx + 1) * j); }
  Index element(int i, int j) const { return static_cast<Index>(i + spec.nx * j); }
  NodeSet edge(Edge e) const;
  NodeSet boundary() const;  // all four edges
  NodeSet all_nodes() const;
};

Plate add_plate(Nodes& nodes, const PlateSpec& spec);

// ----- rotational state shared by ShellSet and ShellRotations -------------------------------
struct ShellRotationState {
  explicit ShellRotationState(std::size_t n_nodes);
  std::size_t size() const { return inertia.size(); }
  std::array<std::vector<double>, 3> w;      // angular velocity w^(n+1/2) between cycles, rad/ms
  std::array<std::vector<double>, 3> mom;    // moment accumulator of the current cycle, N mm
  std::array<std::vector<double>, 3> theta;  // additive rotation vector sum(w dt), rad (output)
  std::vector<double> inertia;       // rotary inertia per node, g mm^2 (same about any axis)
  std::vector<unsigned char> fixed;  // 1: all three rotations fixed (clamped)
};

// ----- Belytschko-Tsay shell set -----------------------------------------------------------
enum class ThicknessRule { gauss, lobatto };

struct ShellOptions {
  double thickness = 1.0;  // mm (constant: ISTUPD = 0, LS-DYNA default)
  int nip = 5;             // through-thickness points: Gauss 1, 2, 3, 5; Lobatto 3, 5
  ThicknessRule rule = ThicknessRule::gauss;
  double shear_factor = 5.0 / 6.0;  // kappa_s (LS-DYNA SHRF)
  // Hourglass stiffness coefficients r_theta, r_w, r_m of [BLT84] (5.5); 0.01-0.05 recommended.
  // Constants dimensionally consistent as in [AEROS finthgcbt.f90 gethgconstbt]:
  //   C_theta = r_theta E t^3 A BB / 192 (x Chiang's (1 + 2 kappa A / (3 t^2)) if chiang_bending),
  //   C_w = r_w kappa G t^3 BB / 12,  C_m = r_m E t A BB / 8,  BB = sum_I (B1I^2 + B2I^2).
  double hg_bending = 0.05, hg_transverse = 0.05, hg_membrane = 0.05;
  bool chiang_bending = false;
  // Drilling stabilisation (5.4 "add a tiny drilling stiffness"): per node a moment about e3
  // m_zI += k_d (w3_I - Omega) dt, Omega = in-plane spin of the element from its translations,
  // k_d = r_d E t A alpha / ((1 - nu^2) L_s^2) (drilling frequency sqrt(r_d) times the membrane
  // limit), with the reaction on the in-plane translations so that it is objective and does no
  // net work in rigid rotation. Without it the drilling rotation of an edge node has no stiffness
  // and, once its element has rotated (rolled strip), takes up energy and drifts. Work ->
  // hourglass.
  double drill = 0.01;
  int isdo = 0;  // stable step length (6.3): 0 area / longest side, 1 area / longest diagonal
  // Rotary inertia per element and node I = (rho t A / 4) alpha (5.8). The largest rotational
  // eigenvalue of one element (lumped masses; transverse shear coupled with v_z, plus bending):
  //   lambda_rot <= (kappa G / rho) (4 / L^2 + 1 / alpha) + E t^2 / (3 (1 - nu) rho L^2 alpha)
  // stays below the membrane limit (2 c / L_s)^2, c^2 = E / (rho (1 - nu^2)), L = L_s, when
  //   alpha >= alpha_need = 1.1 (g L_s^2 + t^2 / (3 (1 - nu))) / (4 / (1 - nu^2) - 4 g),
  //   g = kappa G / E (1.1: margin for the hourglass stiffness). alpha = max(t^2 / 12,
  // rotary_scale alpha_need): with the default 1 the rotations never set the step (LS-DYNA also
  // scales shell rotary inertia); rotary_scale = 0 keeps the physical t^2 / 12 and the element
  // step is then reduced by sqrt(alpha / alpha_need) instead.
  double rotary_scale = 1.0;
  double warp_tolerance =
      1e-3;  // warn when max |z_I| / sqrt(A) exceeds it (5.6; BWC not implemented)
};

class ShellSet final : public ForceSet {
 public:
  ShellSet(std::string name, const Nodes& nodes, QuadConnectivity quads,
           const models::J2Material& material, ShellOptions options,
           std::shared_ptr<ShellRotationState> rotations);

  std::string name() const override { return name_; }
  void add_mass(std::vector<double>& m) const override;
  void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  double stable_dt(const Nodes& nodes) const override;
  std::string stable_dt_detail() const override;

  // Uniform pressure p(t) (MPa) on every element, a follower load along +normal (e3 of 5.1).
  void set_pressure(std::function<double(double)> p) { pressure_ = std::move(p); }
  // Zero stresses, plastic strains, hourglass stresses, strains and energy histories (fresh run).
  void reset_history();

  std::size_t size() const { return quads_.size(); }
  const QuadConnectivity& quads() const { return quads_; }
  const ShellOptions& options() const { return opt_; }
  const models::J2Material& material() const { return mat_; }
  const std::shared_ptr<ShellRotationState>& rotations() const { return rot_; }
  double density() const { return mat_.rho; }

  // Total in-plane strain at the surface z = side t/2 (side = +1: +normal face, -1: the other),
  // eps_m + z kappa from the integrated co-rotational rates (5.7 end), rotated to the global
  // x/y axes: (exx, eyy, gamma_xy engineering). For the plate meshed by add_plate, side -1 is the
  // -z face (the distal surface when the impact comes from +z).
  std::array<double, 3> surface_strain(Index e, int side) const;
  // Effective plastic strain at point g (0 = most negative zeta) and at the outermost points.
  double plastic_strain(Index e, int g) const {
    return ep_[static_cast<std::size_t>(e) * nip_ + g];
  }
  double surface_plastic_strain(Index e, int side) const {
    return plastic_strain(e, side > 0 ? nip_ - 1 : 0);
  }
  // In-plane stress (local co-rotational frame) at point g.
  std::array<double, 3> stress(Index e, int g) const;
  int nip() const { return nip_; }
  double zeta(int g) const { return zeta_[g]; }

  double hourglass_energy() const { return e_hg_; }
  double internal_energy() const { return e_int_; }  // deformation energy (hourglass excluded)
  double external_work() const { return e_ext_; }    // pressure work
  int warped_elements() const {
    return n_warped_;
  }  // elements above warp_tolerance at the last scan
  double max_warpage() const { return max_warp_; }         // max |z_I| / sqrt(A) seen
  double element_area(Index e) const { return area_[e]; }  // current (last force evaluation)

 private:
  std::string name_;
  QuadConnectivity quads_;
  models::J2Material mat_;
  models::PiecewiseLinearJ2 law_;
  ShellOptions opt_;
  std::shared_ptr<ShellRotationState> rot_;
  int nip_ = 5;
  std::array<double, 5> zeta_{}, weight_{};
  std::function<double(double)> pressure_;

  // Per element per point (index e * nip + g): in-plane stress (local frame), plastic strain.
  std::vector<double> s11_, s22_, s12_, ep_;
  std::vector<double> sy_;  // sigma_y(ep_) per point, kept with ep_ (the kernel's elastic test)
  // Per element: transverse shear resultants (Qx, Qy), hourglass stresses, strain accumulators,
  // current rotation rows (e1, e2, e3), area, stable step.
  std::vector<double> qx_, qy_;
  std::array<std::vector<double>, 9> hg_;      // QB_x, QB_y, QB_3, QM_x, QM_y, drilling m_z1..4
  std::array<std::vector<double>, 6> strain_;  // eps_m (xx, yy, gxy), kappa (xx, yy, 2xy) local
  std::array<std::vector<double>, 9> R_;
  std::vector<double> area_, dt_e_;
  std::vector<double> ref_area_;
  std::vector<double> kdrill_;     // per element drilling stiffness k_d
  std::vector<double> rot_ratio_;  // per element min(1, sqrt(alpha / alpha_need)): step reduction
  // Per element nodal output of the kernel, scattered afterwards: 4 nodes x (f3, m3, fext3).
  std::vector<double> fe_;
  // Nodal forces/moments of the previous cycle for the trapezoidal energy sums.
  std::array<std::vector<double>, 6> f_prev_, f_now_;
  std::array<std::vector<double>, 3> fx_prev_, fx_now_;
  std::vector<Index> touched_;  // nodes of the set (sorted, unique)

  double e_hg_ = 0.0, e_int_ = 0.0, e_ext_ = 0.0;
  mutable double dt_min_ = 0.0;
  mutable Index dt_elem_ = -1;
  int n_warped_ = 0;
  double max_warp_ = 0.0;
  double c_ = 0.0;  // plate wave speed sqrt(E / (rho (1 - nu^2)))

  void scan_geometry(const Nodes& nodes);

  // The stages of add_forces with element history (shell.cpp; the others in shell_kernel.hpp).
  struct KernelConstants {
    double p, kGt, cB, cW, cM;  // pressure, shear resultant and hourglass stiffness factors
    double nu_el, c0_el, G_el;  // elastic plane-stress constants of the law
  };
  // The element in its frame as pointers to element_forces' local arrays (shell_kernel.hpp).
  struct ShellElement {
    double A;
    const double *xl, *yl, *B1, *B2;
    const double (*vl)[3], (*wl)[3];
  };
  KernelConstants kernel_constants(double t) const;
  bool element_forces(std::size_t e, const Nodes& nodes, double dt, KernelConstants C,
                      double& hg_work, double& warp, int& warped);
  void integrate_thickness(std::size_t e, const ShellRates& r, double dt, const KernelConstants& C,
                           double N[3], double M[3]);
  void hourglass_forces(std::size_t e, const ShellElement& el, const KernelConstants& C, double dt,
                        double fl[4][3], double ml[4][3], double& hg_work);
  void drilling_forces(std::size_t e, const ShellElement& el, double dt, double fl[4][3],
                       double ml[4][3], double& hg_work);
  void scatter(Nodes& nodes, double dt, double hg_work, EnergyIncrement& de);
};

// ----- rotational integrator ----------------------------------------------------------------
class ShellRotations final : public Constraint {
 public:
  ShellRotations(std::string name, std::shared_ptr<ShellRotationState> state)
      : name_(std::move(name)), st_(std::move(state)) {}
  std::string name() const override { return name_; }
  void constrain_velocity(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;

  // Clamp: all three rotations of the nodes fixed (translations go through Model::bc()).
  void fix(const NodeSet& nodes);
  // Angular mass-proportional damping (1/ms), the same implicit form as ModelOptions::mass_damping;
  // for dynamic relaxation only. Its dissipation is booked as internal (see header).
  void set_damping(double c) { damping_ = c; }
  double kinetic_energy() const { return ke_; }  // rotational, at t^n (w_mean)
  double damping_loss() const { return e_damp_; }
  const ShellRotationState& state() const { return *st_; }
  const std::shared_ptr<ShellRotationState>& shared_state() const { return st_; }
  void reset() {
    dt_prev_ = 0.0;
    ke_ = 0.0;
    e_damp_ = 0.0;
  }

 private:
  std::string name_;
  std::shared_ptr<ShellRotationState> st_;
  double damping_ = 0.0, dt_prev_ = 0.0, ke_ = 0.0, e_damp_ = 0.0;
};

// ----- nodal loads
// --------------------------------------------------------------------------------- Forces and
// moments of fixed global direction on a node set, scaled by s(t) (per node, N and N mm); moments
// go to the shell rotational state. External work booked trapezoidally like every other force
// (6.5): 1/2 (F^(n-1) + F^n) . v^(n-1/2) dt + 1/2 (M^(n-1) + M^n) . w^(n-1/2) dt.
class NodalLoads final : public ForceSet {
 public:
  NodalLoads(std::string name, NodeSet nodes, std::array<double, 3> force,
             std::array<double, 3> moment, std::function<double(double)> scale,
             std::shared_ptr<ShellRotationState> rotations = nullptr);
  std::string name() const override { return name_; }
  void add_mass(std::vector<double>&) const override {}
  void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  double stable_dt(const Nodes&) const override { return 1e300; }
  double work() const { return work_; }

 private:
  std::string name_;
  NodeSet nodes_;
  std::array<double, 3> F_, M_;
  std::function<double(double)> s_;
  std::shared_ptr<ShellRotationState> rot_;
  double s_prev_ = 0.0, work_ = 0.0;
};

// ----- convenience ----------------------------------------------------------------------------
struct Shells {
  ShellSet& set;
  ShellRotations& rotations;
};

// Adds a ShellSet and (unless `share` is given, to put several shell parts on one rotational
// state) a ShellRotations constraint to the model. Nodes must all exist already.
Shells add_shells(Model& model, std::string name, QuadConnectivity quads,
                  const models::J2Material& material, ShellOptions options,
                  ShellRotations* share = nullptr);
// Clamped edge: all six DOFs of the nodes fixed (5.8).
void clamp(Model& model, Shells& shells, const NodeSet& nodes);
// Nodes referenced by a quad connectivity (sorted, unique).
NodeSet nodes_of(const QuadConnectivity& quads);

}  // namespace calib::fe
