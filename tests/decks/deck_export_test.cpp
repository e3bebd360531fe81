// The runnable specimen decks (decks/decks.hpp), checked two ways:
//   * the CalculiX deck exactly as `calib export-deck` writes it, run by ccx, against calib's own
//     virtual test (specimens::simulate) on the same mesh: the independent peer solver
//     reproduces the curve (tension_y within 2 % of peak; with embedded
//     cords tension_x and tension_y within 3 %, the grips' force read with the ties' forces
//     put back, calculix.hpp set_forces); the shared-node tension_x, where the cords carry the
//     load, is an expected failure (below);
//   * the LS-DYNA deck read back field by field: the material block is calib/io's cards, the
//     mesh is build()'s, the loading curve is the specimen's prescribed motion.
#include "calculix_harness.hpp"

#include "calib/io/cards.hpp"
#include "decks/decks.hpp"

#include <map>
#include <sstream>

using namespace calib;
namespace sp = calib::specimens;
namespace cx = calib::specimens::calculix;

namespace {

struct Diff {
  double max_of_peak = 0.0, at = 0.0, peak = 0.0;
  int points = 0;
};

// max over the ccx increments of |calib(strain) - ccx(strain)| / calib's peak stress.
Diff compare(const sp::Curve& own, const sp::Curve& ccx) {
  Diff d;
  for (double s : own.column("stress").values) d.peak = std::max(d.peak, std::abs(s));
  const auto& e = ccx.column("strain").values;
  const auto& s = ccx.column("stress").values;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double diff = std::abs(own.interpolate("strain", "stress", e[i]) - s[i]) / d.peak;
    ++d.points;
    if (diff > d.max_of_peak) d.max_of_peak = diff, d.at = e[i];
  }
  return d;
}

struct CcxRun {
  sp::Curve ccx, own;
  Diff diff;
  double ccx_seconds = 0.0, final_time = 0.0;
  std::size_t springs = 0, ties = 0;
};

CcxRun run_both(const models::MaterialSet& m, const sp::Setup& s, const char* label,
                const sp::CalculixDeckOptions& o = {}) {
  const cx::Deck deck = sp::calculix_specimen_deck(m, s, o);
  const auto exe = cx::find_ccx();
  REQUIRE(exe);
  const cx::RunResult r = cx::run(deck, {.ccx = *exe, .threads = 2});
  CcxRun out;
  out.ccx = sp::curve_from_calculix(r, m, s);
  out.own = sp::simulate(m, s).curve;
  out.diff = compare(out.own, out.ccx);
  out.ccx_seconds = r.wall_seconds;
  out.final_time = r.final_time;
  for (const auto& g : deck.springs) out.springs += g.ends.size();
  out.ties = deck.ties.size();
  std::printf(
      "%s: exported CalculiX deck (%zu hexes %s, %zu SPRINGA cords in %zu groups, %zu tied nodes) "
      "vs calib: "
      "max |d sigma| = %.3f %% of peak %.4f MPa at strain %.3f (%d increments, ccx %.1f s)\n",
      label, deck.hexes.size(), std::string(cx::to_string(deck.element)).c_str(), out.springs,
      deck.springs.size(), out.ties, 100 * out.diff.max_of_peak, out.diff.peak, out.diff.at,
      out.diff.points, out.ccx_seconds);
  return out;
}

}  // namespace

TEST_CASE(
    "calculix_specimen_deck: cords become tension-only SPRINGA groups, embedded nodes *EQUATION "
    "ties",
    "[calculix][decks]") {
  const models::MaterialSet m;  // Table 1
  sp::Setup s = sp::Setup::fast(sp::Test::tension_x);
  const sp::Built b = sp::build(m, s);
  const cx::Deck d = sp::calculix_specimen_deck(m, s);
  std::size_t springs = 0;
  for (const auto& g : d.springs) {
    springs += g.ends.size();
    CHECK(g.tension_only);
    // K = E CA / L0 of every cable in the group (docs/theory.md 3.1).
    for (const auto& e : g.ends) {
      const auto& X = b.model.nodes().X;
      const double L0 =
          std::hypot(X[0][e[1]] - X[0][e[0]], X[1][e[1]] - X[1][e[0]], X[2][e[1]] - X[2][e[0]]);
      CHECK(g.stiffness == Approx(m.cord_E * m.cord_area / L0).epsilon(1e-10));
    }
  }
  CHECK(springs == b.cords->size());
  CHECK(d.ties.empty());
  const std::string text = cx::deck_text(d);
  CHECK(text.find("*ELEMENT, TYPE=SPRINGA, ELSET=CORD1") != std::string::npos);
  CHECK(text.find("*SPRING, ELSET=CORD1, NONLINEAR\n\n0., -1000.\n0., 0.\n") != std::string::npos);

  s.cords = sp::CordPlacement::embedded;
  const sp::Built be = sp::build(m, s);
  const cx::Deck de = sp::calculix_specimen_deck(m, s);
  CHECK(de.ties.size() == be.cord_nodes.size());
  for (const auto& t : de.ties) {
    // The tie reproduces the embedded node's reference position from its hosts' (exact for
    // the trilinear map): sum w X_host = X_node.
    for (int c = 0; c < 3; ++c) {
      double x = 0.0;
      for (const auto& [n, w] : t.terms) x += w * be.model.nodes().X[c][n];
      CHECK(x == Approx(be.model.nodes().X[c][t.node]).margin(1e-9));
    }
  }
  // One equation per DOF: the node and its hosts with a weight of at least 1e-12 (a cord node
  // on a hex face has 4, one inside a hex 8).
  const std::string te = cx::deck_text(de);
  CHECK((te.find("*EQUATION\n5\n") != std::string::npos ||
         te.find("*EQUATION\n9\n") != std::string::npos));
  // Impacts are explicit dynamics: no CalculiX deck.
  CHECK_THROWS_AS(sp::calculix_specimen_deck(m, sp::Setup::fast(sp::Test::drop_hammer)),
                  cx::DeckError);
}

namespace {

// Every quasi-static test with every cord placement (the cylinder has no cords: one deck).
std::vector<std::pair<sp::Test, sp::CordPlacement>> every_ccx_deck() {
  std::vector<std::pair<sp::Test, sp::CordPlacement>> out;
  for (sp::Test t : {sp::Test::tension_x, sp::Test::tension_y, sp::Test::compression_prism,
                     sp::Test::compression_cylinder})
    for (sp::CordPlacement c :
         {sp::CordPlacement::none, sp::CordPlacement::shared_node, sp::CordPlacement::embedded})
      if (t != sp::Test::compression_cylinder || c == sp::CordPlacement::none)
        out.emplace_back(t, c);
  return out;
}

// The material of the embedded tension_x finding: A1 0.6, A2 3.9, CA 2.6, cords at 22 deg.
models::MaterialSet finding_material() {
  models::MaterialSet m;
  m.A1 = 0.6, m.A2 = 3.9, m.cord_area = 2.6, m.cord_angle_deg = 22.0;
  return m;
}

// The longest data field of a ccx deck: every comma-separated field of every line that is
// neither a keyword line (*...), a comment (**...) nor the *HEADING title, trimmed.
std::pair<std::size_t, std::string> longest_data_field(const std::string& deck,
                                                       std::size_t& fields) {
  std::pair<std::size_t, std::string> out{0, ""};
  std::istringstream in(deck);
  std::string line;
  bool heading = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '*') {
      heading = line.rfind("*HEADING", 0) == 0;
      continue;
    }
    if (heading) continue;
    std::istringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) {
      const auto a = f.find_first_not_of(' '), b = f.find_last_not_of(' ');
      if (a == std::string::npos) continue;
      const std::string t = f.substr(a, b - a + 1);
      ++fields;
      if (t.size() > out.first) out = {t.size(), t};
    }
  }
  return out;
}

}  // namespace

TEST_CASE("every exported CalculiX deck: every data field within ccx's 20 characters",
          "[calculix][decks]") {
  // ccx reads each real field from its first 20 characters (calculix.hpp field_width): a longer
  // one is cut, e.g. "1.1267239964212556E-15" for a coordinate 0 of an embedded cord node,
  // which stopped ccx (status 201). Table 1 and the embedded finding's material.
  for (const models::MaterialSet& m : {models::MaterialSet{}, finding_material()})
    for (const auto& [t, c] : every_ccx_deck()) {
      sp::Setup s = sp::Setup::fast(t);
      s.cords = c;
      std::size_t fields = 0;
      const auto [len, field] =
          longest_data_field(cx::deck_text(sp::calculix_specimen_deck(m, s)), fields);
      CAPTURE(sp::to_string(t), sp::to_string(c), field, fields);
      CHECK(fields > 1000);
      CHECK(len <= cx::field_width);
    }
}

TEST_CASE("every exported CalculiX deck is read and run by ccx (one increment to 1 % strain)",
          "[calculix][decks][long]") {
  if (!calib::test::ccx::ccx_or_skip()) return;
  const auto exe = cx::find_ccx();
  const models::MaterialSet m = finding_material();
  for (const auto& [t, c] : every_ccx_deck()) {
    sp::Setup s = sp::Setup::fast(t);
    s.cords = c;
    s.max_strain = 0.01;
    const cx::Deck d = sp::calculix_specimen_deck(m, s, {.increment = 1.0});
    const cx::RunResult r = cx::run(d, {.ccx = *exe, .threads = 2});
    const sp::Curve ccx = sp::curve_from_calculix(r, m, s);
    std::printf("%s, cords %s: ccx %.1f s, stress %.4f MPa at strain %.3f\n", sp::to_string(t),
                sp::to_string(c), r.wall_seconds, ccx.column("stress").values.back(),
                ccx.column("strain").values.back());
    CAPTURE(sp::to_string(t), sp::to_string(c));
    CHECK(r.final_time == Approx(1.0));
    // Positive nominal stress at 1 %: at least the rubber's small-strain E eps / 2 = 3 mu eps / 2
    // (the grips' lateral hold only stiffens it).
    CHECK(ccx.column("stress").values.back() > 0.5 * 3.0 * 2.0 * (m.A1 + m.A2) * 0.01);
  }
}

TEST_CASE(
    "exported CalculiX tension_y deck (Table 1, shared-node cords) run by ccx: calib's curve "
    "within 2 % of peak to 110 %",
    "[calculix][decks][verify]") {
  if (!calib::test::ccx::ccx_or_skip()) return;
  const models::MaterialSet
      m;  // Table 1: A1 0.5, A2 4.2, nu 0.495, E 250, CA 3 (MAT_027 form in calib)
  const sp::Setup s = sp::Setup::fast(sp::Test::tension_y);
  const CcxRun r = run_both(m, s, "tension_y");
  CHECK(r.final_time == Approx(1.0));
  CHECK(r.ccx.column("strain").values.back() == Approx(1.10));
  CHECK(r.springs > 0);
  CHECK(r.diff.points >= 20);
  CHECK(r.diff.max_of_peak < 0.02);
}

// EXPECTED TO FAIL ([!shouldfail], tests/README.md), the two tension_x decks. Each turns red
// the day ccx's run of the exported deck gives calib's curve within 2 % of peak (Table 1).
//
// Shared-node cords: measures the largest stress difference over the ccx increments to 15 %
// strain, relative to calib's peak. Measured: 2.41 % of the 11.31 MPa peak at 15 % with the
// deck's own 0.02 increments (51 points; ccx 403 s on a loaded 2-core machine), and the same
// 2.41 % with the 0.1 increments used here (11 points, ccx 90 s: the largest difference is at
// the end, so the coarser sampling still shows it). Why: not diagnosed. ccx's Newton also stalls on
// this deck at 18.6-30.5 % strain (path-dependent, increments cut below 1e-6) with the tension-only
// SPRINGA cords but converges with cords linear in compression too: the cord forces enter the C3D8I
// hexes at single nodes (about 250 N per cord at 35 %), which distorts the grip-side elements;
// hence 15 %.
TEST_CASE(
    "expected to fail: exported CalculiX tension_x deck with shared-node cords run by ccx: calib's "
    "curve within 2 % of peak to 15 %",
    "[calculix][decks][long][!shouldfail]") {
  if (!calib::test::ccx::ccx_or_skip()) return;
  const models::MaterialSet m;
  sp::Setup s = sp::Setup::fast(sp::Test::tension_x);
  s.max_strain = 0.15;
  const CcxRun shared = run_both(m, s, "tension_x shared-node", {.increment = 0.1});
  CHECK(shared.diff.max_of_peak < 0.02);
}

// Embedded cords, the finding's material (A1 0.6, A2 3.9, CA 2.6, cords at 22 deg): ccx's curve
// of the exported deck (RF of the grips with the ties' forces put back, calculix.hpp set_forces)
// against calib's. Tolerance 3 % of peak: the shared-node decks, which have no ties and the same
// rubber, element and static-vs-explicit differences, agree within 2.4-2.7 % of peak on
// tension_x (2.4 % at 15 %, header comment; -0.4 to -2.7 % at 10-39 % with this material)
// and 2 % on tension_y (above). Measured: tension_x 2.17 % of peak 19.14 MPa at 39.2 %,
// tension_y 1.62 % of 9.43 MPa at 4.4 % (export-deck --run-ccx, 50 increments each, ccx
// ~90 s CPU each). Without the ties' forces ccx read about 30 % of the cords' share
// (tension_x 3.5 / 11.1 MPa at 10 / 39 % where calib gives 6.1 / 18.9).
TEST_CASE(
    "exported CalculiX decks with embedded cords run by ccx: calib's tension_x and tension_y "
    "within 3 % of peak",
    "[calculix][decks][verify]") {
  if (!calib::test::ccx::ccx_or_skip()) return;
  const models::MaterialSet m = finding_material();
  for (sp::Test t : {sp::Test::tension_x, sp::Test::tension_y}) {
    sp::Setup s = sp::Setup::fast(t);
    s.cords = sp::CordPlacement::embedded;
    const CcxRun r = run_both(m, s, sp::to_string(t));
    CAPTURE(sp::to_string(t));
    CHECK(r.final_time == Approx(1.0));
    CHECK(r.ties > 1000);
    CHECK(r.diff.points >= 20);
    CHECK(r.diff.max_of_peak < 0.03);
  }
}

namespace {

// A keyword deck as its blocks in order: keyword (without '*') and its data lines ('$' comment
// lines dropped; an empty line is a card of defaults, as LS-DYNA reads it), and the longest line.
struct KeywordBlocks {
  std::vector<std::pair<std::string, std::vector<std::string>>> blocks;
  std::size_t longest = 0;
  std::vector<const std::vector<std::string>*> all(const std::string& kw) const {
    std::vector<const std::vector<std::string>*> r;
    for (const auto& [name, lines] : blocks)
      if (name == kw) r.push_back(&lines);
    return r;
  }
  // The data lines of every block of that keyword, in order (e.g. *NODE written twice).
  std::vector<std::string> joined(const std::string& kw) const {
    std::vector<std::string> r;
    for (const auto* lines : all(kw)) r.insert(r.end(), lines->begin(), lines->end());
    return r;
  }
  const std::vector<std::string>& one(const std::string& kw) const {
    const auto r = all(kw);
    if (r.size() != 1)
      throw std::runtime_error("*" + kw + ": " + std::to_string(r.size()) + " blocks, expected 1");
    return *r.front();
  }
};

KeywordBlocks keyword_blocks(const std::string& deck) {
  KeywordBlocks k;
  std::istringstream in(deck);
  std::string line;
  while (std::getline(in, line)) {
    k.longest = std::max(k.longest, line.size());
    if (!line.empty() && line[0] == '$') continue;
    if (!line.empty() && line[0] == '*') {
      k.blocks.emplace_back(line.substr(1), std::vector<std::string>{});
      continue;
    }
    if (!k.blocks.empty()) k.blocks.back().second.push_back(line);
  }
  return k;
}

// Field `i` (0-based) of a fixed-format card of `w`-column fields; blank = 0.
double field(const std::string& card, int i, int w = 10) {
  const std::size_t at = std::size_t(i * w);
  if (at >= card.size()) return 0.0;
  const std::string f = card.substr(at, std::size_t(w));
  return f.find_first_not_of(' ') == std::string::npos ? 0.0 : std::stod(f);
}

}  // namespace

TEST_CASE(
    "lsdyna_specimen_deck: material cards of calib/io, build()'s mesh, the specimen's motion, "
    "fields in 80 columns",
    "[decks]") {
  const models::MaterialSet m;
  for (sp::Test t : {sp::Test::tension_x, sp::Test::tension_y, sp::Test::compression_prism,
                     sp::Test::compression_cylinder, sp::Test::drop_hammer, sp::Test::gas_gun}) {
    INFO(sp::to_string(t));
    const sp::Setup s = sp::Setup::fast(t);
    const sp::Built b = sp::build(m, s);
    const std::string deck = sp::lsdyna_specimen_deck(m, s);
    // Material block: exactly calib/io's cards, and they read back to the material.
    const auto model_start = deck.find("*TITLE");
    REQUIRE(model_start != std::string::npos);
    const io::LsDynaDeck cards =
        io::parse_lsdyna_keyword(deck.substr(0, model_start) + "*END\n", "deck");
    REQUIRE(cards.rubber);
    CHECK(cards.rubber->a == Approx(m.A1).epsilon(1e-7));
    CHECK(cards.rubber->b == Approx(m.A2).epsilon(1e-7));
    CHECK(cards.rubber->ro == Approx(b.reduced_density).epsilon(1e-5));
    CHECK(bool(cards.cord) == (b.cords != nullptr));

    // Keyword blocks and their data lines.
    const KeywordBlocks blocks = keyword_blocks(deck);
    CHECK(blocks.longest <= 80);
    CHECK(deck.rfind("*END\n") == deck.size() - 5);
    // *NODE: I8 + 3 E16; the specimen's nodes first, exactly (16 columns keep ~1e-12 here).
    const auto node_lines = blocks.joined("NODE");
    const bool platens = !sp::is_tension(t);
    CHECK(node_lines.size() == b.model.nodes().size() + (platens ? 8u : 0u));
    const auto& X = b.model.nodes().X;
    double worst = 0.0;
    for (std::size_t i = 0; i < b.model.nodes().size(); ++i) {
      const std::string& l = node_lines[i];
      REQUIRE(std::stol(l.substr(0, 8)) == long(i) + 1);
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(std::stod(l.substr(8 + 16 * c, 16)) - X[c][i]));
    }
    CHECK(worst < 1e-9);
    CHECK(blocks.joined("ELEMENT_SOLID").size() == b.rubber->size());
    CHECK(blocks.joined("ELEMENT_BEAM").size() == (b.cords ? b.cords->size() : 0u));
    if (!sp::is_impact(t)) {
      // The last *DEFINE_CURVE point is the prescribed displacement at the end of the test.
      const auto pts = blocks.joined("DEFINE_CURVE");
      REQUIRE(pts.size() >= 2);
      const std::string& last = pts.back();
      CHECK(std::stod(last.substr(0, 20)) == Approx(b.t_end).epsilon(1e-7));
      CHECK(std::stod(last.substr(20, 20)) ==
            Approx(b.prescribed_displacement(b.t_end)).epsilon(1e-7));
    } else {
      CHECK(blocks.all("INITIAL_VELOCITY_GENERATION").size() == 1);
    }
    CHECK(blocks
              .all(sp::is_tension(t) ? "BOUNDARY_PRESCRIBED_MOTION_SET"
                                     : "CONTACT_AUTOMATIC_NODES_TO_SURFACE")
              .size() == 1);
  }
  sp::Setup e = sp::Setup::fast(sp::Test::tension_x);
  e.cords = sp::CordPlacement::embedded;
  CHECK_THROWS_AS(sp::lsdyna_specimen_deck(m, e), cx::DeckError);
}

// The plate impact deck read back against build_plate_impact()'s model: every node, element and
// set, the masses, the initial velocity, the contact and the controls. Checked for the section 7
// ribbon and for section 8's full-scale fragment (1335 g, 114 m/s, flat face down).
TEST_CASE(
    "lsdyna_plate_impact_deck: build_plate_impact()'s model read back field by field, mass, "
    "velocity, contact",
    "[decks]") {
  models::MaterialSet m;
  for (const bool full : {false, true}) {
    sp::PlateImpactSetup s =
        full ? sp::PlateImpactSetup::full_scale() : sp::PlateImpactSetup::paper();
    if (full)
      m.cord_area = 3.0 * 28.572 / 9.365;  // section 8, Eq. 6 (as the [validation] full-scale test)
    INFO((full ? "full-scale" : "ribbon"));
    const sp::PlateImpactModel b = sp::build_plate_impact(m, s);
    const std::string deck = sp::lsdyna_plate_impact_deck(m, s);
    const KeywordBlocks k = keyword_blocks(deck);
    CHECK(k.longest <= 80);
    CHECK(deck.rfind("*END\n") == deck.size() - 5);

    // Material block: calib/io's cards, read back.
    const auto model_start = deck.find("*TITLE");
    REQUIRE(model_start != std::string::npos);
    const io::LsDynaDeck cards =
        io::parse_lsdyna_keyword(deck.substr(0, model_start) + "*END\n", "deck");
    REQUIRE(cards.rubber);
    REQUIRE(cards.cord);
    REQUIRE(cards.cord_section);
    REQUIRE(cards.plate);
    CHECK(cards.rubber->a == Approx(m.A1).epsilon(1e-7));
    CHECK(cards.rubber->b == Approx(m.A2).epsilon(1e-7));
    CHECK(cards.cord->e == Approx(m.cord_E).epsilon(1e-7));
    CHECK(cards.cord_section->ca == Approx(m.cord_area).epsilon(1e-6));
    const auto law = models::paper_plate_material();
    CHECK(cards.plate->e == Approx(law.E));
    CHECK(cards.plate->ro == Approx(law.rho));
    REQUIRE(cards.plate->eps.size() == law.hardening.plastic_strain.size());
    for (std::size_t i = 0; i < cards.plate->eps.size(); ++i) {
      CHECK(cards.plate->eps[i] == Approx(law.hardening.plastic_strain[i]).margin(1e-9));
      CHECK(cards.plate->es[i] == Approx(law.hardening.stress[i]));
    }

    // Nodes: all of the model's, in order, to 1e-9 mm.
    const fe::Nodes& n = b.model.nodes();
    const auto& node_lines = k.one("NODE");
    REQUIRE(node_lines.size() == n.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      REQUIRE(std::stol(node_lines[i].substr(0, 8)) == long(i) + 1);
      for (int c = 0; c < 3; ++c)
        worst =
            std::max(worst, std::abs(std::stod(node_lines[i].substr(8 + 16 * c, 16)) - n.X[c][i]));
    }
    CHECK(worst < 1e-9);

    // Elements: the connectivity of every hex, cable and shell (ids i + 1), parts 1, 2, 3.
    auto nodes_of = [](const std::string& l, int count) {
      std::vector<long> r;
      for (int q = 0; q < count; ++q) r.push_back(std::stol(l.substr(std::size_t(16 + 8 * q), 8)));
      return r;
    };
    const auto& solids = k.one("ELEMENT_SOLID");
    REQUIRE(solids.size() == b.hexes.size());
    std::size_t wrong = 0;
    for (std::size_t e = 0; e < b.hexes.size(); ++e) {
      const auto ids = nodes_of(solids[e], 8);
      for (int q = 0; q < 8; ++q)
        wrong += ids[std::size_t(q)] != long(b.hexes[e][std::size_t(q)]) + 1;
      wrong += std::stol(solids[e].substr(8, 8)) != 1;
    }
    const auto& beams = k.one("ELEMENT_BEAM");
    REQUIRE(beams.size() == b.cords->size());
    for (std::size_t e = 0; e < beams.size(); ++e) {
      const auto ids = nodes_of(beams[e], 2);
      wrong += ids[0] != long(b.cords->node1(e)) + 1 || ids[1] != long(b.cords->node2(e)) + 1;
      wrong += std::stol(beams[e].substr(8, 8)) != 2;
    }
    const auto& shells = k.one("ELEMENT_SHELL");
    REQUIRE(shells.size() == b.quads.size());
    const long shell_eid0 = long(b.hexes.size() + beams.size()) + 1;
    for (std::size_t e = 0; e < shells.size(); ++e) {
      const auto ids = nodes_of(shells[e], 4);
      for (int q = 0; q < 4; ++q)
        wrong += ids[std::size_t(q)] != long(b.quads[e][std::size_t(q)]) + 1;
      wrong += std::stol(shells[e].substr(0, 8)) != shell_eid0 + long(e);
      wrong += std::stol(shells[e].substr(8, 8)) != 3;
    }
    CHECK(wrong == 0);

    // Mass the deck gives the ribbon: rho V of the hexes + rho VOL of the cables = the setup's.
    const double ribbon_mass = cards.rubber->ro * b.rubber_volume +
                               cards.cord->ro * cards.cord_section->vol * double(beams.size());
    CHECK(ribbon_mass == Approx(s.ribbon_mass).epsilon(2e-6));

    // Node sets 1 (ribbon), 2 (contact slaves), 3 (clamped) = the model's.
    std::map<int, std::vector<long>> sets;
    for (const auto* lines : k.all("SET_NODE_LIST")) {
      REQUIRE(!lines->empty());
      auto& ids = sets[int(field(lines->front(), 0))];
      for (std::size_t j = 1; j < lines->size(); ++j)
        for (int f = 0; f < 8; ++f)
          if (const double id = field((*lines)[j], f); id > 0) ids.push_back(long(id));
    }
    auto same = [](const std::vector<long>& ids, const fe::NodeSet& ns) {
      if (ids.size() != ns.size()) return false;
      for (std::size_t j = 0; j < ids.size(); ++j)
        if (ids[j] != long(ns[j]) + 1) return false;
      return true;
    };
    CHECK(same(sets[1], b.ribbon_nodes));
    CHECK(same(sets[2], b.slaves));
    CHECK(same(sets[3], b.clamped));
    // The clamped set is the plate's border, and only it.
    const double hx = 0.5 * s.plate_span, hy = 0.5 * s.plate_span_along_y();
    std::size_t border = 0;
    for (fe::Index i : b.plate_nodes)
      border +=
          std::abs(std::abs(n.X[0][i]) - hx) < 1e-9 || std::abs(std::abs(n.X[1][i]) - hy) < 1e-9;
    CHECK(sets[3].size() == border);
    const auto& spc = k.one("BOUNDARY_SPC_SET");
    REQUIRE(spc.size() == 1);
    CHECK(field(spc[0], 0) == 3);
    for (int f = 2; f < 8; ++f) CHECK(field(spc[0], f) == 1);

    // Initial velocity of set 1: the setup's speed, at its angle to the plate, downwards.
    const auto& iv = k.one("INITIAL_VELOCITY");
    REQUIRE(iv.size() == 2);
    CHECK(field(iv[0], 0) == 1);
    const double vx = field(iv[1], 0), vy = field(iv[1], 1), vz = field(iv[1], 2);
    const double speed = std::sqrt(vx * vx + vy * vy + vz * vz);
    CHECK(speed == Approx(s.velocity).epsilon(1e-6));
    CHECK(std::asin(-vz / speed) * 180.0 / 3.14159265358979 == Approx(s.angle_deg).epsilon(1e-5));

    // Contact: node set 2 on part 3 (the plate), Coulomb FS = FD = friction; SLSFAC; controls.
    const auto& ct = k.one("CONTACT_AUTOMATIC_NODES_TO_SURFACE");
    REQUIRE(ct.size() == 3);
    CHECK(field(ct[0], 0) == 2);
    CHECK(field(ct[0], 1) == 3);
    CHECK(field(ct[0], 2) == 4);
    CHECK(field(ct[0], 3) == 3);
    CHECK(field(ct[1], 0) == Approx(s.friction));
    CHECK(field(ct[1], 1) == Approx(s.friction));
    CHECK(field(k.one("CONTROL_CONTACT")[0], 0) == Approx(0.1 * s.penalty_scale));
    CHECK(field(k.one("CONTROL_TIMESTEP")[0], 1) == Approx(s.tssfac));
    CHECK(field(k.one("CONTROL_TERMINATION")[0], 0) == Approx(s.t_end));
    const auto& sec = k.one("SECTION_SHELL");
    CHECK(field(sec[0], 1) == 2);  // Belytschko-Tsay
    CHECK(field(sec[0], 3) == s.plate_nip);
    CHECK(field(sec[1], 0) == Approx(s.plate_thickness));

    // Gauges (Fig. 12), by position: SG1 / SG2 the shells just right of the centre, below / above
    // the X axis; SG3 / SG4 those holding the point 100.75 mm from the +X edge.
    const auto& hs = k.one("DATABASE_HISTORY_SHELL");
    REQUIRE(hs.size() == 1);
    const double eps = 1e-3, x_far = hx - 100.75;
    const std::array<std::array<double, 2>, 4> at{
        {{eps, -eps}, {eps, eps}, {x_far, -eps}, {x_far, eps}}};
    for (int g = 0; g < 4; ++g) {
      const long eid = long(field(hs[0], g));
      REQUIRE(eid >= shell_eid0);
      REQUIRE(std::size_t(eid - shell_eid0) < shells.size());
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (long id : nodes_of(shells[std::size_t(eid - shell_eid0)], 4))
        for (int c = 0; c < 2; ++c)
          lo[c] = std::min(lo[c], n.X[c][std::size_t(id - 1)]),
          hi[c] = std::max(hi[c], n.X[c][std::size_t(id - 1)]);
      INFO("SG" << g + 1);
      for (int c = 0; c < 2; ++c)
        CHECK((lo[c] < at[std::size_t(g)][std::size_t(c)] &&
               at[std::size_t(g)][std::size_t(c)] < hi[c]));
    }
  }
}
