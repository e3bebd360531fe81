// The exported Abaqus/CalculiX material card (io::abaqus_inp, what `calib fit` writes as
// tyre_abaqus.inp and `calib export` as <name>_abaqus.inp) run by ccx as written: its text is
// put in place of the material of a one-element C3D8 deck (decks/calculix.hpp deck_text)
// in homogeneous uniaxial tension to +50 % and compression to -30 % (symmetry planes on three
// faces, lateral faces free), and ccx's nominal stress and volume change are compared with the
// closed-form homogeneous response of the split Mooney-Rivlin law the card states,
// C10 = A1, C01 = A2, D1 = 3(1-2nu)/(mu0(1+nu)), mu0 = 2(C10+C01) (docs/theory.md 1.5;
// models/homogeneous.hpp solves the free lateral stretch). ccx's *HYPERELASTIC, MOONEY-RIVLIN
// is U = C10 (I1b-3) + C01 (I2b-3) + (J-1)^2/D1 (CalculiX 2.20 manual "*HYPERELASTIC"): the
// same D1 convention, which the J - 1 check below would show otherwise (D1 doubled on the card:
// J - 1 off by 93-99 %, P by 0.3-5.5 %, measured). A homogeneous state is exact for C3D8: all 8
// Gauss points see the same F, so volumetric locking plays no part.
//
// Tagged [calculix] (tests/io/CMakeLists.txt: ctest label calculix, prefix "calculix:"): skips
// with CALIB_SKIP when ccx is not installed, fails then if CALIB_REQUIRE_CCX is set.
#include "calib/io/cards.hpp"
#include "calib/fe/mesh.hpp"
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/viscoelastic_point.hpp"
#include "decks/calculix.hpp"
#include "tests/test_files.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
namespace cx = calib::specimens::calculix;
using calib::io::CardSet;

namespace {

using calib::test::slurp;

struct Measured {
  double max_P_err = 0.0;  // max |P_ccx / P_law - 1|
  double max_J_err = 0.0;  // max |(J_ccx - 1) / (J_law - 1) - 1|
  double lam_end = 1.0;    // last converged stretch
  int samples = 0;
};

// One C3D8 element 2 x 2 x 1.5 mm pulled (or pushed) along x to stretch lam_end, the material
// block of deck_text() replaced by `cards` (the whole exported file: RUBBER, CORD, ...).
Measured run_card(const fs::path& exe, const std::string& cards, const CardSet& s, double lam_end) {
  const double L = 2.0, W = 2.0, H = 1.5;
  calib::fe::Nodes nodes;
  const auto blk =
      calib::fe::add_block(nodes, {.nx = 1, .ny = 1, .nz = 1, .lx = L, .ly = W, .lz = H});
  cx::Deck d;
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.element = cx::Element::C3D8;
  const calib::fe::Index corner = blk.node(1, 1, 1);
  d.node_sets = {{"XMIN", blk.face(calib::fe::Face::xmin)},
                 {"YMIN", blk.face(calib::fe::Face::ymin)},
                 {"ZMIN", blk.face(calib::fe::Face::zmin)},
                 {"XMAX", blk.face(calib::fe::Face::xmax)},
                 {"CORNER", {corner}}};
  d.fixed = {{"XMIN", 1, 1}, {"YMIN", 2, 2}, {"ZMIN", 3, 3}};
  d.prescribed = {{"XMAX", 1, (lam_end - 1.0) * L}};
  d.reaction_output = {"XMAX"};
  d.displacement_output = {"CORNER"};
  d.increments.initial = d.increments.maximum = 0.1;
  std::string text = cx::deck_text(d);
  // deck_text's own material: from "*MATERIAL, NAME=RUBBER" to the section that uses it.
  const std::size_t a = text.find("*MATERIAL, NAME=RUBBER");
  const std::size_t b = text.find("*SOLID SECTION, ELSET=EALL, MATERIAL=RUBBER");
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  REQUIRE(a < b);
  REQUIRE(cards.find("*MATERIAL, NAME=RUBBER\n") != std::string::npos);
  text.replace(a, b - a, cards);

  std::string tmpl = (fs::temp_directory_path() / "calib_cards_ccx_XXXXXX").string();
  REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
  const fs::path dir = tmpl;
  std::ofstream(dir / "job.inp") << text;
  const std::string cmd =
      "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 '" + exe.string() + "' -i job > job.log 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = slurp(dir / "job.log");
  const std::string dat = slurp(dir / "job.dat");
  fs::remove_all(dir);
  INFO("ccx log tail: " << log.substr(log.size() > 2000 ? log.size() - 2000 : 0));
  REQUIRE(status == 0);
  REQUIRE(log.find("*ERROR") == std::string::npos);
  const cx::DatResults r = cx::parse_dat(dat);
  const auto& rf = r.reactions.at("XMAX");
  const auto& uc = r.displacements.at("CORNER").at(corner + 1);
  REQUIRE(uc.size() == rf.size());
  REQUIRE(rf.back().time == Approx(1.0));  // the whole step converged

  const auto law =
      calib::models::MooneyRivlinSplit<double>::from_nu(s.tyre.A1, s.tyre.A2, s.tyre.nu);
  Measured m;
  for (std::size_t i = 0; i < rf.size(); ++i) {
    const double lam = 1.0 + uc[i].value[0] / L, l2 = 1.0 + uc[i].value[1] / W,
                 l3 = 1.0 + uc[i].value[2] / H;
    const auto st =
        calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, law, lam);
    const double P = rf[i].value[0] / (W * H);  // nominal: reaction over the reference area
    const double J = lam * l2 * l3, J_law = st.l1 * st.l2 * st.l3;
    m.max_P_err = std::max(m.max_P_err, std::abs(P / st.P - 1.0));
    m.max_J_err = std::max(m.max_J_err, std::abs((J - 1.0) / (J_law - 1.0) - 1.0));
    m.lam_end = lam;
    ++m.samples;
  }
  return m;
}

}  // namespace

TEST_CASE(
    "exported tyre_abaqus.inp run by ccx on one C3D8 follows the split Mooney-Rivlin closed form",
    "[calculix][cards]") {
  const auto exe = cx::find_ccx();
  if (!exe) {
    if (std::getenv("CALIB_REQUIRE_CCX"))
      FAIL("ccx not found on PATH (or $CALIB_CCX) and CALIB_REQUIRE_CCX is set");
    std::printf(
        "CALIB_SKIP: CalculiX ccx is not installed (apt-get install calculix-ccx); card check not "
        "run\n");
    return;
  }
  struct Case {
    double a1, a2, nu;
  };
  // [KM07] Table 1's rubber at the paper's nu, and a more compressible one where D1 shows in J.
  for (const Case c : {Case{0.5, 4.2, 0.495}, Case{0.5, 4.2, 0.45}}) {
    CardSet s;
    s.tyre.A1 = c.a1;
    s.tyre.A2 = c.a2;
    s.tyre.nu = c.nu;
    s.tyre.form = calib::models::RubberForm::split;
    s.volume_fraction = 0.567;
    s.rubber_density = s.cord_density = s.tyre.reduced_density(0.567);
    s.cord_element_length = 7.906;
    s.title = "ccx card check";
    const std::string cards = calib::io::abaqus_inp(s);
    for (const double lam_end : {1.5, 0.7}) {
      const Measured m = run_card(*exe, cards, s, lam_end);
      std::printf(
          "card A1 %g A2 %g nu %g to lambda %.2f: %d increments, max |P/P_law - 1| %.2e, max "
          "|(J-1)/(J_law-1) - 1| %.2e\n",
          c.a1, c.a2, c.nu, lam_end, m.samples, m.max_P_err, m.max_J_err);
      INFO("nu " << c.nu << " lambda " << lam_end);
      CHECK(m.samples >= 5);
      CHECK(m.lam_end == Approx(lam_end).epsilon(1e-9));
      // 0.5 %: the bar. ccx solves the homogeneous state to its Newton tolerance; the
      // card's numbers are written in full (shortest round-trip), so what remains is ccx's
      // residual tolerance (measured <= 3.4e-7). C01 written 1 % high fails it (0.86-0.92 %).
      CHECK(m.max_P_err < 0.005);
      // J - 1 carries D1: 2 % (measured <= 3.4e-5); D1 doubled moves it 93-99 %.
      CHECK(m.max_J_err < 0.02);
    }
  }
}

// The exported card of a rubber with Prony terms (models/prony.hpp): CalculiX 2.20 has no
// *VISCOELASTIC (docs/cards.md). On one C3D8 unit cube stretched to 1.2 in 0.1 ms and held to
// 100 ms in a *VISCO step, ccx warns that the *VISCOELASTIC card "cannot be interpreted" and the
// force stays the instantaneous elastic one, where calib's law (models::viscoelastic_compressible,
// the same constants and terms) has relaxed by a quarter. The day ccx reads the block, this test
// fails and becomes the relaxation comparison of calib's law with ccx.
TEST_CASE("exported Prony card: CalculiX 2.20 skips *VISCOELASTIC, runs the instantaneous law",
          "[calculix][cards][prony]") {
  const auto exe = cx::find_ccx();
  if (!exe) {
    if (std::getenv("CALIB_REQUIRE_CCX"))
      FAIL("ccx not found on PATH (or $CALIB_CCX) and CALIB_REQUIRE_CCX is set");
    std::printf("CALIB_SKIP: CalculiX ccx is not installed; Prony card check not run\n");
    return;
  }
  CardSet s;
  s.tyre.form = calib::models::RubberForm::split;
  s.tyre.A1 = 0.5;
  s.tyre.A2 = 4.2;
  s.tyre.nu = 0.495;
  s.tyre.prony_terms = 2;
  s.tyre.prony_g1 = 0.25;
  s.tyre.prony_g2 = 0.15;
  s.tyre.prony_tau1_ms = 0.5;
  s.tyre.prony_tau2_ms = 1000.0;
  s.rubber_density = 1e-3;
  s.cords = false;
  s.title = "ccx Prony check";
  std::string cards = calib::io::abaqus_inp(s);
  REQUIRE(cards.find("*VISCOELASTIC, TIME=PRONY\n") != std::string::npos);
  cards = cards.substr(cards.find("*MATERIAL, NAME=RUBBER"));
  // Unit cube, symmetry planes x = 0, y = 0, z = 0, face x = 1 displaced by 0.2 along a ramp of
  // 0.1 ms, then held (times in ms, the card's unit).
  const std::string deck =
      "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n"
      "8,0,1,1\n*ELEMENT,TYPE=C3D8,ELSET=E\n1,1,2,3,4,5,6,7,8\n"
      "*NSET,NSET=X0\n1,4,5,8\n*NSET,NSET=Y0\n1,2,5,6\n*NSET,NSET=Z0\n1,2,3,4\n"
      "*NSET,NSET=X1\n2,3,6,7\n" +
      cards +
      "*SOLID SECTION,ELSET=E,MATERIAL=RUBBER\n"
      "*AMPLITUDE,NAME=RAMP\n0,0,0.1,1,100,1\n"
      "*STEP,NLGEOM,INC=1000\n*VISCO,CETOL=1e-3\n0.01,100,1e-6,1\n"
      "*BOUNDARY\nX0,1,1\nY0,2,2\nZ0,3,3\n*BOUNDARY,AMPLITUDE=RAMP\nX1,1,1,0.2\n"
      "*NODE PRINT,NSET=X1,TOTALS=ONLY\nRF\n*END STEP\n";
  std::string tmpl = (fs::temp_directory_path() / "calib_prony_ccx_XXXXXX").string();
  REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
  const fs::path dir = tmpl;
  std::ofstream(dir / "job.inp") << deck;
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 '" + exe->string() +
                          "' -i job > job.log 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = slurp(dir / "job.log");
  const std::string dat = slurp(dir / "job.dat");
  fs::remove_all(dir);
  INFO("ccx log tail: " << log.substr(log.size() > 3000 ? log.size() - 3000 : 0));
  REQUIRE(status == 0);
  // ccx echoes the card image without blanks after its warning.
  const std::size_t warn = log.find("Card image cannot be inter");
  REQUIRE(warn != std::string::npos);
  CHECK(log.find("*VISCOELASTIC,TIME=PRONY", warn) != std::string::npos);
  const auto parsed = cx::parse_dat(dat);
  const auto& rf = parsed.reactions.at("X1");
  REQUIRE(rf.back().time == Approx(100.0));
  const double P_ccx = rf.back().value[0];  // unit reference area
  const auto law = calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  const double P_elastic =
      calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, law, 1.2).P;
  const auto ve = calib::models::viscoelastic_compressible(calib::models::Mode::uniaxial, law,
                                                           calib::models::prony_series(s.tyre),
                                                           {0.0, 0.1, 100.0}, {1.0, 1.2, 1.2}, 200);
  std::printf(
      "Prony card in ccx at 100 ms: P %.6g MPa; instantaneous elastic %.6g; calib's law "
      "%.6g (%.1f %% below)\n",
      P_ccx, P_elastic, ve.P.back(), 100.0 * (1.0 - ve.P.back() / P_ccx));
  // ccx's Newton tolerance on the homogeneous state (the test above: <= 3.4e-7): 0.5 %.
  CHECK(std::abs(P_ccx / P_elastic - 1.0) < 0.005);
  // calib's law relaxes g1 + g2 (1 - e^-0.1) = 26 % of the isochoric stress: far outside it.
  CHECK(ve.P.back() < 0.8 * P_ccx);
}
