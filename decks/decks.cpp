// See decks.hpp.
#include "decks/decks.hpp"

#include "calib/fe/embedded.hpp"
#include "calib/io/lsdyna_cards.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/rubber_law.hpp"
#include "models/yeoh.hpp"
#include "models/units.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace calib::specimens {
namespace {

namespace cx = calculix;

// Spring groups of one cable set: one SPRINGA *SPRING table per distinct K = E CA / L0'. The
// shared-node cords of a regular mesh have one or two segment lengths; embedded cords have a
// few (clipped end segments). K is grouped to a relative 1e-12, far below any physical effect.
std::vector<cx::SpringGroup> springs_of(const fe::CableSet& cords, const std::string& prefix) {
  const auto& law = cords.law();
  if (law.tabulated() || !(law.E > 0.0) || law.F0 != 0.0)
    throw cx::DeckError(
        "calculix specimen deck: only the linear tension-only cord (E > 0, no curve, no preload) "
        "is written");
  std::map<long long, cx::SpringGroup> by_k;
  for (std::size_t e = 0; e < cords.size(); ++e) {
    const double K = law.stiffness(cords.reference_length(e));
    const long long key = std::llround(std::log(K) * 1e12);
    auto& g = by_k[key];
    if (g.ends.empty()) g.stiffness = K;
    g.ends.push_back({cords.node1(e), cords.node2(e)});
  }
  std::vector<cx::SpringGroup> out;
  for (auto& [key, g] : by_k) {
    g.elset = prefix + std::to_string(out.size() + 1);
    out.push_back(std::move(g));
  }
  return out;
}

// Every embedded cord node tied to its host hex by *EQUATION with the trilinear weights.
void tie_embedded_cords(cx::Deck& d, const Built& b, const fe::Nodes& nodes) {
  const std::vector<fe::Index> conn = flat_connectivity(b.rubber->connectivity());
  const fe::EmbeddedCords tie(nodes, conn, b.cord_nodes);
  for (std::size_t k = 0; k < tie.size(); ++k) {
    cx::LinearTie t{tie.node(k), {}};
    const auto& hn = tie.host_nodes(k);
    const auto& w = tie.weights(k);
    double sum = 0.0;
    for (int i = 0; i < 8; ++i) sum += w[i];
    // The trilinear weights sum to 1 exactly in exact arithmetic; renormalise the rounding.
    for (int i = 0; i < 8; ++i)
      if (w[i] != 0.0) t.terms.emplace_back(hn[i], w[i] / sum);
    d.ties.push_back(std::move(t));
  }
}

// Frictionless (lubricated) platens: the contact faces are held in z only and slide freely in x
// and y. The in-plane rigid motion is removed at two support nodes: A, the one nearest the
// face's centroid, held in x and y, and B, the node farthest from A on A's line y = y_A, held
// in y. Any lateral expansion about A satisfies both, so the homogeneous state has no lateral
// reaction.
void frictionless_platens(cx::Deck& d, const Setup& setup, const Built& b, const fe::Nodes& nodes) {
  d.fixed = {{"SUPPORT", 3, 3}};
  d.prescribed = {{"LOAD", 3, -setup.max_strain * b.gauge_length}};
  double cx0 = 0.0, cy0 = 0.0;
  for (fe::Index n : b.support_nodes) cx0 += nodes.X[0][n], cy0 += nodes.X[1][n];
  cx0 /= double(b.support_nodes.size()), cy0 /= double(b.support_nodes.size());
  fe::Index a = b.support_nodes.front();
  for (fe::Index n : b.support_nodes)
    if (std::hypot(nodes.X[0][n] - cx0, nodes.X[1][n] - cy0) <
        std::hypot(nodes.X[0][a] - cx0, nodes.X[1][a] - cy0))
      a = n;
  std::optional<fe::Index> far;
  for (fe::Index n : b.support_nodes)
    if (n != a &&
        std::abs(nodes.X[1][n] - nodes.X[1][a]) < 1e-9 * (1.0 + std::abs(nodes.X[1][a])) &&
        (!far ||
         std::abs(nodes.X[0][n] - nodes.X[0][a]) > std::abs(nodes.X[0][*far] - nodes.X[0][a])))
      far = n;
  if (!far)
    throw cx::DeckError("calculix specimen deck: no second support node on the centre node's line");
  d.node_sets.push_back({"PIN_XY", {a}});
  d.node_sets.push_back({"PIN_Y", {*far}});
  d.fixed.push_back({"PIN_XY", 1, 2});
  d.fixed.push_back({"PIN_Y", 2, 2});
}

}  // namespace

cx::Deck calculix_specimen_deck(const models::MaterialSet& material, const Setup& setup,
                                const CalculixDeckOptions& o) {
  if (is_impact(setup.test))
    throw cx::DeckError(
        std::string("calculix specimen deck: ") + to_string(setup.test) +
        " is an impact (explicit dynamics); only the quasi-static tests are written for CalculiX, "
        "use the LS-DYNA deck");
  if (!(o.increment > 0.0 && o.increment <= 1.0))
    throw std::invalid_argument("calculix specimen deck: increment must lie in (0, 1]");
  const Built b = build(material, setup);
  const fe::Nodes& nodes = b.model.nodes();

  cx::Deck d;
  const bool yeoh = material.form == models::rubber_form_of<models::Yeoh<double>>();
  d.heading =
      yeoh ? fmt::format("calib {} specimen, Yeoh C10 {} C20 {} C30 {} nu {} MPa, cords {}",
                         to_string(setup.test), material.A1, material.C20, material.C30,
                         material.nu, to_string(setup.cords))
           : fmt::format("calib {} specimen, A1 {} A2 {} nu {} MPa, cords {}",
                         to_string(setup.test), material.A1, material.A2, material.nu,
                         to_string(setup.cords));
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = b.rubber->connectivity();
  d.element = o.element;
  // ccx has no MAT_027 volumetric term: both Mooney-Rivlin forms are written in the split form
  // with D1 from nu (docs/theory.md 8.1); a Yeoh material is written as Yeoh.
  if (yeoh)
    d.yeoh = models::Yeoh<double>::from_material(material);
  else
    d.law = models::MooneyRivlinSplit<double>::from_nu(material.A1, material.A2, material.nu);
  d.density = b.reduced_density;
  if (b.cords) d.springs = springs_of(*b.cords, "CORD");
  if (setup.cords == CordPlacement::embedded && b.cords) tie_embedded_cords(d, b, nodes);
  d.node_sets = {{"LOAD", b.load_nodes}, {"SUPPORT", b.support_nodes}};
  const int dof = b.load_dof + 1;
  if (is_tension(setup.test)) {
    // Both grips move +-U/2 along the load with the other two DOFs held ([KM07] §4).
    const double half = 0.5 * setup.max_strain * b.gauge_length;
    for (const char* set : {"LOAD", "SUPPORT"})
      for (int other = 1; other <= 3; ++other)
        if (other != dof) d.fixed.push_back({set, other, other});
    d.prescribed = {{"LOAD", dof, half}, {"SUPPORT", dof, -half}};
  } else if (setup.friction == 0.0) {
    frictionless_platens(d, setup, b, nodes);
  } else {
    // Bonded platens: the support face held, the loaded face moved down by max_strain * H.
    d.fixed = {{"SUPPORT", 1, 3}, {"LOAD", 1, 2}};
    d.prescribed = {{"LOAD", 3, -setup.max_strain * b.gauge_length}};
  }
  d.reaction_output = {"LOAD", "SUPPORT"};
  d.increments = {o.increment, 1.0, o.minimum_increment, o.increment, o.max_increments};
  return d;
}

Curve curve_from_calculix(const cx::RunResult& run, const models::MaterialSet& material,
                          const Setup& setup) {
  const Built b = build(material, setup);
  const int d = b.load_dof;
  // Tension pulls the LOAD face along +load (RF > 0); compression pushes it down (RF_z < 0).
  const double sign = is_tension(setup.test) ? 1.0 : -1.0;
  std::vector<double> strain{0.0}, stress{0.0}, force{0.0};
  for (const auto& s : run.reactions("LOAD")) {
    strain.push_back(setup.max_strain * s.time);  // step period 1 (calculix_specimen_deck)
    force.push_back(sign * s.value[d]);
    stress.push_back(force.back() / b.area0);
  }
  Curve c;
  c.columns = {{"strain", "strain", "-", strain},
               {"stress", "stress", "MPa", stress},
               {"force", "force", "N", force}};
  return c;
}

// ---------------------------------------------------------------------------------------------
// LS-DYNA

namespace {

using io::FixedCard;

// A keyword deck being written: keyword lines, wrapped '$' comments, field-name lines and
// cards (calib/io/fixed_format.hpp).
class Keyword {
 public:
  void kw(const std::string& name) { out_ += "*" + name + "\n"; }
  // LS-DYNA reads 80 columns of a card: long comments are wrapped at word boundaries.
  void comment(const std::string& c) {
    std::string rest = c;
    while (rest.size() > 78) {
      auto cut = rest.rfind(' ', 78);
      if (cut == std::string::npos || cut == 0) cut = 78;
      out_ += "$ " + rest.substr(0, cut) + "\n";
      rest = rest.substr(cut + (rest[cut] == ' ' ? 1 : 0));
      rest.insert(0, "  ");
    }
    out_ += "$ " + rest + "\n";
  }
  // A field-name line laid out like its card ("$" in column 1, LS-DYNA's comment mark).
  void fields(std::string header) {
    if (!header.empty()) header[0] = '$';
    out_ += header + "\n";
  }
  void card(const io::FixedCard& c) { out_ += c.str() + "\n"; }
  void raw(const std::string& s) { out_ += s; }
  std::string& text() { return out_; }

 private:
  std::string out_;
};

struct Box {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
};

Box bounds(const fe::Nodes& n) {
  Box b;
  for (std::size_t i = 0; i < n.size(); ++i)
    for (int c = 0; c < 3; ++c)
      b.lo[c] = std::min(b.lo[c], n.X[c][i]), b.hi[c] = std::max(b.hi[c], n.X[c][i]);
  return b;
}

void node_set(Keyword& k, int sid, const fe::NodeSet& nodes, const std::string& title) {
  k.comment(title);
  k.kw("SET_NODE_LIST");
  k.fields("       SID       DA1       DA2       DA3       DA4");
  k.card(FixedCard().i(sid));
  for (std::size_t j = 0; j < nodes.size(); j += 8) {
    FixedCard c;
    for (std::size_t m = j; m < std::min(nodes.size(), j + 8); ++m) c.i(nodes[m] + 1);
    k.card(c);
  }
}

// Displacement history of the loaded face (or platen) as *DEFINE_CURVE points: dense over the
// smooth ramp, then the constant-speed part is linear (two points suffice).
void motion_curve(Keyword& k, int lcid, const Built& b) {
  k.comment(
      "loaded-face displacement (mm) vs time (ms): the specimen's smooth ramp, then constant "
      "speed");
  k.kw("DEFINE_CURVE");
  k.fields("      LCID      SIDR       SFA       SFO      OFFA      OFFO    DATTYP");
  k.card(FixedCard().i(lcid).i(0).r(1.0).r(1.0).r(0.0).r(0.0).i(0));
  const double tr = std::min(b.ramp_time, b.t_end);
  const int n_ramp = tr > 0.0 ? 40 : 0;
  if (n_ramp == 0) k.card(FixedCard().r(0.0, 20).r(b.prescribed_displacement(0.0), 20));
  for (int i = 0; n_ramp > 0 && i <= n_ramp; ++i) {
    const double t = tr * i / n_ramp;
    k.card(FixedCard().r(t, 20).r(b.prescribed_displacement(t), 20));
  }
  if (b.t_end > tr) k.card(FixedCard().r(b.t_end, 20).r(b.prescribed_displacement(b.t_end), 20));
  // Beyond the last point LS-DYNA extrapolates the last segment: the constant speed goes on.
}

// The material cards of calib/io for a model whose rubber and cords both have the reduced
// density `rho` (docs/theory.md 3.5), without their *END: the model follows.
std::string material_cards(io::CardSet cs, double rho, const fe::CableSet* cords,
                           double cord_length) {
  cs.rubber_density = cs.cord_density = rho;
  cs.cords = cords != nullptr && cords->size() > 0;
  if (cs.cords) cs.cord_element_length = cord_length / double(cords->size());
  std::string cards = io::lsdyna_keyword(cs);
  const auto end = cards.rfind("*END");
  if (end == std::string::npos) throw std::logic_error("lsdyna_keyword wrote no *END");
  cards.erase(end);
  return cards;
}

// *NODE (calib node i -> id i + 1) and the rubber's *ELEMENT_SOLID (ids 1.., LS-DYNA corner
// order = calib's), then the cords' *ELEMENT_BEAM if any; returns the next free element id.
long nodes_solids_cables(Keyword& k, const fe::Nodes& nodes, const fe::HexConnectivity& hexes,
                         int pid_rubber, const fe::CableSet* cords, int pid_cord) {
  k.kw("NODE");
  k.fields("   NID               X               Y               Z      TC      RC");
  for (std::size_t i = 0; i < nodes.size(); ++i)
    k.card(FixedCard()
               .i(long(i) + 1, 8)
               .r(nodes.X[0][i], 16)
               .r(nodes.X[1][i], 16)
               .r(nodes.X[2][i], 16));
  k.kw("ELEMENT_SOLID");
  k.fields("   EID     PID      N1      N2      N3      N4      N5      N6      N7      N8");
  for (std::size_t e = 0; e < hexes.size(); ++e) {
    FixedCard c;
    c.i(long(e) + 1, 8).i(pid_rubber, 8);
    for (fe::Index n : hexes[e]) c.i(n + 1, 8);
    k.card(c);
  }
  long next_eid = long(hexes.size()) + 1;
  if (cords != nullptr && cords->size() > 0) {
    k.kw("ELEMENT_BEAM");
    k.fields("   EID     PID      N1      N2");
    for (std::size_t e = 0; e < cords->size(); ++e)
      k.card(FixedCard()
                 .i(next_eid++, 8)
                 .i(pid_cord, 8)
                 .i(cords->node1(e) + 1, 8)
                 .i(cords->node2(e) + 1, 8));
  }
  return next_eid;
}

// Ids of the specimen decks' parts, sections, materials and curves.
struct SpecimenIds {
  int pid_rubber = 1, pid_cord = 2, pid_top = 3, pid_bottom = 4;
  int secid_solid = 1, secid_shell = 10, mid_top = 10, mid_bottom = 11;
  int lcid_motion = 1;
};

// *TITLE and the comments on what the deck is and measures.
void specimen_title(Keyword& k, const Setup& setup, const Built& b, const SpecimenIds& id) {
  const bool tension = is_tension(setup.test);
  k.kw("TITLE");
  k.raw(
      fmt::format("calib {} specimen ({} cords)\n", to_string(setup.test), to_string(setup.cords)));
  k.comment(fmt::format(
      "same mesh, cords, loading and measurement as calib simulate {} (specimens/specimen.hpp)",
      to_string(setup.test)));
  k.comment(fmt::format(
      "reduced density rho0/(1+r), r = {:.6f} ([KM07] section 3); cord angle {:.3f} deg",
      b.volume_fraction, b.cord_angle_deg));
  if (tension)
    k.comment(
        fmt::format("measured: nominal stress = load-face force (NODFOR group 1) / {:.6g} mm^2, "
                    "strain = 2 u / {:.6g} mm",
                    b.area0, b.gauge_length));
  else
    k.comment(
        fmt::format("measured: platen force (RCFORC, contact with part {}) / {:.6g} mm^2 vs platen "
                    "travel / {:.6g} mm",
                    id.pid_top, b.area0, b.gauge_length));
  if (!tension && b.cords)
    k.comment(
        "the traction-free cut cord ends of the compression specimen (no force in calib) are not "
        "written");
}

// Termination, time step, energies and the output databases of a specimen deck.
void specimen_controls(Keyword& k, const Setup& setup, double t_end) {
  const double dt_out = t_end / std::max(1, setup.output_points - 1);
  k.kw("CONTROL_TERMINATION");
  k.fields("    ENDTIM    ENDCYC     DTMIN    ENDENG    ENDMAS");
  k.card(FixedCard().r(t_end));
  k.kw("CONTROL_TIMESTEP");
  k.fields("    DTINIT    TSSFAC      ISDO    TSLIMT     DT2MS      LCTM     ERODE     MS1ST");
  k.card(FixedCard().r(0.0).r(setup.tssfac));
  k.kw("CONTROL_ENERGY");
  k.fields("      HGEN      RWEN    SLNTEN     RYLEN");
  k.card(FixedCard().i(2).i(2).i(2).i(2));
  for (const char* db : {"DATABASE_GLSTAT", "DATABASE_MATSUM"}) {
    k.kw(db);
    k.card(FixedCard().r(dt_out));
  }
  k.kw(is_tension(setup.test) ? "DATABASE_NODFOR" : "DATABASE_RCFORC");
  k.card(FixedCard().r(dt_out));
  k.kw("DATABASE_BINARY_D3PLOT");
  k.card(FixedCard().r(t_end / 20.0));
}

// *PART and *SECTION_SOLID of the rubber, *PART of the cords if any.
void specimen_parts(Keyword& k, const io::CardIds& cards, const Built& b, const SpecimenIds& id) {
  k.kw("PART");
  k.raw("rubber (Mooney-Rivlin)\n");
  k.fields("       PID     SECID       MID");
  k.card(FixedCard().i(id.pid_rubber).i(id.secid_solid).i(cards.rubber_mid));
  k.kw("SECTION_SOLID");
  k.fields("     SECID    ELFORM       AET");
  k.card(FixedCard().i(id.secid_solid).i(2));
  if (b.cords && b.cords->size() > 0) {
    k.kw("PART");
    k.raw("cords (tension-only cable)\n");
    k.fields("       PID     SECID       MID");
    k.card(FixedCard().i(id.pid_cord).i(cards.cord_secid).i(cards.cord_mid));
  }
}

// Tension: both grip faces moved +-u(t) along the load, the other DOFs held, the load face's
// force written (*DATABASE_NODAL_FORCE_GROUP).
void tension_grips(Keyword& k, const Built& b, const SpecimenIds& id) {
  node_set(k, 1, b.load_nodes, "load face (+ end): moved +u(t), force measured here");
  node_set(k, 2, b.support_nodes, "support face (- end): moved -u(t)");
  motion_curve(k, id.lcid_motion, b);
  const int dof = b.load_dof + 1;
  k.kw("BOUNDARY_PRESCRIBED_MOTION_SET");
  k.fields("      NSID       DOF       VAD      LCID        SF");
  k.card(FixedCard().i(1).i(dof).i(2).i(id.lcid_motion).r(1.0));
  k.card(FixedCard().i(2).i(dof).i(2).i(id.lcid_motion).r(-1.0));
  k.kw("BOUNDARY_SPC_SET");
  k.fields("      NSID       CID      DOFX      DOFY      DOFZ     DOFRX     DOFRY     DOFRZ");
  for (int sid : {1, 2}) {
    FixedCard c;
    c.i(sid).i(0);
    for (int q = 1; q <= 3; ++q) c.i(q == dof ? 0 : 1);
    k.card(c);
  }
  k.kw("DATABASE_NODAL_FORCE_GROUP");
  k.fields("      NSID       CID");
  k.card(FixedCard().i(1).i(0));
}

// The two rigid platens as one shell each, twice the specimen's width. Automatic contact
// offsets a shell's contact surface by half its thickness, so the mid-surfaces sit t/2 outside
// the specimen faces (zero initial gap). Returns the platens' area (mm^2).
double platen_shells(Keyword& k, const fe::Nodes& nodes, long next_eid, double t,
                     const SpecimenIds& id) {
  const Box box = bounds(nodes);
  const double cx0 = 0.5 * (box.lo[0] + box.hi[0]), cy0 = 0.5 * (box.lo[1] + box.hi[1]);
  const double half =
      std::max(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1]);  // platens twice the specimen
  const double area = 4.0 * half * half;
  const long n0 = long(nodes.size());
  const double z_top = box.hi[2] + 0.5 * t, z_bottom = box.lo[2] - 0.5 * t;
  k.kw("NODE");
  k.fields("   NID               X               Y               Z");
  for (int p = 0; p < 2; ++p) {
    const double z = p == 0 ? z_top : z_bottom;
    const double xs[4] = {cx0 - half, cx0 + half, cx0 + half, cx0 - half};
    const double ys[4] = {cy0 - half, cy0 - half, cy0 + half, cy0 + half};
    for (int q = 0; q < 4; ++q)
      k.card(FixedCard().i(n0 + 4 * p + q + 1, 8).r(xs[q], 16).r(ys[q], 16).r(z, 16));
  }
  k.kw("ELEMENT_SHELL");
  k.fields("   EID     PID      N1      N2      N3      N4");
  k.card(FixedCard()
             .i(next_eid, 8)
             .i(id.pid_top, 8)
             .i(n0 + 1, 8)
             .i(n0 + 2, 8)
             .i(n0 + 3, 8)
             .i(n0 + 4, 8));
  k.card(FixedCard()
             .i(next_eid + 1, 8)
             .i(id.pid_bottom, 8)
             .i(n0 + 5, 8)
             .i(n0 + 6, 8)
             .i(n0 + 7, 8)
             .i(n0 + 8, 8));
  k.kw("SECTION_SHELL");
  k.fields("     SECID    ELFORM      SHRF       NIP");
  k.card(FixedCard().i(id.secid_shell).i(2).r(1.0).i(2));
  k.fields("        T1        T2        T3        T4");
  k.card(FixedCard().r(t).r(t).r(t).r(t));
  return area;
}

// *MAT_RIGID and *PART of both platens. RO sets the platen mass (impactor: its mass over the
// shell volume); E, PR only size the contact stiffness (steel). CMO = 1: CON1 global
// translations, CON2 rotations held (4 = x and y, 7 = all).
void platen_materials(Keyword& k, const Setup& setup, double area, double t,
                      const SpecimenIds& id) {
  const bool impact = is_impact(setup.test);
  const double steel_e = 210.0e3, steel_rho = 7.85e-3;
  for (int p = 0; p < 2; ++p) {
    const bool top = p == 0;
    const double ro = top && impact ? setup.impactor_mass / (area * t) : steel_rho;
    k.kw("MAT_RIGID");
    k.comment(top ? (impact ? fmt::format("impactor platen: {} g", setup.impactor_mass)
                            : std::string("loading platen"))
                  : std::string("support platen (fixed)"));
    k.fields("       MID        RO         E        PR         N    COUPLE         M     ALIAS");
    k.card(FixedCard().i(top ? id.mid_top : id.mid_bottom).r(ro).r(steel_e).r(0.3));
    k.fields("       CMO      CON1      CON2");
    k.card(FixedCard().r(1.0).r(top ? 4.0 : 7.0).r(7.0));
    k.fields("    LCO/A1        A2        A3        V1        V2        V3");
    k.card(FixedCard());
    k.kw("PART");
    k.raw(top ? "top platen (rigid)\n" : "bottom platen (rigid)\n");
    k.fields("       PID     SECID       MID");
    k.card(FixedCard()
               .i(top ? id.pid_top : id.pid_bottom)
               .i(id.secid_shell)
               .i(top ? id.mid_top : id.mid_bottom));
  }
}

// The rubber nodes (part 1) against both platens with Coulomb friction ([KM07] section 5); the
// top platen given the impactor's speed or driven by the motion curve.
void platen_contact_and_drive(Keyword& k, const Setup& setup, const Built& b,
                              const SpecimenIds& id) {
  k.kw("SET_PART_LIST");
  k.fields("       SID");
  k.card(FixedCard().i(1));
  k.card(FixedCard().i(id.pid_top).i(id.pid_bottom));
  k.kw("CONTACT_AUTOMATIC_NODES_TO_SURFACE");
  k.fields("      SSID      MSID     SSTYP     MSTYP");
  k.card(FixedCard().i(id.pid_rubber).i(1).i(3).i(2));
  k.fields("        FS        FD        DC        VC");
  k.card(FixedCard().r(setup.friction).r(setup.friction));
  k.fields("       SFS       SFM       SST       MST");
  k.card(FixedCard());
  if (is_impact(setup.test)) {
    k.kw("INITIAL_VELOCITY_GENERATION");
    k.fields("        ID      STYP     OMEGA        VX        VY        VZ");
    k.card(FixedCard().i(id.pid_top).i(2).r(0.0).r(0.0).r(0.0).r(-setup.speed));
    k.fields("        XC        YC        ZC        NX        NY        NZ     PHASE    IRIGID");
    k.card(FixedCard().r(0.0).r(0.0).r(0.0).r(0.0).r(0.0).r(0.0).i(0).i(0));
  } else {
    motion_curve(k, id.lcid_motion, b);
    k.kw("BOUNDARY_PRESCRIBED_MOTION_RIGID");
    k.fields("       PID       DOF       VAD      LCID        SF");
    k.card(FixedCard().i(id.pid_top).i(3).i(2).i(id.lcid_motion).r(-1.0));
  }
}

// ---------------------------------------------------------------------------------------------
// The plate impact deck's pieces.

// Ids of the plate impact deck's parts, sections, hourglass card and node sets.
struct PlateImpactIds {
  int pid_rubber = 1, pid_cord = 2, pid_plate = 3;
  int secid_solid = 1, secid_shell = 3, hgid_plate = 1;
  int nsid_ribbon = 1, nsid_slaves = 2, nsid_clamped = 3;
};

// *TITLE and the comments on what the deck is, what to compare and what differs.
void plate_impact_title(Keyword& k, const PlateImpactSetup& setup, const PlateImpactModel& b,
                        const std::array<double, 3>& v) {
  const fe::ShellOptions& so = b.plate->options();
  const fe::ContactOptions& co = b.contact->options();
  k.kw("TITLE");
  const std::string title = "calib " + setup.title;
  k.raw(title.substr(0, 80) + "\n");  // *TITLE is one 80-column line
  if (title.size() > 80) k.comment(title);
  k.comment(
      "the model of calib validate (validation/plate_impact_model.hpp, build_plate_impact()): same nodes, "
      "elements, cords, "
      "contact, clamping and initial velocity");
  k.comment(fmt::format(
      "ribbon {} g: {} hexes, {} cables ({} layers at {:.3f} deg), reduced density rho0/(1+r), r = "
      "{:.6f}; "
      "plate {} x {} x {} mm, {} Belytschko-Tsay shells, {} points through the thickness",
      setup.ribbon_mass, b.hexes.size(), b.cords ? b.cords->size() : 0u, setup.cord_layers,
      b.cord_angle_deg, b.volume_fraction, setup.plate_span, setup.plate_span_along_y(),
      setup.plate_thickness, b.quads.size(), setup.plate_nip));
  k.comment(
      fmt::format("impact: {} m/s at {} deg to the plate (velocity ({:.6g}, {:.6g}, {:.6g}) "
                  "mm/ms), friction {}",
                  setup.velocity, setup.angle_deg, v[0], v[1], v[2], co.fs));
  k.comment(
      "compare with calib validate's result.json: GLSTAT sliding energy (friction included, SLNTEN "
      "= 2) = "
      "energy_J sliding; MATSUM parts 1+2 = projectile, part 3 = plate; ELOUT of the four "
      "*DATABASE_HISTORY_SHELL "
      "elements SG1..SG4 (lower surface = distal, x / y strain) = peak_strain; RCFORC/SLEOUT = "
      "contact");
  k.comment(
      fmt::format("not the same in LS-DYNA, by construction: calib's shell hourglass control is "
                  "the [BLT84] stiffness form "
                  "(r = {0}), written as its nearest card *HOURGLASS IHQ 4, QM {0}; calib adds its "
                  "contact springs to the "
                  "stable step (LS-DYNA does not) and releases a slave deeper than the plate "
                  "thickness; calib's shells "
                  "have their own drilling stabilisation and rotary-inertia scaling "
                  "(calib/fe/shell.hpp), LS-DYNA its "
                  "defaults",
                  so.hg_bending));
}

// Termination, time step, energies, bulk viscosity, contact penalty and the output databases,
// as calib runs them.
void plate_impact_controls(Keyword& k, const PlateImpactSetup& setup, const PlateImpactModel& b) {
  const fe::ShellOptions& so = b.plate->options();
  const fe::ContactOptions& co = b.contact->options();
  k.kw("CONTROL_TERMINATION");
  k.fields("    ENDTIM    ENDCYC     DTMIN    ENDENG    ENDMAS");
  k.card(FixedCard().r(setup.t_end));
  k.kw("CONTROL_TIMESTEP");
  k.fields("    DTINIT    TSSFAC      ISDO    TSLIMT     DT2MS      LCTM     ERODE     MS1ST");
  k.card(FixedCard().r(0.0).r(setup.tssfac).i(so.isdo));
  k.kw("CONTROL_ENERGY");
  k.fields("      HGEN      RWEN    SLNTEN     RYLEN");
  k.card(FixedCard().i(2).i(2).i(2).i(2));
  // The hexes' bulk viscosity (LS-DYNA's defaults unless changed: calib/fe/hex8.hpp BulkViscosity).
  const fe::BulkViscosity bv = b.rubber->bulk_viscosity();
  k.kw("CONTROL_BULK_VISCOSITY");
  k.fields("        Q1        Q2      TYPE");
  k.card(FixedCard().r(bv.q1).r(bv.q2).i(1));
  k.kw("CONTROL_CONTACT");
  k.fields("    SLSFAC    RWPNAL    ISLCHK    SHLTHK    PENOPT    THKCHG     ORIEN    ENMASS");
  k.card(FixedCard().r(co.slsfac));
  const double dt_out = setup.sample_dt;
  for (const char* db : {"DATABASE_GLSTAT", "DATABASE_MATSUM", "DATABASE_SLEOUT", "DATABASE_RCFORC",
                         "DATABASE_ELOUT"}) {
    k.kw(db);
    k.card(FixedCard().r(dt_out));
  }
  k.kw("DATABASE_BINARY_D3PLOT");
  k.card(FixedCard().r(0.05));
  k.kw("DATABASE_EXTENT_BINARY");
  k.fields("     NEIPH     NEIPS    MAXINT    STRFLG    SIGFLG    EPSFLG    RLTFLG    ENGFLG");
  k.card(FixedCard().i(0).i(0).i(so.nip).i(1));
}

// Parts and sections of the ribbon's rubber and cords and of the plate, with its hourglass card.
void plate_impact_parts(Keyword& k, const io::CardIds& cards, const fe::ShellOptions& so,
                        bool with_cords, const PlateImpactIds& id) {
  k.kw("PART");
  k.raw("ribbon rubber (Mooney-Rivlin)\n");
  k.fields("       PID     SECID       MID     EOSID      HGID");
  k.card(FixedCard().i(id.pid_rubber).i(id.secid_solid).i(cards.rubber_mid));
  k.kw("SECTION_SOLID");
  k.fields("     SECID    ELFORM       AET");
  k.card(FixedCard()
             .i(id.secid_solid)
             .i(2));  // fully integrated, selectively reduced ([KM07] 7.2: "fully integrated")
  if (with_cords) {
    k.kw("PART");
    k.raw("ribbon cords (tension-only cable)\n");
    k.fields("       PID     SECID       MID");
    k.card(FixedCard().i(id.pid_cord).i(cards.cord_secid).i(cards.cord_mid));
  }
  k.kw("PART");
  k.raw("plate (2024 aluminium, Table 2)\n");
  k.fields("       PID     SECID       MID     EOSID      HGID");
  k.card(FixedCard().i(id.pid_plate).i(id.secid_shell).i(cards.plate_mid).i(0).i(id.hgid_plate));
  k.kw("SECTION_SHELL");
  k.fields("     SECID    ELFORM      SHRF       NIP     PROPT   QR/IRID     ICOMP     SETYP");
  k.card(FixedCard().i(id.secid_shell).i(2).r(so.shear_factor).i(so.nip).r(1.0).r(0.0));
  k.fields("        T1        T2        T3        T4");
  const double t = so.thickness;
  k.card(FixedCard().r(t).r(t).r(t).r(t));
  k.kw("HOURGLASS");
  k.fields("      HGID       IHQ        QM");
  k.card(FixedCard().i(id.hgid_plate).i(4).r(so.hg_bending));
}

// The clamped plate boundary, the ribbon's initial velocity and the ribbon surface nodes'
// contact on the plate's shells, both faces (automatic contact, thickness offset), Coulomb
// friction FS = FD ([KM07] 7.2), penalty SLSFAC from *CONTROL_CONTACT on the master.
void plate_impact_loading(Keyword& k, const PlateImpactModel& b, const std::array<double, 3>& v,
                          const PlateImpactIds& id) {
  const fe::ContactOptions& co = b.contact->options();
  node_set(k, id.nsid_ribbon, b.ribbon_nodes, "ribbon nodes (rubber and cords): initial velocity");
  node_set(k, id.nsid_slaves, b.slaves, "ribbon surface nodes: the contact's slaves");
  node_set(k, id.nsid_clamped, b.clamped,
           "plate boundary nodes: clamped, all six DOFs ([KM07] 7.1: bolted frame, 260 x 260 mm "
           "opening)");
  k.kw("BOUNDARY_SPC_SET");
  k.fields("      NSID       CID      DOFX      DOFY      DOFZ     DOFRX     DOFRY     DOFRZ");
  k.card(FixedCard().i(id.nsid_clamped).i(0).i(1).i(1).i(1).i(1).i(1).i(1));
  k.kw("INITIAL_VELOCITY");
  k.fields("      NSID    NSIDEX     BOXID    IRIGID       ICID");
  k.card(FixedCard().i(id.nsid_ribbon));
  k.fields("        VX        VY        VZ       VXR       VYR       VZR");
  k.card(FixedCard().r(v[0]).r(v[1]).r(v[2]).r(0.0).r(0.0).r(0.0));
  k.kw("CONTACT_AUTOMATIC_NODES_TO_SURFACE");
  k.fields("      SSID      MSID     SSTYP     MSTYP    SBOXID    MBOXID       SPR       MPR");
  k.card(FixedCard().i(id.nsid_slaves).i(id.pid_plate).i(4).i(3).i(0).i(0).i(1).i(1));
  k.fields("        FS        FD        DC        VC       VDC    PENCHK        BT        DT");
  k.card(FixedCard().r(co.fs).r(co.fd).r(co.dc).r(co.vc).r(co.vdc));
  k.fields("       SFS       SFM       SST       MST      SFST      SFMT       FSF       VSF");
  k.card(FixedCard());
}

}  // namespace

std::string lsdyna_specimen_deck(const models::MaterialSet& material, const Setup& setup) {
  if (setup.cords == CordPlacement::embedded)
    throw cx::DeckError(
        "lsdyna specimen deck: embedded cords are not written for LS-DYNA (use --cords "
        "shared_node, "
        "or the CalculiX deck, which ties embedded cord nodes by *EQUATION)");
  const Built b = build(material, setup);
  const fe::Nodes& nodes = b.model.nodes();

  // Material cards (calib/io/lsdyna_cards.hpp), without their *END: the model follows.
  io::CardSet cs;
  cs.tyre = material;
  cs.title = std::string("specimen ") + to_string(setup.test);
  Keyword k;
  k.raw(material_cards(cs, b.reduced_density, b.cords, b.cord_length));
  const SpecimenIds id;
  specimen_title(k, setup, b, id);
  specimen_controls(k, setup, b.t_end);
  specimen_parts(k, cs.ids, b, id);
  const long next_eid =
      nodes_solids_cables(k, nodes, b.rubber->connectivity(), id.pid_rubber, b.cords, id.pid_cord);
  if (is_tension(setup.test)) {
    tension_grips(k, b, id);
  } else {
    const double t = 1.0;  // platen shell thickness, mm
    const double area = platen_shells(k, nodes, next_eid, t, id);
    platen_materials(k, setup, area, t, id);
    platen_contact_and_drive(k, setup, b, id);
  }
  k.kw("END");
  return std::move(k.text());
}

std::string lsdyna_plate_impact_deck(const models::MaterialSet& material,
                                     const PlateImpactSetup& setup) {
  const PlateImpactModel b = build_plate_impact(material, setup);
  // The settings are read off the built model (b.plate->options(), b.contact->options()), so
  // that the deck cannot drift from it.

  // Material cards (calib/io/lsdyna_cards.hpp): rubber, cords and the plate's MAT_024, without
  // *END.
  io::CardSet cs;
  cs.tyre = material;
  cs.tyre.cord_layers = setup.cord_layers;
  cs.tyre.cord_angle_deg = b.cord_angle_deg;
  cs.plate = b.plate->material();
  cs.title = setup.title;
  const bool with_cords = b.cords != nullptr && b.cords->size() > 0;
  Keyword k;
  k.raw(material_cards(cs, b.reduced_density, b.cords, b.cord_length));
  const PlateImpactIds id;
  const std::array<double, 3> v{setup.velocity * b.direction[0], setup.velocity * b.direction[1],
                                setup.velocity * b.direction[2]};
  plate_impact_title(k, setup, b, v);
  plate_impact_controls(k, setup, b);
  plate_impact_parts(k, cs.ids, b.plate->options(), with_cords, id);

  // Nodes and elements (calib node i -> id i + 1; LS-DYNA corner order = calib's; the shells'
  // normals point to +Z, towards the ribbon).
  long next_eid =
      nodes_solids_cables(k, b.model.nodes(), b.hexes, id.pid_rubber, b.cords, id.pid_cord);
  const long shell_eid0 = next_eid;
  k.kw("ELEMENT_SHELL");
  k.fields("   EID     PID      N1      N2      N3      N4");
  for (const auto& q : b.quads)
    k.card(FixedCard()
               .i(next_eid++, 8)
               .i(id.pid_plate, 8)
               .i(q[0] + 1, 8)
               .i(q[1] + 1, 8)
               .i(q[2] + 1, 8)
               .i(q[3] + 1, 8));
  plate_impact_loading(k, b, v, id);

  // Strain gauges (Fig. 12): SG1 and SG3 x strain, SG2 and SG4 y strain, distal (-Z) surface.
  k.kw("DATABASE_HISTORY_SHELL");
  k.comment("SG1, SG2, SG3, SG4: x, y, x, y strain at the lower (distal) surface");
  {
    FixedCard c;
    for (fe::Index g : b.gauge_elements) c.i(shell_eid0 + g);
    k.card(c);
  }
  k.kw("END");
  return std::move(k.text());
}

}  // namespace calib::specimens
