// CalculiX (ccx 2.20) cross-check: a deck writer from a solver-neutral description of a small
// rubber model (calculix.cpp), a runner for `ccx -i job` in a private temporary directory and
// a parser of the reaction totals ccx prints into job.dat (calculix_run.cpp). CalculiX is the
// free independent peer against which every calib element is verified.
//
// What is written (CalculiX 2.20 User's Manual, keyword sections cited by name):
//   *NODE, *ELEMENT TYPE=C3D8|C3D8I|C3D8R  node order as calib/fe/mesh.hpp (LS-DYNA order):
//       ccx's 8-node brick ("Eight-node brick element", figure "8-node brick element") numbers
//       nodes 1-4 counter-clockwise on the bottom face and 5-8 above them, the same order; a
//       flipped order gives a negative Jacobian and ccx stops, which the single-element test
//       would show. Ids are 1-based: calib node i is ccx node i+1, element e is e+1.
//   C3D8H does not exist in ccx 2.20 ("C3D8H is an unknown element type"; manual section
//       "Hyperelastic and hyperfoam materials": "CalculiX does not provide [hybrid] elements").
//       C3D8 is fully integrated and, by the manual ("Eight-node brick element"), "will behave
//       badly for isochoric material behavior" (volumetric locking at nu = 0.495); C3D8I
//       (incompatible modes, "volumetric locking is much reduced") is the default here, C3D8R
//       (one point + hourglass control) is available.
//   *MATERIAL, *DENSITY, *HYPERELASTIC, MOONEY-RIVLIN with C10, C01, D1: U = C10 (I1b-3) +
//       C01 (I2b-3) + (J-1)^2/D1 ("*HYPERELASTIC"), i.e. models::MooneyRivlinSplit exactly
//       (docs/theory.md 1.5, 8.1), D1 = 3(1-2nu)/(mu0(1+nu)).
//   *SOLID SECTION; *STEP, NLGEOM, INC=; *STATIC with initial/period/min/max increment;
//   *BOUNDARY: fixed DOF ranges and prescribed displacements; in a *STATIC step without
//       *AMPLITUDE a prescribed value is ramped linearly over the step time ("*STEP",
//       AMPLITUDE=RAMP default), so u(t) = value * t / period (checked by the tests via U);
//   Frictional contact with flat rigid platens (the walls of the compression specimens):
//     *SURFACE, TYPE=ELEMENT: "element, Sk" lines; the faces of the 8-node brick are numbered as
//       in the manual's figure "8-node brick element" / *SURFACE: S1 = 1-2-3-4, S2 = 5-8-7-6,
//       S3 = 1-5-6-2, S4 = 2-6-7-3, S5 = 3-7-8-4, S6 = 4-8-5-1. The slave surface is every
//       exterior face of the hexes (faces owned by one hex only), so that a bulging side face
//       that folds onto a platen is caught too, like calib's all-nodes wall slaves.
//     a platen is one layer of C3D8 elements (linear *ELASTIC, steel) whose every node has
//       all three DOFs prescribed (*BOUNDARY): the same rigid translation for every node, i.e.
//       a rigid body without *RIGID BODY's MPCs; its RF total is the platen force.
//     *SURFACE INTERACTION, *SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR (penalty: pressure =
//       K x overclosure; for node-to-surface contact the data line is K, sigma_inf (tension at
//       large clearances, must be > 0), c0 (clearance factor, default 1e-3)), *FRICTION with
//       mu and the stick slope lambda (shear stress per unit elastic slip, force/volume);
//     *CONTACT PAIR, INTERACTION=..., TYPE=NODE TO SURFACE (slave nodes against master faces,
//       the analogue of calib's node-on-wall constraint) or SURFACE TO SURFACE; data line
//       "slave, master".
//   *NODE PRINT, NSET=..., TOTALS=ONLY: RF summed over the set per converged increment
//       ("total force (fx,fy,fz) for set NAME and time T" in job.dat); and *NODE PRINT, U for
//       probe sets ("displacements (vx,vy,vz) for set NAME and time T").
//   RF and *EQUATION: ccx's RF of a node is the force of the elements on it ("external forces",
//       manual section "Forces obtained by selecting RF"); the force a tie passes to its hosts
//       through *EQUATION is not in their RF (ccx's resultsforc: the MPC force is moved to the
//       hosts for the solve and taken off again for output) but stays on the dependent node's
//       own RF; in ccx 2.20 a host node without elements reads 0 as well.
//       A two-hex check (calculix_embedded_test.cpp) reads exactly the cord's force E CA eps on the
//       tied end node and none of it on the face nodes it is tied to. So when a tie has hosts
//       in a reaction set, the deck also prints the tied nodes' own RF (set TIED_RF) and
//       set_forces() adds sum_b (sum of b's weights on the set's nodes) RF_b: the force the
//       grip of a specimen with embedded cords really carries. Without it the RF total of a
//       grip is the rubber's part alone (two-hex check: 39.2 of 228.9 N), and the embedded
//       tension_x deck read about 30 % of the cords' share of calib's stress.
//
// Example:
//   namespace ccx = calib::specimens::calculix;
//   ccx::Deck deck;
//   deck.coordinates = ccx::coordinates_of(nodes);          // reference coordinates
//   deck.hexes = blk.hexes;
//   deck.law = calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
//   deck.density = 1.02e-3;
//   deck.node_sets = {{"FIX", blk.face(Face::ymin)}, {"PULL", blk.face(Face::ymax)}};
//   deck.fixed = {{"FIX", 1, 3}};
//   deck.prescribed = {{"PULL", 2, 82.5}, {"PULL", 1, 0.0}, {"PULL", 3, 0.0}};
//   deck.reaction_output = {"PULL"};
//   if (auto exe = ccx::find_ccx()) {
//     ccx::RunResult r = ccx::run(deck, {.ccx = *exe, .threads = 2});
//     for (const auto& s : r.reactions.at("PULL")) ... s.time, s.value[1] ...
//   }
#pragma once

#include "calib/fe/mesh.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/yeoh.hpp"

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace calib::specimens::calculix {

enum class Element { C3D8, C3D8I, C3D8R };

// ccx reads a real data field from its first 20 characters (Fortran '(f20.0)', e.g. nodes.f,
// equations.f, springs.f of ccx 2.20): every number deck_text() writes fits in it (13
// significant digits, round-off zeros written as 0; num() in calculix.cpp, io::inp_number).
inline constexpr std::size_t field_width = 20;
std::string_view to_string(Element e);

// A node set by name. Names are written upper-case-insensitively by ccx (it prints them upper
// case in job.dat), so use upper-case letters, digits and '_' only (checked).
struct NamedSet {
  std::string name;
  fe::NodeSet nodes;  // calib (0-based) node indices
};

// *BOUNDARY  NSET, first_dof, last_dof   (value 0: held fixed through the step)
struct FixedDofs {
  std::string nset;
  int first_dof = 1;  // 1 = x, 2 = y, 3 = z
  int last_dof = 3;
};

// *BOUNDARY  NSET, dof, dof, value: displacement reached at the end of the step, ramped
// linearly in step time (the *STATIC default amplitude).
struct PrescribedDisplacement {
  std::string nset;
  int dof = 1;
  double value = 0.0;  // mm
};

// *STEP, INC=max_increments and the *STATIC data line (manual "*STATIC": initial time
// increment, time period of the step, minimum and maximum time increment). Automatic
// incrementation: ccx cuts the increment on divergence and grows it after easy convergence.
struct Increments {
  double initial = 0.05;
  double period = 1.0;
  double minimum = 1e-6;
  double maximum = 0.05;  // also the output spacing: one RF total per converged increment
  int max_increments = 1000;
};

// Axial springs between node pairs (*ELEMENT, TYPE=SPRINGA; *SPRING, ELSET=..., NONLINEAR): the
// cords of calib/fe/cable.hpp as ccx can carry them. A SPRINGA force acts along the current
// line of its two nodes and is a function of the elongation L - L0 ("*SPRING": force-elongation
// pairs for NONLINEAR), so the linear tension-only cable F = K max(L - L0, 0), K = E CA / L0
// (docs/theory.md 3.1), is the table (-reach, 0), (0, 0), (reach, K reach): exactly linear
// in tension, exactly zero when slack, within +-reach of elongation. All springs of one group
// share one K (write one group per distinct K).
struct SpringGroup {
  std::string elset;                           // [A-Z][A-Z0-9_]* like the node sets
  std::vector<std::array<fe::Index, 2>> ends;  // calib (0-based) node pairs
  double stiffness = 0.0;                      // K, N/mm (> 0)
  bool tension_only = true;                    // false: linear in compression too
  double reach = 1.0e3;                        // mm of elongation the table covers
};

// A node that moves with an interpolation of others, u_node = sum_k w_k u_{n_k} in x, y and z
// (*EQUATION, one per DOF, the dependent node first: "*EQUATION" makes the first term's DOF
// the one eliminated). An embedded cord node in its host hex is such a node with the trilinear
// shape-function weights (calib/fe/embedded.hpp), which is exact for the 8-node hex.
struct LinearTie {
  fe::Index node = 0;
  std::vector<std::pair<fe::Index, double>> terms;  // (host node, weight), weights sum to 1
};

// A flat rigid platen normal to z (see the header comment): C3D8 elements covering
// [x0, x1] x [y0, y1] with `divisions` x `divisions` faces; the contact face lies in the plane
// z = `z` and faces the specimen: `facing` = +1 puts the platen below the plane (contact face
// up, S2), -1 above it (contact face down, S1). Every platen node is moved by `displacement`
// in z (ramped over the step) and held in x and y. Its nodes form the node set `name` (usable
// in reaction_output), its elements the set E_<name>, its master surface M_<name>.
struct Platen {
  std::string name;                               // [A-Z][A-Z0-9_]*, distinct from the other sets
  double z = 0.0;                                 // mm
  int facing = +1;                                // +1 or -1
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;  // mm, x0 < x1, y0 < y1
  int divisions = 12;                             // per side (>= 1)
  double thickness = 1.0;                         // mm (> 0)
  double displacement = 0.0;                      // mm along z at the end of the step
};

// Contact of every exterior hex face (slave) with every platen (master), one *CONTACT PAIR
// per platen, all sharing one interaction.
struct Contact {
  enum class Type { node_to_surface, surface_to_surface };
  Type type = Type::node_to_surface;
  double penalty = 1.0e5;      // K, N/mm^3: penetration = pressure / K
  double tension = 1.0e-2;     // sigma_inf, MPa (node-to-surface only, > 0)
  double friction = 0.0;       // mu (0: no *FRICTION card, frictionless)
  double stick_slope = 1.0e4;  // lambda, N/mm^3 (> 0 when mu > 0)
};

// A plane of mirror symmetry: the model is a half, quarter or eighth of a symmetric whole (e.g.
// the compression prism cut on its two vertical mid-planes). Every model node (hexes, springs,
// ties: not the platens) within `tolerance` of the plane x_axis = coordinate is held in that
// DOF, the *BOUNDARY the Abaqus/ccx symmetry conditions XSYMM / YSYMM / ZSYMM stand for, written
// as the node set SYM_<k> (k = 1, 2, ... in order). Hex faces lying in the plane are internal
// faces of the whole, so they are not exterior for contact (no slaves there).
struct SymmetryPlane {
  int axis = 1;             // the plane's normal: 1 = x, 2 = y, 3 = z
  double coordinate = 0.0;  // mm
  double tolerance = 1e-6;  // mm (> 0)
};

struct Deck {
  std::string heading = "calib CalculiX cross-check";
  std::vector<std::array<double, 3>> coordinates;  // node i (0-based), mm
  fe::HexConnectivity hexes;                       // LS-DYNA node order (== ccx C3D8 order)
  Element element = Element::C3D8I;
  models::MooneyRivlinSplit<double> law{0.5, 4.2, 2.1348e-3};  // C10, C01 MPa; D1 1/MPa
  // When set, the rubber is this Yeoh law (*HYPERELASTIC, YEOH) and `law` is not written.
  std::optional<models::Yeoh<double>> yeoh;
  double density = 1.02e-3;                                    // g/mm^3 (inert in *STATIC)
  std::vector<SpringGroup> springs;  // element ids follow the hexes, in group order
  std::vector<LinearTie> ties;
  std::vector<Platen> platens;     // node and element ids follow the hexes and springs
  std::optional<Contact> contact;  // needs at least one platen
  std::vector<NamedSet> node_sets;
  std::vector<FixedDofs> fixed;
  std::vector<PrescribedDisplacement> prescribed;
  std::vector<SymmetryPlane> symmetry;
  Increments increments;
  std::vector<std::string> reaction_output;      // sets whose summed RF is printed per increment
  std::vector<std::string> displacement_output;  // sets whose nodal U is printed per increment
};

// Exterior faces of a hex mesh: (element, ccx face number 1..6) for every face that belongs to
// one hex only, in element order then face order.
std::vector<std::pair<fe::Index, int>> exterior_faces(const fe::HexConnectivity& hexes);
// The same without the faces whose four nodes lie in one of the symmetry planes (the contact
// slave surface of a deck with `symmetry`).
std::vector<std::pair<fe::Index, int>> exterior_faces(
    const fe::HexConnectivity& hexes, const std::vector<std::array<double, 3>>& coordinates,
    const std::vector<SymmetryPlane>& symmetry);
// Nodes within the plane's tolerance, in index order.
fe::NodeSet nodes_on(const SymmetryPlane& plane,
                     const std::vector<std::array<double, 3>>& coordinates);

// Reference coordinates of every node of a calib model, in node order.
std::vector<std::array<double, 3>> coordinates_of(const fe::Nodes& nodes);

// Invalid deck descriptions (unknown set, empty set, bad DOF, node index out of range, bad
// name, non-positive constants): thrown before anything is written or run.
class DeckError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The deck text (validated; throws DeckError).
std::string deck_text(const Deck& deck);
// Writes deck_text() atomically (calib/io/atomic_file.hpp): a reader never sees half a deck.
void write_deck(const std::filesystem::path& file, const Deck& deck);

// --- results -----------------------------------------------------------------------------

struct VectorSample {
  double time = 0.0;              // step time of the converged increment
  std::array<double, 3> value{};  // RF total (N) or, for displacements, per-node U (mm)
};

struct DatResults {
  // "total force ... for set NAME": one sample per converged increment, in time order.
  std::map<std::string, std::vector<VectorSample>> reactions;
  // "forces (fx,fy,fz) for set NAME" (*NODE PRINT RF without TOTALS): [set][ccx node id] ->
  // samples.
  std::map<std::string, std::map<int, std::vector<VectorSample>>> forces;
  // "displacements ... for set NAME": [set][ccx node id] -> samples.
  std::map<std::string, std::map<int, std::vector<VectorSample>>> displacements;
};

// Parses ccx's job.dat (the *NODE PRINT blocks above; other blocks are skipped). Throws
// std::runtime_error on a malformed block.
DatResults parse_dat(std::string_view text);

struct RunOptions {
  std::filesystem::path ccx = "ccx";  // executable (a bare name is searched on PATH)
  int threads = 2;                    // OMP_NUM_THREADS for ccx (stiffness + solver threads)
  double timeout_seconds = 600.0;     // ccx is killed after this
  std::filesystem::path keep_dir{};   // if set: run here and keep every file (debugging)
  // Contact runs may stop early ("increment size smaller than minimum", "too many cutbacks"):
  // with accept_incomplete, a run that exits with an error but has written reaction totals
  // returns them with completed = false (final_time < period) instead of throwing.
  bool accept_incomplete = false;
};

// The force on each reaction_output set per increment: its RF total plus, for every tie with
// hosts in the set, (sum of the tie's weights on the set's nodes - 1 if the tied node is itself
// in the set) times the tied node's RF (set TIED_RF), i.e. what the set's nodes carry once the
// *EQUATION forces are put back (see the header comment). Without ties touching a set, its
// RF total unchanged. Throws RunError if a needed RF block is missing or its times differ.
std::map<std::string, std::vector<VectorSample>> set_forces(const Deck& deck,
                                                            const DatResults& dat);

struct RunResult {
  DatResults dat;                                           // job.dat as printed
  std::map<std::string, std::vector<VectorSample>> totals;  // set_forces(deck, dat)
  std::string log;                                          // ccx stdout + stderr
  double wall_seconds = 0.0;                                // ccx process wall time
  double final_time = 0.0;                                  // last converged step time
  bool completed = true;  // false: stopped early (accept_incomplete only)
  // totals of the set (the usual use): ccx's RF total with the ties' forces put back.
  const std::vector<VectorSample>& reactions(const std::string& set) const;
};

// Thrown when ccx cannot be started, times out, reports *ERROR, exits non-zero, or does not
// reach the end of the step; what() ends with the tail of the ccx log.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The ccx executable: $CALIB_CCX if set, else `ccx` on PATH; nullopt if not found/executable.
std::optional<std::filesystem::path> find_ccx();

// Writes the deck as job.inp into a fresh temporary directory (or options.keep_dir), runs
// `ccx -i job` there with OMP_NUM_THREADS = options.threads, parses job.dat, removes the
// directory (unless keep_dir). Throws DeckError or RunError.
RunResult run(const Deck& deck, const RunOptions& options = {});

}  // namespace calib::specimens::calculix
