// Deck writer, job.dat parser and runner error paths of decks/calculix.hpp. No ccx needed:
// the runner's failure modes are exercised with small stand-in executables (shell scripts)
// that behave like a failing ccx.
#include "decks/calculix.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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

TEST_CASE("deck: nodes, C3D8 connectivity in LS-DYNA order, sets, material, step",
          "[calculix][deck]") {
  const cx::Deck d = one_element_deck();
  // LS-DYNA order of the block hex (mesh.hpp) is ccx's C3D8 order: 1-4 counter-clockwise on the
  // bottom face seen from +z, 5-8 above 1-4 (CalculiX manual, "Eight-node brick element").
  const auto& h = d.hexes[0];
  const std::array<std::array<double, 3>, 8> expected{
      {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}, {0, 0, 4}, {2, 0, 4}, {2, 3, 4}, {0, 3, 4}}};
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
  // D1 = 3 (1 - 2 nu) / (mu0 (1 + nu)) (docs/theory.md 1.5): 2.1348e-3 for the paper set.
  CHECK(d.law.D1 == Approx(3.0 * 0.01 / (9.4 * 1.495)).epsilon(1e-14));
  const auto hyper = lines_after(t, "*HYPERELASTIC, MOONEY-RIVLIN");
  REQUIRE(hyper.size() == 1);
  double c10 = 0, c01 = 0, d1 = 0;
  REQUIRE(std::sscanf(hyper[0].c_str(), "%lf, %lf, %lf", &c10, &c01, &d1) == 3);
  CHECK(c10 == 0.5);
  CHECK(c01 == 4.2);
  // 13 significant digits (ccx reads 20 characters a field; calculix.cpp num() =
  // io::inp_number(x, 13)): D1 rounded to 13 digits, within half a unit of the 13th (relative
  // 5e-13).
  CHECK(hyper[0] == "0.5, 4.2, 0.002134775492777");
  CHECK(std::abs(d1 - d.law.D1) <= 5e-13 * d.law.D1);
  CHECK(lines_after(t, "*DENSITY") == std::vector<std::string>{"0.00102"});
  CHECK(t.find("*STEP, NLGEOM, INC=1000\n*STATIC\n0.05, 1., 1.e-06, 0.05\n") != std::string::npos);
  CHECK(lines_after(t, "*BOUNDARY") ==
        std::vector<std::string>{"BASE, 1, 3, 0.", "TOP, 3, 3, -1.25"});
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
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.reaction_output = {"NOPE"}; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].name = "base"; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[1].name = "BASE"; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].nodes.clear(); })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.node_sets[0].nodes.push_back(8); })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.hexes[0][3] = -1; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.prescribed[0].dof = 4; })), cx::DeckError);
  CHECK_THROWS_AS(
      cx::deck_text(bad([](cx::Deck& d) { d.fixed[0].first_dof = 3, d.fixed[0].last_dof = 1; })),
      cx::DeckError);
  // D1 = 0 would silently become ccx's own default (nu = 0.475, manual "Hyperelastic ...
  // materials").
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.law.D1 = 0.0; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.increments.maximum = 0.01; })),
                  cx::DeckError);
  CHECK_NOTHROW(cx::deck_text(one_element_deck()));
}

TEST_CASE("deck: exterior faces of a hex mesh in ccx face numbering", "[calculix][deck]") {
  fe::Nodes nodes;
  const auto one = fe::add_block(nodes, {.nx = 1, .ny = 1, .nz = 1});
  const auto f1 = cx::exterior_faces(one.hexes);
  REQUIRE(f1.size() == 6);
  for (int k = 0; k < 6; ++k) CHECK(f1[k] == std::pair<fe::Index, int>{0, k + 1});
  // Two hexes side by side in x: the shared face is S4 (2-6-7-3, x+) of the first and S6
  // (4-8-5-1, x-) of the second; both drop out.
  fe::Nodes n2;
  const auto two = fe::add_block(n2, {.nx = 2, .ny = 1, .nz = 1, .lx = 2});
  const auto f2 = cx::exterior_faces(two.hexes);
  REQUIRE(f2.size() == 10);
  CHECK(std::find(f2.begin(), f2.end(), std::pair<fe::Index, int>{0, 4}) == f2.end());
  CHECK(std::find(f2.begin(), f2.end(), std::pair<fe::Index, int>{1, 6}) == f2.end());
  CHECK(std::find(f2.begin(), f2.end(), std::pair<fe::Index, int>{0, 6}) != f2.end());
  // S1 is the bottom (z = 0) face, S2 the top, S3 y = 0, S5 y = ly of the block hex.
  const auto& h = one.hexes[0];
  for (int a : {0, 1, 2, 3}) CHECK(nodes.X[2][h[a]] == 0.0);
  for (int a : {4, 7, 6, 5}) CHECK(nodes.X[2][h[a]] == 1.0);
  for (int a : {0, 4, 5, 1}) CHECK(nodes.X[1][h[a]] == 0.0);
  for (int a : {1, 5, 6, 2}) CHECK(nodes.X[0][h[a]] == 1.0);
}

namespace {

// The one-element deck between two rigid platens, 2 x 2 faces each, with friction.
cx::Deck platen_deck() {
  cx::Deck d = one_element_deck();
  d.node_sets = {};
  d.fixed = {};
  d.prescribed = {};
  d.platens = {{.name = "PB",
                .z = 0.0,
                .facing = +1,
                .x0 = -1,
                .x1 = 3,
                .y0 = -1,
                .y1 = 4,
                .divisions = 2,
                .thickness = 0.5},
               {.name = "PT",
                .z = 4.0,
                .facing = -1,
                .x0 = -1,
                .x1 = 3,
                .y0 = -1,
                .y1 = 4,
                .divisions = 2,
                .thickness = 0.5,
                .displacement = -1.25}};
  d.contact = cx::Contact{.penalty = 1e5, .tension = 0.01, .friction = 0.778, .stick_slope = 1e4};
  d.reaction_output = {"PT", "PB"};
  return d;
}

std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  std::istringstream in(line);
  for (std::string tok; std::getline(in, tok, ',');) v.push_back(std::stod(tok));
  return v;
}

}  // namespace

TEST_CASE("deck: rigid platens, exterior slave surface, penalty contact with friction",
          "[calculix][deck]") {
  const cx::Deck d = platen_deck();
  const std::string t = cx::deck_text(d);
  // Platen nodes follow the 8 specimen nodes: 2 layers of 3 x 3, the bottom platen's top layer
  // (its contact face) at z = 0, the top platen's bottom layer at z = 4.
  const auto pb = lines_after(t, "*NODE, NSET=PB");
  const auto pt = lines_after(t, "*NODE, NSET=PT");
  REQUIRE(pb.size() == 18);
  REQUIRE(pt.size() == 18);
  CHECK(numbers(pb[0]) == std::vector<double>{9, -1, -1, -0.5});
  CHECK(numbers(pb[17]) == std::vector<double>{26, 3, 4, 0});
  CHECK(numbers(pt[0]) == std::vector<double>{27, -1, -1, 4});
  CHECK(numbers(pt[17]) == std::vector<double>{44, 3, 4, 4.5});
  // Platen elements (ids after the hex) in C3D8 order, lower layer first.
  const auto eb = lines_after(t, "*ELEMENT, TYPE=C3D8, ELSET=E_PB");
  REQUIRE(eb.size() == 4);
  CHECK(eb[0] == "2, 9, 10, 13, 12, 18, 19, 22, 21");
  CHECK(lines_after(t, "*ELEMENT, TYPE=C3D8, ELSET=E_PT").at(0).rfind("6, 27, 28, 31, 30,", 0) ==
        0);
  CHECK(lines_after(t, "*SOLID SECTION, ELSET=E_PT, MATERIAL=PLATEN").empty());
  CHECK(t.find("*MATERIAL, NAME=PLATEN\n*ELASTIC\n210000., 0.3\n") != std::string::npos);
  // Slave: the six faces of the one hex; masters: the top (S2) of PB, the bottom (S1) of PT.
  CHECK(lines_after(t, "*SURFACE, NAME=S_EXTERIOR, TYPE=ELEMENT") ==
        std::vector<std::string>{"1, S1", "1, S2", "1, S3", "1, S4", "1, S5", "1, S6"});
  CHECK(lines_after(t, "*SURFACE, NAME=M_PB, TYPE=ELEMENT") ==
        std::vector<std::string>{"2, S2", "3, S2", "4, S2", "5, S2"});
  CHECK(lines_after(t, "*SURFACE, NAME=M_PT, TYPE=ELEMENT") ==
        std::vector<std::string>{"6, S1", "7, S1", "8, S1", "9, S1"});
  const auto beh = lines_after(t, "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR");
  REQUIRE(beh.size() == 1);
  CHECK(numbers(beh[0]) == std::vector<double>{1e5, 0.01, 1e-3});
  const auto fr = lines_after(t, "*FRICTION");
  REQUIRE(fr.size() == 1);
  CHECK(numbers(fr[0]) == std::vector<double>{0.778, 1e4});
  CHECK(t.find("*SURFACE INTERACTION, NAME=PLATEN_CONTACT\n*SURFACE BEHAVIOR") !=
        std::string::npos);
  CHECK(t.find("*CONTACT PAIR, INTERACTION=PLATEN_CONTACT, TYPE=NODE TO SURFACE\nS_EXTERIOR, M_PB\n"
               "*CONTACT PAIR, INTERACTION=PLATEN_CONTACT, TYPE=NODE TO SURFACE\nS_EXTERIOR, "
               "M_PT\n*STEP") != std::string::npos);
  // Every platen node: x, y held, z prescribed (ramped).
  CHECK(lines_after(t, "*BOUNDARY") == std::vector<std::string>{"PB, 1, 2, 0.", "PB, 3, 3, 0.",
                                                                "PT, 1, 2, 0.", "PT, 3, 3, -1.25"});
  CHECK(lines_after(t, "*NODE PRINT, NSET=PT, TOTALS=ONLY") == std::vector<std::string>{"RF"});
  // Surface-to-surface: no sigma_inf, c0 on the LINEAR line; frictionless: no *FRICTION.
  cx::Deck s2s = d;
  s2s.contact->type = cx::Contact::Type::surface_to_surface;
  s2s.contact->friction = 0.0;
  const std::string t2 = cx::deck_text(s2s);
  CHECK(numbers(lines_after(t2, "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR").at(0)) ==
        std::vector<double>{1e5});
  CHECK(t2.find("*FRICTION") == std::string::npos);
  CHECK(t2.find("TYPE=SURFACE TO SURFACE\nS_EXTERIOR, M_PT") != std::string::npos);
  // No contact: platens alone, no surfaces.
  cx::Deck bare = d;
  bare.contact.reset();
  CHECK(cx::deck_text(bare).find("*SURFACE") == std::string::npos);
}

TEST_CASE("deck: symmetry planes hold their nodes in the normal DOF and are no contact slaves",
          "[calculix][deck]") {
  // A 2 x 2 x 1 block [0,2] x [0,2] x [0,1] standing for the quarter x >= 0, y >= 0 of a 4 x 4 x 1
  // block: planes x = 0 and y = 0.
  fe::Nodes nodes;
  const auto blk = fe::add_block(nodes, {.nx = 2, .ny = 2, .nz = 1, .lx = 2, .ly = 2, .lz = 1});
  cx::Deck d = platen_deck();
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.platens[1].z = 1.0;
  d.symmetry = {{.axis = 1, .coordinate = 0.0}, {.axis = 2, .coordinate = 0.0}};
  const std::string t = cx::deck_text(d);
  // The plane's nodes (1-based ids), 3 x 2 on each: calib's block numbers i + 3 (j + 3 k).
  CHECK(cx::nodes_on(d.symmetry[0], d.coordinates) == fe::NodeSet{0, 3, 6, 9, 12, 15});
  CHECK(lines_after(t, "*NSET, NSET=SYM_1") == std::vector<std::string>{"1,4,7,10,13,16"});
  CHECK(lines_after(t, "*NSET, NSET=SYM_2") == std::vector<std::string>{"1,2,3,10,11,12"});
  const auto bc = lines_after(t, "*BOUNDARY");
  CHECK(std::count(bc.begin(), bc.end(), "SYM_1, 1, 1, 0.") == 1);
  CHECK(std::count(bc.begin(), bc.end(), "SYM_2, 2, 2, 0.") == 1);
  // Slaves: of the 4 hexes' 16 exterior faces the 4 in the planes are gone (S6 = 4-8-5-1 is
  // the x = 0 face of hexes 1 and 3, S3 = 1-5-6-2 the y = 0 face of hexes 1 and 2).
  const auto slaves = lines_after(t, "*SURFACE, NAME=S_EXTERIOR, TYPE=ELEMENT");
  CHECK(cx::exterior_faces(d.hexes).size() == 16);
  CHECK(slaves.size() == 12);
  for (const char* gone : {"1, S6", "3, S6", "1, S3", "2, S3"})
    CHECK(std::find(slaves.begin(), slaves.end(), gone) == slaves.end());
  CHECK(std::find(slaves.begin(), slaves.end(), "2, S4") != slaves.end());  // x = 2: a free face
  // Refused: a bad axis, a plane with no node, a user set named like a generated one.
  auto bad = [&](auto edit) {
    cx::Deck b = d;
    edit(b);
    return b;
  };
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& b) { b.symmetry[0].axis = 0; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& b) { b.symmetry[0].tolerance = 0.0; })),
                  cx::DeckError);
  CHECK_THROWS_WITH(
      cx::deck_text(bad([](cx::Deck& b) { b.symmetry[1].coordinate = 0.5; })),
      Catch::Contains("symmetry plane 2 (y = 0.5") && Catch::Contains("holds no node"));
  CHECK_THROWS_WITH(cx::deck_text(bad([&](cx::Deck& b) {
                      b.node_sets = {{"SYM_1", blk.face(fe::Face::zmax)}};
                    })),
                    Catch::Contains("'SYM_1' is reserved"));
}

TEST_CASE("deck: invalid platens and contact are refused", "[calculix][deck]") {
  auto bad = [](auto edit) {
    cx::Deck d = platen_deck();
    edit(d);
    return d;
  };
  CHECK_NOTHROW(cx::deck_text(platen_deck()));
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[1].name = "PB"; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[0].name = "pb"; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) {
                    d.node_sets = {{"PB", {0}}};
                  })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) {
                    d.node_sets = {{"E_PB", {0}}};
                  })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) {
                    d.node_sets = {{"S_EXTERIOR", {0}}};
                  })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[0].facing = 0; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[0].x1 = d.platens[0].x0; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[0].divisions = 0; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[0].thickness = 0.0; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.platens[1].displacement = NAN; })),
                  cx::DeckError);
  CHECK_THROWS_AS(
      cx::deck_text(bad([](cx::Deck& d) { d.platens.clear(), d.reaction_output.clear(); })),
      cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.contact->penalty = 0.0; })), cx::DeckError);
  // ccx would silently put its own value in place of a zero tension at large clearances.
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.contact->tension = 0.0; })), cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.contact->friction = -0.1; })),
                  cx::DeckError);
  CHECK_THROWS_AS(cx::deck_text(bad([](cx::Deck& d) { d.contact->stick_slope = 0.0; })),
                  cx::DeckError);
  CHECK_NOTHROW(cx::deck_text(
      bad([](cx::Deck& d) { d.contact->friction = 0.0, d.contact->stick_slope = 0.0; })));
  CHECK_NOTHROW(cx::deck_text(bad([](cx::Deck& d) {
    d.contact->type = cx::Contact::Type::surface_to_surface, d.contact->tension = 0.0;
  })));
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

TEST_CASE("dat: reaction totals and nodal displacements per increment are parsed",
          "[calculix][dat]") {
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
  CHECK_THROWS(
      cx::parse_dat(" total force (fx,fy,fz) for set XMAX and time  0.1E+00\n\n 1.0 2.0\n"));
  CHECK_THROWS(
      cx::parse_dat(" total force (fx,fy,fz) for set XMAX and time  abc\n\n 1.0 2.0 3.0\n"));
}

TEST_CASE("dat: set forces put back what the ties pass to their hosts (RF of TIED_RF)",
          "[calculix][dat]") {
  // One hex; node 8 tied to the four xmax nodes (1, 2, 5, 6 in calib's numbering: xmax face of
  // the unit block) with weights 0.1, 0.2, 0.3, 0.4, and node 9 to xmin node 0 and xmax node 1
  // half and half. XMAX's force = its RF total + 1.0 RF_8 + 0.5 RF_9; XMIN's = total + 0.5 RF_9.
  fe::Nodes nodes;
  const auto blk =
      fe::add_block(nodes, {.nx = 1, .ny = 1, .nz = 1, .lx = 1.0, .ly = 1.0, .lz = 1.0});
  const fe::NodeSet xmax = blk.face(fe::Face::xmax), xmin = blk.face(fe::Face::xmin);
  REQUIRE(xmax.size() == 4);
  const fe::Index b8 = nodes.add(1.0, 0.5, 0.5), b9 = nodes.add(0.5, 0.0, 0.0);
  cx::Deck d;
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.springs = {{"CORD", {{b8, b9}}, 10.0}};
  d.ties = {{b8, {{xmax[0], 0.1}, {xmax[1], 0.2}, {xmax[2], 0.3}, {xmax[3], 0.4}}},
            {b9, {{xmin[0], 0.5}, {xmax[0], 0.5}}}};
  d.node_sets = {{"XMAX", xmax}, {"XMIN", xmin}};
  d.fixed = {{"XMIN", 1, 3}};
  d.prescribed = {{"XMAX", 1, 0.1}};
  d.reaction_output = {"XMAX", "XMIN"};
  const std::string text = cx::deck_text(d);
  CHECK(lines_after(text, "*NSET, NSET=TIED_RF") ==
        std::vector<std::string>{std::to_string(b8 + 1) + "," + std::to_string(b9 + 1)});
  const std::string id8 = std::to_string(b8 + 1), id9 = std::to_string(b9 + 1);
  const std::string dat =
      " total force (fx,fy,fz) for set XMAX and time  0.1000000E+01\n\n  1.000000E+01  "
      "0.000000E+00  0.000000E+00\n\n"
      " total force (fx,fy,fz) for set XMIN and time  0.1000000E+01\n\n -1.000000E+01  "
      "0.000000E+00  0.000000E+00\n\n"
      " forces (fx,fy,fz) for set TIED_RF and time  0.1000000E+01\n\n"
      "  " +
      id8 +
      "  4.000000E+00  1.000000E+00  0.000000E+00\n"
      "  " +
      id9 + " -4.000000E+00 -1.000000E+00  0.000000E+00\n";
  const cx::DatResults r = cx::parse_dat(dat);
  REQUIRE(r.forces.at("TIED_RF").at(b8 + 1).size() == 1);
  const auto f = cx::set_forces(d, r);
  CHECK(f.at("XMAX")[0].value[0] == Approx(10.0 + 4.0 - 0.5 * 4.0));
  CHECK(f.at("XMAX")[0].value[1] == Approx(1.0 - 0.5));
  CHECK(f.at("XMIN")[0].value[0] == Approx(-10.0 - 0.5 * 4.0));
  // A missing tied node's RF is an error, not a silent zero.
  cx::DatResults short_dat = r;
  short_dat.forces.at("TIED_RF").erase(b9 + 1);
  CHECK_THROWS_AS(cx::set_forces(d, short_dat), cx::RunError);
  // Without ties the totals pass through unchanged and no TIED_RF is written.
  d.ties.clear();
  CHECK(cx::deck_text(d).find("TIED_RF") == std::string::npos);
  CHECK(cx::set_forces(d, r).at("XMAX")[0].value[0] == 10.0);
}

TEST_CASE("run: missing, failing, stopping and hanging ccx give clear errors",
          "[calculix][runner]") {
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
    const auto exe = script(tmp.p, "ccx",
                            "echo 'reading deck'\necho ' *ERROR reading *ELEMENT: C3D8H is an "
                            "unknown element type'\nexit 0\n");
    try {
      cx::run(d, {.ccx = exe});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(),
                 Catch::Contains("*ERROR") && Catch::Contains("C3D8H is an unknown element type"));
    }
  }
  SECTION("non-zero exit, and the environment and arguments ccx sees") {
    const auto exe = script(
        tmp.p, "ccx",
        "echo \"args $* threads $OMP_NUM_THREADS\"; test -f job.inp && echo has-deck; exit 3\n");
    try {
      cx::run(d, {.ccx = exe, .threads = 3});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("status 3") &&
                               Catch::Contains("args -i job threads 3") &&
                               Catch::Contains("has-deck"));
    }
  }
  SECTION("the step did not reach its end") {
    const auto exe = script(tmp.p, "ccx",
                            "printf ' total force (fx,fy,fz) for set TOP and time  "
                            "0.4000000E+00\\n\\n 1.0 2.0 3.0\\n' > job.dat\n");
    try {
      cx::run(d, {.ccx = exe});
      FAIL("no error");
    } catch (const cx::RunError& e) {
      CHECK_THAT(e.what(), Catch::Contains("stopped at time 0.4"));
    }
  }
  SECTION("accept_incomplete: an early stop with totals is returned, not thrown") {
    // What ccx 2.20 does when contact stops converging: *ERROR, exit 201, partial job.dat.
    const auto exe = script(tmp.p, "ccx",
                            "printf ' total force (fx,fy,fz) for set TOP and time  "
                            "0.4000000E+00\\n\\n 1.0 2.0 3.0\\n' > job.dat\n"
                            "echo ' *ERROR: increment size smaller than minimum'\nexit 201\n");
    CHECK_THROWS_AS(cx::run(d, {.ccx = exe}), cx::RunError);
    const cx::RunResult r = cx::run(d, {.ccx = exe, .accept_incomplete = true});
    CHECK_FALSE(r.completed);
    CHECK(r.final_time == 0.4);
    CHECK(r.reactions("TOP").at(0).value[2] == 3.0);
    // Without any totals it still throws.
    const auto none = script(tmp.p, "ccx2", "echo ' *ERROR reading *ELEMENT'\nexit 201\n");
    CHECK_THROWS_AS(cx::run(d, {.ccx = none, .accept_incomplete = true}), cx::RunError);
  }
  SECTION("a complete run is parsed, and keep_dir keeps the files") {
    const auto exe = script(tmp.p, "ccx",
                            "printf ' total force (fx,fy,fz) for set TOP and time  "
                            "0.1000000E+01\\n\\n 1.0 2.0 -3.5\\n' > job.dat\n");
    const cx::RunResult r = cx::run(d, {.ccx = exe, .keep_dir = tmp.p / "kept"});
    CHECK(r.final_time == 1.0);
    CHECK(r.completed);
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
