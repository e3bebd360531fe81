// Deck writer, job.dat parser and runner error paths of specimens/calculix.hpp. No ccx needed:
// the runner's failure modes are exercised with small stand-in executables (shell scripts)
// that behave like a failing ccx.
#include "specimens/calculix.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

using namespace calib;
namespace cx = calib::specimens::calculix;
namespace fs = std::filesystem;

namespace {

cx::Deck one_element_deck() {
  fe::Nodes nodes;
  const auto blk = fe::add_block(nodes, {.nx = 1, .ny = 1, .nz = 1, .lx = 2, .ly = 3, .lz = 4});
  cx::Deck d;
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.law = models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  d.node_sets = {{"BASE", blk.face(fe::Face::zmin)}, {"TOP", blk.face(fe::Face::zmax)}};
  d.fixed = {{"BASE", 1, 3}};
  d.prescribed = {{"TOP", 3, -1.25}};
  d.reaction_output = {"TOP"};
  return d;
}

std::vector<std::string> lines_after(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string l;
  std::vector<std::string> out;
  bool on = false;
  while (std::getline(in, l)) {
    if (on) {
      if (!l.empty() && l[0] == '*') break;
      out.push_back(l);
    }
    if (l.rfind(key, 0) == 0) on = true;
  }
  return out;
}

struct TempDir {
  fs::path p;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "calib-ccx-test-XXXXXX").string();
    REQUIRE(::mkdtemp(t.data()) != nullptr);
    p = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
};

fs::path script(const fs::path& dir, const std::string& name, const std::string& body) {
  const fs::path f = dir / name;
  std::ofstream(f) << "#!/bin/sh\n" << body;
  fs::permissions(f, fs::perms::owner_all);
  return f;
}

}  // namespace

TEST_CASE("deck: nodes, C3D8 connectivity in LS-DYNA order, sets, material, step", "[calculix][deck]") {
  const cx::Deck d = one_element_deck();
  // LS-DYNA order of the block hex (mesh.hpp) is ccx's C3D8 order: 1-4 counter-clockwise on the
  // bottom face seen from +z, 5-8 above 1-4 (CalculiX manual, "Eight-node brick element").
  const auto& h = d.hexes[0];
  const std::array<std::array<double, 3>, 8> expected{{{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0},
                                                       {0, 0, 4}, {2, 0, 4}, {2, 3, 4}, {0, 3, 4}}};
  for (int a = 0; a < 8; ++a) CHECK(d.coordinates[h[a]] == expected[a]);

  const std::string t = cx::deck_text(d);
  CHECK(t.find("*ELEMENT, TYPE=C3D8I, ELSET=EALL\n") != std::string::npos);
  const auto conn = lines_after(t, "*ELEMENT");
  REQUIRE(conn.size() == 1);
  std::string want = "1";
  for (auto n : h) want += ", " + std::to_string(n + 1);
  CHECK(conn[0] == want);
  const auto node_lines = lines_after(t, "*NODE, NSET=NALL");
  REQUIRE(node_lines.size() == 8);
  CHECK(node_lines[h[6]] == std::to_string(h[6] + 1) + ", 2., 3., 4.");
  // D1 = 3 (1 - 2 nu) / (mu0 (1 + nu)) (formulations.md 1.5): 2.1348e-3 for the paper set.
  CHECK(d.law.D1 == Approx(3.0 * 0.01 / (9.4 * 1.495)).epsilon(1e-14));
  const auto hyper = lines_after(t, "*HYPERELASTIC, MOONEY-RIVLIN");
  REQUIRE(hyper.size() == 1);
  double c10 = 0, c01 = 0, d1 = 0;
  REQUIRE(std::sscanf(hyper[0].c_str(), "%lf, %lf, %lf", &c10, &c01, &d1) == 3);
  CHECK(c10 == 0.5);
  CHECK(c01 == 4.2);
  CHECK(d1 == d.law.D1);  // shortest round-trip text: bit-identical
  CHECK(lines_after(t, "*DENSITY") == std::vector<std::string>{"0.00102"});
  CHECK(t.find("*STEP, NLGEOM, INC=1000\n*STATIC\n0.05, 1., 1e-06, 0.05\n") != std::string::npos);
  CHECK(lines_after(t, "*BOUNDARY") == std::vector<std::string>{"BASE, 1, 3, 0.", "TOP, 3, 3, -1.25"});
  CHECK(lines_after(t, "*NODE PRINT, NSET=TOP, TOTALS=ONLY") == std::vector<std::string>{"RF"});
  CHECK(t.substr(t.size() - 10) == "*END STEP\n");
}

TEST_CASE("deck: node sets are written 8 ids a line (ccx reads at most 16)", "[calculix][deck]") {
  cx::Deck d = one_element_deck();
  fe::Nodes nodes;
  const auto blk = fe::add_block(nodes, {.nx = 4, .ny = 4, .nz = 1});
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.node_sets = {{"BASE", blk.face(fe::Face::zmin)}, {"TOP", blk.face(fe::Face::zmax)}};
  const auto l = lines_after(cx::deck_text(d), "*NSET, NSET=TOP");
  REQUIRE(l.size() == 4);  // 25 ids
  int count = 0;
  for (const auto& s : l) {
    const int n = static_cast<int>(std::count(s.begin(), s.end(), ',')) + 1;
    CHECK(n <= 8);
    count += n;
  }
  CHECK(count == 25);
  CHECK(l[0].rfind(std::to_string(blk.face(fe::Face::zmax)[0] + 1) + ",", 0) == 0);
}

TEST_CASE("deck: invalid descriptions are refused before anything is written", "[calculix][deck]") {
  auto bad = [](auto edit) {
    cx::Deck d = one_element_deck();
    edit(d);
    return d;
  };
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.fixed[0].nset = "NOPE"; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.reaction_output = {"NOPE"}; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].name = "base"; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[1].name = "BASE"; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].nodes.clear(); })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].nodes.push_back(8); })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.hexes[0][3] = -1; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.prescribed[0].dof = 4; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.fixed[0].first_dof = 3, d.fixed[0].last_dof = 1; })), cx::DeckError);
  // D1 = 0 would silently become ccx's own default (nu = 0.475, manual "Hyperelastic ... materials").
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.law.D1 = 0.0; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.increments.maximum = 0.01; })), cx::DeckError);
  CHECK_NOTHROW(cx::deck_text(one_element_deck()));
}

TEST_CASE("deck: write_deck is atomic and validates first", "[calculix][deck]") {
  TempDir tmp;
  const fs::path f = tmp.p / "sub" / "job.inp";
  cx::write_deck(f, one_element_deck());
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == cx::deck_text(one_element_deck()));
  cx::Deck bad = one_element_deck();
  bad.fixed[0].nset = "NOPE";
  CHECK_THROWS_AS(cx::write_deck(f, bad), cx::DeckError);
  std::ifstream again(f);
  std::stringstream s2;
  s2 << again.rdbuf();
  CHECK(s2.str() == ss.str());  // the old deck is untouched
}

TEST_CASE("dat: reaction totals and nodal displacements per increment are parsed", "[calculix][dat]") {
  // Verbatim layout of ccx 2.20 *NODE PRINT output (job.dat).
  const std::string dat =
      "\n"
      " total force (fx,fy,fz) for set XMAX and time  0.1000000E+00\n"
      "\n"
      "        2.355131E+00  3.491412E-16 -2.814396E-16\n"
      "\n"
      " displacements (vx,vy,vz) for set CORNER and time  0.1000000E+00\n"
      "\n"
      "         7  1.000000E-01 -4.609849E-02 -4.609849E-02\n"
      "\n"
      " total force (fx,fy,fz) for set XMAX and time  0.1000000E+01\n"
      "\n"
      "        9.068603E+00 -9.222664E-17  1.527504E-16\n"
      "\n"
      " displacements (vx,vy,vz) for set CORNER and time  0.1000000E+01\n"
      "\n"
      "         7  1.000000E+00 -2.747473E-01 -2.747473E-01\n"
      "         8  1.000000E+00  0.000000E+00 -2.747473E-01\n";
  const cx::DatResults r = cx::parse_dat(dat);
  REQUIRE(r.reactions.at("XMAX").size() == 2);
  CHECK(r.reactions.at("XMAX")[0].time == 0.1);
  CHECK(r.reactions.at("XMAX")[1].value[0] == 9.068603);
  CHECK(r.reactions.at("XMAX")[1].value[2] == 1.527504e-16);
  REQUIRE(r.displacements.at("CORNER").at(7).size() == 2);
  CHECK(r.displacements.at("CORNER").at(7)[1].value[1] == -0.2747473);
  CHECK(r.displacements.at("CORNER").at(8).size() == 1);
  CHECK_THROWS(cx::parse_dat(" total force (fx,fy,fz) for set XMAX and time  0.1E+00\n\n 1.0 2.0\n"));
  CHECK_THROWS(cx::parse_dat(" total force (fx,fy,fz) for set XMAX and time  abc\n\n 1.0 2.0 3.0\n"));
}

TEST_CASE("run: missing, failing, stopping and hanging ccx give clear errors", "[calculix][runner]") {
  TempDir tmp;
  const cx::Deck d = one_element_deck();
  SECTION("missing executable") {
    try {
      cx::run(d, {.ccx = tmp.p / "no-such-ccx"});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("not found") && Catch::Contains("calculix-ccx"));
    }
  }
  SECTION("*ERROR in the log although the exit status is 0 (ccx 2.20 does that)") {
    const auto exe = script(tmp.p, "ccx", "echo 'reading deck'\necho ' *ERROR reading *ELEMENT: C3D8H is an unknown element type'\nexit 0\n");
    try {
      cx::run(d, {.ccx = exe});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("*ERROR") && Catch::Contains("C3D8H is an unknown element type"));
    }
  }
  SECTION("non-zero exit, and the environment and arguments ccx sees") {
    const auto exe = script(tmp.p, "ccx", "echo \"args $* threads $OMP_NUM_THREADS\"; test -f job.inp && echo has-deck; exit 3\n");
    try {
      cx::run(d, {.ccx = exe, .threads = 3});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("status 3") && Catch::Contains("args -i job threads 3") && Catch::Contains("has-deck"));
    }
  }
  SECTION("the step did not reach its end") {
    const auto exe = script(tmp.p, "ccx",
                            "printf ' total force (fx,fy,fz) for set TOP and time  0.4000000E+00\\n\\n 1.0 2.0 3.0\\n' > job.dat\n");
    try {
      cx::run(d, {.ccx = exe});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("stopped at time 0.4"));
    }
  }
  SECTION("a complete run is parsed, and keep_dir keeps the files") {
    const auto exe = script(tmp.p, "ccx",
                            "printf ' total force (fx,fy,fz) for set TOP and time  0.1000000E+01\\n\\n 1.0 2.0 -3.5\\n' > job.dat\n");
    const cx::RunResult r = cx::run(d, {.ccx = exe, .keep_dir = tmp.p / "kept"});
    CHECK(r.final_time == 1.0);
    CHECK(r.reactions("TOP").at(0).value[2] == -3.5);
    CHECK(fs::exists(tmp.p / "kept" / "job.inp"));
    CHECK_THROWS_AS(r.reactions("NOPE"), cx::RunError);
  }
  SECTION("timeout kills ccx") {
    const auto exe = script(tmp.p, "ccx", "sleep 30\n");
    try {
      cx::run(d, {.ccx = exe, .timeout_seconds = 0.3});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("killed after"));
    }
  }
}
