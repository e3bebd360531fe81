// The virtual laboratory: small explicit FE models of the laboratory tests of [KM07] part II
// §3-5, each built from a small parameter struct (Setup) and run for a MaterialSet, returning
// what the laboratory measured (nominal stress-strain or load-displacement) plus run statistics.
//
//   tension_x            75 x 20 x 10 mm, 33 x 9 x 6 hexes (2.273 x 2.222 x 1.667 mm: 75/33,
//                        20/9, 10/6 — the paper's "2.22 x 2.27 x 1.67" read as y x x x z, which
//                        makes the shared-node cord angle atan(2.222 / (3 * 2.273)) = 18.05 deg,
//                        Table 1's "~18 deg"), 4 cord layers; both ends pulled at +-v in x with y,
//                        z fixed on the end faces (§4); nominal stress = end reaction / 200 mm^2,
//                        nominal strain = elongation / 75 mm, to 40 %.
//   tension_y            20 x 75 x 10 mm, 9 x 33 x 6 hexes (2.222 x 2.273 x 1.667), same cords
//                        (still at ~18 deg to x: atan(2.273 / (3 * 2.222)) = 18.83 deg), to 110 %.
//   compression_prism    the equivalent prism of the 25 mm cylinder (§3, Fig. 3): side R sqrt(pi)
//                        = 22.16 mm, 18 mm high, 9 x 9 x 11 hexes (2.462 x 2.462 x 1.636 mm,
//                        angle atan(1/3) = 18.43 deg), 5 cord layers (r = 0.357 <=> the paper's
//                        0.737 rho0, §5); compressed in z between rigid walls with friction 0.778
//                        (§5) to 75 %; nominal stress = wall force / initial area.
//   compression_cylinder rubber-only 25 mm x 18 mm cylinder, O-grid hex mesh (Fig. 8).
//   drop_hammer          prism on a fixed wall, hit by a 12 kg rigid wall at 7 m/s (§5, Fig. 9a).
//   gas_gun              same, 0.385 kg at 50 m/s (§5, Fig. 9b).
//
// Cords (docs/theory.md 3.4): shared_node = two-node cables between hex nodes along the
// diagonal family (i, j) -> (i + 3, j + 1) of each cord layer, every `cord_stride`-th line
// (stride 3 gives the cord spacing dy = one cell, the paper's bookkeeping of §8, and r = 0.567
// for the tension specimens); the angle is then set by the mesh and MaterialSet::cord_angle_deg
// is not used. embedded = straight cords at MaterialSet::cord_angle_deg with the same
// perpendicular spacing and exact equal z spacing, tied to the hexes (EmbeddedCords).
// Reduced density (docs/theory.md 3.5): rho = rho0 / (1 + r), r = sum(L0) * area / V_rubber
// from the cords actually built; rubber and cords both get rho.
//
// Quasi-static by explicit dynamics: a smooth velocity ramp (fe::smooth_ramp) then constant
// speed; the paper's speed is 0.5 m/s (§4), a loading time long against the wave transit is
// enough (Setup::fast()), and RunStats::verdict says whether it was and, if not, from which
// strain (judge_quasi_static: excess KE / IE, load drop; the static path adds Newton failure).
//
// Cost: build() is a few ms (mesh, cords, hex reference data), so simulate() rebuilds the model
// for every call: a fit may call it hundreds of times on the same Setup without any state.
//
// Inertia: during the ramp the recorded force (tension: end reaction; compression: platen
// force) is the quasi-static one: the measured force less the effective mass of the
// accelerating affine velocity field times the ramp's acceleration (specimen_simulate.cpp,
// affine_effective_mass); the compression support_force column and the impacts are recorded
// as measured.
//
// Example:
//   auto setup = calib::specimens::Setup::fast(calib::specimens::Test::tension_x);
//   auto res = calib::specimens::simulate(calib::models::MaterialSet{}, setup);
//   const auto& s = res.curve.column("stress");   // MPa, res.curve.column("strain") fraction
#pragma once

#include "calib/fe/cable.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/rigid_wall.hpp"
#include "models/material_set.hpp"
#include "specimens/corded_rubber.hpp"
#include "specimens/quasi_static.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace calib::specimens {

enum class Test {
  tension_x,
  tension_y,
  compression_prism,
  compression_cylinder,
  drop_hammer,
  gas_gun
};
enum class CordPlacement { none, shared_node, embedded };
enum class Solver { explicit_dynamics, static_equilibrium };

const char* to_string(Test t);
const char* to_string(CordPlacement c);
// Parses "tension_x", ... (also "tension-x"); throws std::invalid_argument.
Test test_from_string(const std::string& s);
CordPlacement placement_from_string(const std::string& s);
inline bool is_impact(Test t) { return t == Test::drop_hammer || t == Test::gas_gun; }
inline bool is_tension(Test t) { return t == Test::tension_x || t == Test::tension_y; }

struct Setup {
  Test test = Test::tension_x;
  // Geometry (mm) and elements. For compression_cylinder: lx = ly = diameter; nx = cells along
  // each side of the O-grid's central square (4 nx around), ny = radial cells of the ring.
  double lx = 75.0, ly = 20.0, lz = 10.0;
  int nx = 33, ny = 9, nz = 6;
  // Cords.
  CordPlacement cords = CordPlacement::shared_node;
  int cord_layers = 4;
  int cord_k = 3;  // shared_node: cells along x per cell along y
  int cord_stride =
      3;  // shared_node: keep every stride-th diagonal line (spacing = stride cells / k)
  // Embedded cords only: the specimen's x axis is cut at this angle (deg, counter-clockwise)
  // from the tyre direction that MaterialSet::cord_angle_deg is measured from, so the cords lie
  // at cord_angle_deg - specimen_angle_deg in specimen axes. Tension at another in-plane angle
  // is the test that separates the cord angle from the cord area (calib/fit identifiability):
  // tension_x alone sees them only through E A f(angle). Shared-node cords refuse a non-zero
  // value (their angle is the mesh's).
  double specimen_angle_deg = 0.0;
  // Compression specimens are cut from the tyre, so every cord ends on a traction-free lateral
  // face: cord segments that end on a face, or whose midpoint lies within this length (mm, along
  // the cord) of one, carry no force (they keep their mass). A physical length, not a number of
  // segments, so that refined() and the embedded placement cut the same cord length as the
  // paper's shared-node mesh. paper(): one shared-node segment of the paper's prism,
  // hypot(3 dx, dy) = 7.79 mm, i.e. exactly the segments whose midpoint is within one segment of
  // a face, and about the shear-lag (ineffective) length of a 1.95 mm nylon cord in this rubber
  // (Cox: 2.3 / beta ~ 7 mm, specimen_build.cpp). 0: only the segments that end on a face.
  double cord_cut_length = 0.0;
  // Loading. Quasi-static tests: speed of each pulled end (tension, each end moves at +-speed)
  // or of the platen (compression), mm/ms = m/s, reached by a smooth ramp of ramp_time ms.
  // Impacts: speed = impactor initial velocity, impactor_mass in g.
  double speed = 0.5;
  double ramp_time = 0.0;          // ms; 0 -> one wave transit time (computed)
  double max_strain = 0.40;        // quasi-static: nominal strain at the end of the run
  double max_displacement = 14.0;  // impacts: stop at this impactor displacement (mm)
  double impactor_mass = 12.0e3;   // g
  // Quasi-static tests with Prony terms (models/prony.hpp): the laboratory's speed (mm/ms, same
  // meaning as `speed`) whose rates the viscous history sees; the run stays at `speed` (explicit
  // dynamics cannot run for the seconds a laboratory test takes) and the history's clock runs
  // speed / test_speed times faster (HexSet::set_prony). 0: the run's own speed. Impacts: unused.
  double test_speed = 0.0;
  double friction = 0.778;  // walls ([KM07] §5)
  Solver solver = Solver::explicit_dynamics;
  // Explicit controls.
  double tssfac = 0.9;
  // Stable-step estimate of the rubber (fe::StepEstimate, calib/fe/hex8.hpp). Default: the
  // global Lanczos estimate, the element bound scaled by the measured dt_crit / dt_element of
  // the whole mesh (Abaqus/Explicit's global estimator), >= the element bound, never above the
  // critical step: 1.3-1.8x fewer steps than the Flanagan-Belytschko element bound on these
  // meshes for the same curve (tests/specimens). element_bound is the conservative fallback.
  fe::StepEstimate step_estimate = fe::StepEstimate::global_lanczos;
  double mass_damping = 0.0;  // 1/ms (fe::ModelOptions::mass_damping); reaction then includes it
  int output_points = 81;     // curve points over the loading
  double cord_share_strain = 0.35;  // strain at which RunStats::cord_force_share is sampled

  // The paper's set-up: 0.5 m/s constant speed (§4), impacts as §5.
  static Setup paper(Test t);
  // Quasi-static at a higher speed with a smooth ramp (loading time >> wave transit); same
  // mesh as paper(). Impacts: same as paper().
  static Setup fast(Test t);
  // Every element size divided by `factor`; the cords stay the same (stride scaled with the
  // cells; same layers and area; cord_cut_length is a length and stays). Note for shared-node
  // cords: [KM07] §8 (Eq. 6) instead changes the cords with the mesh (more, thinner layers);
  // on the halved prism with uncut cord ends that inverts an element at 66 % strain (6.11 ms),
  // these same cords at 70 % (6.47 ms); with cord_cut_length these same cords run to 75 %.
  Setup refined(int factor) const;
};

// A measured curve: named columns with quantity and unit (calib/io/csv.hpp conventions).
struct Column {
  std::string name, quantity, unit;
  std::vector<double> values;
};
struct Curve {
  std::vector<Column> columns;
  const Column& column(const std::string& name) const;  // throws std::out_of_range
  std::size_t size() const { return columns.empty() ? 0 : columns.front().values.size(); }
  // Linear interpolation of column y at x-column value x (clamped at the ends).
  double interpolate(const std::string& x, const std::string& y, double at) const;
};

struct RunStats {
  Solver solver = Solver::explicit_dynamics;
  long steps = 0;  // explicit: time steps; static: converged load steps
  // Static path only (calib/fe/static): KINSOL Newton iterations, load steps cut and retried,
  // FD tangent assemblies.
  long newton_iterations = 0, step_cuts = 0, tangent_assemblies = 0;
  double wall_seconds = 0.0;                 // run only
  double build_seconds = 0.0;                // mesh + model
  double t_end = 0.0;                        // ms
  double dt_first = 0.0, dt_smallest = 0.0;  // ms
  double energy_error = 0.0;                 // |balance error| / largest energy (fe::EnergyReport)
  // Quasi-static check, max over the loading after 10 % of max strain: the kinetic energy of
  // the velocity minus the affine field of the prescribed motion (the ends of a tension
  // specimen move at +-v, so 1/2 M v^2 / 3 is there even in a perfectly quasi-static pull and
  // is no inertia effect), over the internal energy. Raw KE / IE alongside.
  double kinetic_internal_max = 0.0;
  double kinetic_internal_raw_max = 0.0;
  double cord_force_share =
      0.0;                      // cord part of the mid-section force at cord_share_strain (tension)
  double cord_force_max = 0.0;  // N, largest single-cable force over the run
  double volume_fraction = 0.0;  // r = V_fibres / V_rubber of the cords built
  double reduced_density = 0.0;  // g/mm^3, rho0 / (1 + r)
  double cord_angle_deg = 0.0;   // of the cords built (0 without cords)
  std::size_t hexes = 0, cables = 0, nodes = 0;
  double cord_length = 0.0;    // mm, sum of L0
  double rubber_volume = 0.0;  // mm^3
  double area0 = 0.0;          // mm^2, the nominal-stress area
  double gauge_length = 0.0;   // mm
  // Quasi-static tests: whether the curve is a quasi-static one, and from which strain not.
  QuasiStaticVerdict verdict;
};

struct Result {
  Curve curve;
  RunStats stats;
};

// The model of one test, for simulate(), for the static solver (fe/static: solve equilibrium
// along the prescribed motion of `model`), for the CalculiX cross-check (mesh) and for VTU.
// Observers (non-owning) point into `model`, whose sets live on the heap: moving Built is fine.
struct Built : CordedRubber {
  Built(fe::Model m, const Setup& s) : model(std::move(m)), setup(s) {}
  fe::Model model;
  Setup setup;
  fe::RigidWall* top_wall = nullptr;     // compression: platen / impactor; tension: nullptr
  fe::RigidWall* bottom_wall = nullptr;  // compression: fixed support
  fe::NodeSet load_nodes;     // tension: +end face (reaction measured here); compression: top face
  fe::NodeSet support_nodes;  // tension: -end face; compression: bottom face
  int load_dof = 0;           // 0 = x, 1 = y, 2 = z
  double gauge_length = 0.0, area0 = 0.0;  // mm, mm^2
  double t_end = 0.0;                      // ms (quasi-static: time to reach max_strain)
  double ramp_time = 0.0;                  // ms actually used
  double transit_time = 0.0;               // ms, length / bar-wave speed
  std::vector<fe::Index> cord_nodes;       // embedded placement: the dependent nodes
  // Loading displacement (mm, >= 0) of the prescribed motion at model time t (ms), each end.
  double prescribed_displacement(double t) const;
};

Built build(const models::MaterialSet& material, const Setup& setup);

// 8 node ids per hex, in order: the flat connectivity of fe::EmbeddedCords and the VTU writer.
std::vector<fe::Index> flat_connectivity(const fe::HexConnectivity& hexes);

struct SimulateOptions {
  std::optional<std::filesystem::path> vtu_dir;  // write a PVD series of the run here
  int vtu_frames = 21;
  // Fraction of the run done (model time / end time; an impact may stop before 1), called every
  // explicit step for a progress display (calib/cli/progress.hpp); empty = not called.
  std::function<void(double fraction)> progress;
  // OpenMP threads for this one run's element loops (explicit path). 0 = the fe defaults: a
  // specimen-sized hex set (< HexSet::kMinParallelBatches batches) runs serially, which is what
  // a fit wants (it runs several simulations side by side, one thread each). n >= 1: the hex set
  // runs its batches on n threads however small it is — one curve on an idle multi-core machine
  // (measured in tests/bench/bench_specimens.cpp). Results do not depend on it (the batches'
  // forces are gathered in a fixed order; tested bit-identical).
  int threads = 0;
};

// Runs the test; throws fe::SimulationFailure when the run fails its checks, and
// std::invalid_argument for a Setup that makes no sense. Setup::solver = static_equilibrium
// solves the same model's equilibrium path (calib/fe/static; quasi-static tests only, walls
// in stick contact), same curve columns and definitions, at the same strains.
Result simulate(const models::MaterialSet& material, const Setup& setup,
                const SimulateOptions& options = {});

}  // namespace calib::specimens
