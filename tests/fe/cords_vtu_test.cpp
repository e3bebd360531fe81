// VTU/PVD output (calib/fe/vtu.hpp): the files parse as well-formed VTK XML with the right
// counts, cell types, offsets and round-trip values; no temporary file is left behind.
#include "calib/fe/cable.hpp"
#include "calib/fe/mesh.hpp"
#include "calib/fe/vtu.hpp"
#include "tests/test_files.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <unistd.h>

using namespace calib::fe;
namespace fs = std::filesystem;

namespace {
// A minimal XML reader, independent of the writer: elements with attributes and text, checked
// for balanced nesting (throws on a mismatched or unclosed tag).
struct Element {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::string text;
  std::vector<Element> children;
  const Element* child(const std::string& t) const {
    for (const auto& c : children)
      if (c.tag == t) return &c;
    return nullptr;
  }
};

Element parse_xml(const std::string& s) {
  std::vector<Element> stack;
  stack.push_back({"#root", {}, {}, {}});
  std::size_t i = 0;
  const std::regex attr_re(R"re(([A-Za-z_:][-A-Za-z0-9_:.]*)\s*=\s*"([^"]*)")re");
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    if (lt == std::string::npos) {
      stack.back().text += s.substr(i);
      break;
    }
    stack.back().text += s.substr(i, lt - i);
    const std::size_t gt = s.find('>', lt);
    if (gt == std::string::npos) throw std::runtime_error("unterminated tag");
    std::string body = s.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (body.starts_with("?")) continue;  // declaration
    if (body.starts_with("/")) {
      const std::string name = body.substr(1);
      if (stack.size() < 2 || stack.back().tag != name)
        throw std::runtime_error("mismatched </" + name + ">");
      Element done = std::move(stack.back());
      stack.pop_back();
      stack.back().children.push_back(std::move(done));
      continue;
    }
    const bool self_closing = body.ends_with("/");
    if (self_closing) body.pop_back();
    Element e;
    const std::size_t sp = body.find_first_of(" \t\n");
    e.tag = body.substr(0, sp);
    if (sp != std::string::npos) {
      const std::string rest = body.substr(sp);
      for (auto it = std::sregex_iterator(rest.begin(), rest.end(), attr_re);
           it != std::sregex_iterator(); ++it)
        e.attr[(*it)[1]] = (*it)[2];
    }
    if (self_closing)
      stack.back().children.push_back(std::move(e));
    else
      stack.push_back(std::move(e));
  }
  if (stack.size() != 1) throw std::runtime_error("unclosed <" + stack.back().tag + ">");
  return stack.front();
}

std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

using calib::test::slurp;

const Element* array_named(const Element& parent, const std::string& name) {
  for (const auto& c : parent.children)
    if (c.tag == "DataArray" && c.attr.count("Name") && c.attr.at("Name") == name) return &c;
  return nullptr;
}
}  // namespace

TEST_CASE("VTU frames and PVD index parse with the right structure, counts and values",
          "[cords][vtu]") {
  const fs::path dir = fs::temp_directory_path() / ("calib_vtu_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);

  Nodes nodes;
  const auto blk = add_block(nodes, {.nx = 2, .ny = 1, .nz = 1, .lx = 5, .ly = 2.5, .lz = 2.5});
  const Index extra = nodes.add(1.0, 1.0, 1.0);  // an embedded-style cord node
  CableSet cords("cords", {250.0, 3.0}, 1e-3);
  cords.add(nodes, blk.node(0, 0, 0), blk.node(2, 1, 0));
  cords.add(nodes, blk.node(0, 0, 1), extra);
  cords.add(nodes, extra, blk.node(2, 1, 1));
  // Deform: stretch x by 10 %, give velocities, evaluate cord forces.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes.x[0][i] = 1.1 * nodes.X[0][i];
    nodes.v[0][i] = 0.1 * static_cast<double>(i);
    nodes.v[2][i] = 1.0 / 3.0;
  }
  EnergyIncrement de;
  cords.add_forces(nodes, 0.0, 1.0, de);
  std::vector<Index> conn;
  for (const auto& h : blk.hexes) conn.insert(conn.end(), h.begin(), h.end());

  PvdSeries series(dir, "block");
  VtuFrame frame(nodes);
  frame.add_hexes(conn);
  frame.set_hex_field(
      "stress", std::vector<std::array<double, 6>>{{1, 2, 3, 4, 5, 6}, {7, 8, 9, 10, 11, 12}});
  frame.set_hex_field("volume_ratio", std::vector<double>{0.99, 1.01});
  frame.add_cables(cords);
  frame.point_field("temperature", 1).values.assign(nodes.size(), 293.15);
  const auto f0 = series.add(0.0, frame);
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes.x[1][i] += 0.01;
  const auto f1 = series.add(0.125, frame);

  // No temporary files left; both frames and the index exist.
  for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().extension() != ".tmp");
  REQUIRE(fs::exists(f0));
  REQUIRE(fs::exists(f1));
  REQUIRE(fs::exists(series.pvd_path()));

  const Element doc = parse_xml(slurp(f1));
  const Element* vtk = doc.child("VTKFile");
  REQUIRE(vtk);
  CHECK(vtk->attr.at("type") == "UnstructuredGrid");
  const Element* piece =
      vtk->child("UnstructuredGrid") ? vtk->child("UnstructuredGrid")->child("Piece") : nullptr;
  REQUIRE(piece);
  const std::size_t np = nodes.size(), nc = 2 + 3;
  CHECK(piece->attr.at("NumberOfPoints") == std::to_string(np));
  CHECK(piece->attr.at("NumberOfCells") == std::to_string(nc));

  const Element* points = piece->child("Points");
  REQUIRE(points);
  const auto P = numbers(points->children.at(0).text);
  REQUIRE(P.size() == 3 * np);
  for (std::size_t i = 0; i < np; ++i) {
    CHECK(P[3 * i] == nodes.x[0][i]);  // shortest round-trip text: exact
    CHECK(P[3 * i + 1] == nodes.x[1][i]);
  }

  const Element* cells = piece->child("Cells");
  REQUIRE(cells);
  const auto c = numbers(array_named(*cells, "connectivity")->text);
  const auto off = numbers(array_named(*cells, "offsets")->text);
  const auto types = numbers(array_named(*cells, "types")->text);
  REQUIRE(c.size() == 8 * 2 + 2 * 3);
  REQUIRE(off.size() == nc);
  REQUIRE(types.size() == nc);
  CHECK(off == std::vector<double>{8, 16, 18, 20, 22});
  CHECK(types == std::vector<double>{12, 12, 3, 3, 3});
  for (int k = 0; k < 16; ++k) CHECK(c[k] == conn[k]);
  CHECK(c[16] == blk.node(0, 0, 0));
  CHECK(c[19] == extra);

  const Element* pd = piece->child("PointData");
  REQUIRE(pd);
  const auto u = numbers(array_named(*pd, "displacement")->text);
  const auto v = numbers(array_named(*pd, "velocity")->text);
  REQUIRE(u.size() == 3 * np);
  REQUIRE(v.size() == 3 * np);
  REQUIRE(numbers(array_named(*pd, "temperature")->text).size() == np);
  for (std::size_t i = 0; i < np; ++i) {
    CHECK(u[3 * i] == nodes.x[0][i] - nodes.X[0][i]);
    CHECK(u[3 * i + 1] == nodes.x[1][i] - nodes.X[1][i]);
    CHECK(v[3 * i + 2] == 1.0 / 3.0);
  }

  const Element* cd = piece->child("CellData");
  REQUIRE(cd);
  const auto* s = array_named(*cd, "stress");
  REQUIRE(s);
  CHECK(s->attr.at("NumberOfComponents") == "6");
  const auto sv = numbers(s->text);
  REQUIRE(sv.size() == 6 * nc);
  CHECK(sv[0] == 1.0);
  CHECK(sv[11] == 12.0);
  // The first cord lies in the z = 0 plane: its stress is (F/CA) n (x) n with n in xy.
  const double F0 = cords.force(0);
  REQUIRE(F0 > 0.0);
  CHECK(sv[12] + sv[13] + sv[14] == Approx(F0 / 3.0).epsilon(1e-12));  // trace = axial stress
  CHECK(sv[14] == 0.0);
  const auto cf = numbers(array_named(*cd, "cord_force")->text);
  REQUIRE(cf.size() == nc);
  CHECK(cf[0] == 0.0);  // hexes carry no cord force
  CHECK(cf[2] == cords.force(0));
  CHECK(cf[4] == cords.force(2));
  CHECK(numbers(array_named(*cd, "volume_ratio")->text) ==
        std::vector<double>{0.99, 1.01, 0, 0, 0});
  REQUIRE(array_named(*cd, "strain"));
  CHECK(numbers(array_named(*cd, "strain")->text).size() == 6 * nc);

  // PVD: a collection of both frames with their times, referring to files that exist.
  const Element pvd = parse_xml(slurp(series.pvd_path()));
  const Element* coll = pvd.child("VTKFile") ? pvd.child("VTKFile")->child("Collection") : nullptr;
  REQUIRE(coll);
  REQUIRE(coll->children.size() == 2);
  CHECK(coll->children[0].attr.at("timestep") == "0");
  CHECK(coll->children[1].attr.at("timestep") == "0.125");
  for (const auto& ds : coll->children) CHECK(fs::exists(dir / ds.attr.at("file")));
  // The reader rejects a broken file (so the checks above can fail).
  CHECK_THROWS(parse_xml("<VTKFile><Piece></VTKFile>"));
  fs::remove_all(dir);
}
