// See calculix.hpp: the deck writer (validation, the .inp text) and the reaction totals with
// the ties' corrections; the ccx runner and the job.dat reader are in calculix_run.cpp.
#include "decks/calculix.hpp"

#include "calib/io/abaqus_cards.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/inp_number.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace calib::specimens::calculix {
namespace {

namespace fs = std::filesystem;

// Set names go verbatim into *NSET, *BOUNDARY and *NODE PRINT lines and come back upper case
// in job.dat: restrict them so that the round trip is the identity.
bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 80 || !std::isupper(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isupper(static_cast<unsigned char>(c)) ||
           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

// ccx reads every real data field from at most 20 characters (Fortran '(f20.0)' on the first
// 20 characters of the field: nodes.f for *NODE, equations.f for *EQUATION, springs.f for
// *SPRING, ...): a longer field is cut, and a cut exponent ("1.1267239964212556E-" of
// "...E-15") stops ccx. Thirteen significant digits in %g form take at most 20 characters
// ("-1.234567890123e-100"), a relative rounding of at most 5e-13, far below any tolerance of
// the cross-check; io::inp_number gives every real its decimal point, which *SPRING needs.
constexpr int kSignificantDigits = 13;
static_assert(kSignificantDigits + 7 <= static_cast<int>(field_width),
              "sign, point, E-100 and the digits fit one field");

std::string num(double x) { return io::inp_number(x, kSignificantDigits); }

// Coordinates: a value within 1e-12 of the deck's largest coordinate magnitude from zero is
// round-off of a zero (e.g. 1.1e-15 mm for a node on x = 0 interpolated along a cord) and is
// written as 0.
double clean(double x, double scale) { return std::abs(x) < 1e-12 * scale ? 0.0 : x; }

// Name of the set of tied nodes whose own RF set_forces() needs (see calculix.hpp).
constexpr const char* kTiedRfSet = "TIED_RF";

using SetNames = std::set<std::string>;

// Nodes, hexes, coordinates, rubber constants and density.
void validate_mesh(const Deck& d) {
  const auto nn = static_cast<fe::Index>(d.coordinates.size());
  if (nn == 0) throw DeckError("calculix deck: no nodes");
  if (d.hexes.empty()) throw DeckError("calculix deck: no elements");
  for (std::size_t e = 0; e < d.hexes.size(); ++e)
    for (fe::Index n : d.hexes[e])
      if (n < 0 || n >= nn)
        throw DeckError("calculix deck: element " + std::to_string(e) + " references node " +
                        std::to_string(n) + " of " + std::to_string(nn));
  for (const auto& c : d.coordinates)
    for (double x : c)
      if (!std::isfinite(x)) throw DeckError("calculix deck: non-finite coordinate");
  if (d.yeoh) {
    if (!(d.yeoh->C10 > 0.0) || !(d.yeoh->D1 > 0.0) || !std::isfinite(d.yeoh->C20) ||
        !std::isfinite(d.yeoh->C30))
      throw DeckError(
          "calculix deck: Yeoh needs C10 > 0, D1 > 0 and finite C20, C30 (ccx replaces D1 = 0 by "
          "its own nu = 0.475)");
  } else if (!(d.law.C10 + d.law.C01 > 0.0) || !(d.law.D1 > 0.0)) {
    throw DeckError(
        "calculix deck: need C10 + C01 > 0 and D1 > 0 (ccx replaces D1 = 0 by its own nu = 0.475)");
  }
  if (!(d.density > 0.0)) throw DeckError("calculix deck: density must be positive");
}

// The node sets: valid, distinct, non-empty names of model nodes. Returns their names.
SetNames validate_node_sets(const Deck& d) {
  const auto nn = static_cast<fe::Index>(d.coordinates.size());
  SetNames names;
  for (const auto& s : d.node_sets) {
    if (!valid_name(s.name))
      throw DeckError("calculix deck: set name '" + s.name + "': use [A-Z][A-Z0-9_]*");
    if (!names.insert(s.name).second)
      throw DeckError("calculix deck: set '" + s.name + "' defined twice");
    if (s.nodes.empty()) throw DeckError("calculix deck: set '" + s.name + "' is empty");
    for (fe::Index n : s.nodes)
      if (n < 0 || n >= nn)
        throw DeckError("calculix deck: set '" + s.name + "' has node " + std::to_string(n) +
                        " out of range");
  }
  return names;
}

void need_set(const SetNames& names, const std::string& n, const char* where) {
  if (!names.count(n))
    throw DeckError(std::string("calculix deck: ") + where + " uses undefined set '" + n + "'");
}

// Fixed and prescribed DOFs: of defined sets, DOFs 1..3, finite values.
void validate_boundary(const Deck& d, const SetNames& names) {
  auto dof_ok = [](int d) { return d >= 1 && d <= 3; };
  for (const auto& f : d.fixed) {
    need_set(names, f.nset, "*BOUNDARY (fixed)");
    if (!dof_ok(f.first_dof) || !dof_ok(f.last_dof) || f.first_dof > f.last_dof)
      throw DeckError("calculix deck: fixed DOF range " + std::to_string(f.first_dof) + ".." +
                      std::to_string(f.last_dof));
  }
  for (const auto& p : d.prescribed) {
    need_set(names, p.nset, "*BOUNDARY (prescribed)");
    if (!dof_ok(p.dof)) throw DeckError("calculix deck: prescribed DOF " + std::to_string(p.dof));
    if (!std::isfinite(p.value))
      throw DeckError("calculix deck: non-finite prescribed displacement");
  }
}

// Spring groups: their element set names join `names`.
void validate_springs(const Deck& d, SetNames& names) {
  const auto nn = static_cast<fe::Index>(d.coordinates.size());
  for (const auto& g : d.springs) {
    if (!valid_name(g.elset) || names.count(g.elset))
      throw DeckError("calculix deck: spring set name '" + g.elset +
                      "': use [A-Z][A-Z0-9_]*, distinct from the node sets");
    names.insert(g.elset);
    if (g.ends.empty()) throw DeckError("calculix deck: spring set '" + g.elset + "' is empty");
    if (!(g.stiffness > 0.0) || !std::isfinite(g.stiffness) || !(g.reach > 0.0))
      throw DeckError("calculix deck: spring set '" + g.elset +
                      "' needs stiffness > 0 and reach > 0");
    for (const auto& e : g.ends)
      for (fe::Index n : e)
        if (n < 0 || n >= nn)
          throw DeckError("calculix deck: spring set '" + g.elset + "' has node " +
                          std::to_string(n) + " out of range");
  }
}

// Ties: each node tied once to other nodes with finite weights summing to 1, and no tied node
// in a constrained set.
void validate_ties(const Deck& d) {
  const auto nn = static_cast<fe::Index>(d.coordinates.size());
  std::set<fe::Index> tied;
  for (const auto& t : d.ties) {
    if (t.node < 0 || t.node >= nn || !tied.insert(t.node).second)
      throw DeckError("calculix deck: tied node " + std::to_string(t.node) +
                      " out of range or tied twice");
    double sum = 0.0;
    for (const auto& [n, w] : t.terms) {
      if (n < 0 || n >= nn || n == t.node || !std::isfinite(w))
        throw DeckError("calculix deck: tie of node " + std::to_string(t.node) +
                        " has a bad term (node " + std::to_string(n) + ")");
      sum += w;
    }
    if (t.terms.empty() || std::abs(sum - 1.0) > 1e-9)
      throw DeckError("calculix deck: tie of node " + std::to_string(t.node) +
                      ": weights must sum to 1 (got " + std::to_string(sum) + ")");
  }
  // A tied node is eliminated by its *EQUATION: it may not also carry a *BOUNDARY.
  for (const auto& s : d.node_sets)
    for (fe::Index n : s.nodes)
      if (tied.count(n) &&
          (std::any_of(d.fixed.begin(), d.fixed.end(),
                       [&](const FixedDofs& f) { return f.nset == s.name; }) ||
           std::any_of(d.prescribed.begin(), d.prescribed.end(),
                       [&](const PrescribedDisplacement& p) { return p.nset == s.name; })))
        throw DeckError("calculix deck: tied node " + std::to_string(n) +
                        " is in constrained set '" + s.name + "'");
}

// Platens: their node set names join `names`; the generated E_/M_ names must be free.
void validate_platens(const Deck& d, SetNames& names) {
  for (const auto& p : d.platens) {
    if (!valid_name(p.name) || p.name.size() > 70 || !names.insert(p.name).second)
      throw DeckError("calculix deck: platen name '" + p.name +
                      "': use [A-Z][A-Z0-9_]*, distinct from the other sets");
    if (!(p.facing == 1 || p.facing == -1))
      throw DeckError("calculix deck: platen '" + p.name + "': facing must be +1 or -1");
    if (!(std::isfinite(p.z) && std::isfinite(p.displacement) && p.x1 > p.x0 && p.y1 > p.y0 &&
          std::isfinite(p.x1 - p.x0) && std::isfinite(p.y1 - p.y0) && p.divisions >= 1 &&
          p.thickness > 0 && std::isfinite(p.thickness)))
      throw DeckError("calculix deck: platen '" + p.name +
                      "' needs x0 < x1, y0 < y1, divisions >= 1, thickness > 0, finite z");
  }
  // The generated element sets and surfaces must not collide with a user set either.
  for (const auto& p : d.platens)
    for (const std::string& g : {"E_" + p.name, "M_" + p.name})
      if (names.count(g))
        throw DeckError("calculix deck: set name '" + g + "' is reserved for platen '" + p.name +
                        "'");
}

void validate_contact(const Deck& d, const SetNames& names) {
  const Contact& c = *d.contact;
  if (d.platens.empty())
    throw DeckError("calculix deck: contact needs at least one platen (the master surfaces)");
  if (names.count("S_EXTERIOR"))
    throw DeckError(
        "calculix deck: set name 'S_EXTERIOR' is reserved for the contact slave surface");
  if (!(c.penalty > 0 && std::isfinite(c.penalty)))
    throw DeckError("calculix deck: contact penalty slope K must be positive");
  if (c.type == Contact::Type::node_to_surface && !(c.tension > 0 && std::isfinite(c.tension)))
    throw DeckError(
        "calculix deck: node-to-surface contact needs a tension at large clearances > 0 (ccx "
        "replaces 0 by its own)");
  if (!(c.friction >= 0 && std::isfinite(c.friction)) ||
      (c.friction > 0 && !(c.stick_slope > 0 && std::isfinite(c.stick_slope))))
    throw DeckError(
        "calculix deck: contact needs friction >= 0 and, with friction, a stick slope > 0");
}

// Symmetry planes: their SYM_k set names join `names`.
void validate_symmetry(const Deck& d, SetNames& names) {
  for (std::size_t k = 0; k < d.symmetry.size(); ++k) {
    const SymmetryPlane& sp = d.symmetry[k];
    const std::string name = "SYM_" + std::to_string(k + 1);
    if (!(sp.axis >= 1 && sp.axis <= 3) || !std::isfinite(sp.coordinate) ||
        !(sp.tolerance > 0 && std::isfinite(sp.tolerance)))
      throw DeckError("calculix deck: symmetry plane " + std::to_string(k + 1) +
                      " needs axis 1..3, a finite coordinate and tolerance > 0");
    if (names.count(name))
      throw DeckError("calculix deck: set name '" + name + "' is reserved for symmetry plane " +
                      std::to_string(k + 1));
    if (nodes_on(sp, d.coordinates).empty())
      throw DeckError("calculix deck: symmetry plane " + std::to_string(k + 1) + " (" +
                      "xyz"[sp.axis - 1] + " = " + std::to_string(sp.coordinate) +
                      ") holds no node");
    names.insert(name);
  }
}

void validate(const Deck& d) {
  validate_mesh(d);
  SetNames names = validate_node_sets(d);
  validate_boundary(d, names);
  validate_springs(d, names);
  validate_ties(d);
  validate_platens(d, names);
  if (d.contact) validate_contact(d, names);
  validate_symmetry(d, names);
  if (names.count(kTiedRfSet))
    throw DeckError(std::string("calculix deck: set name '") + kTiedRfSet +
                    "' is reserved for the tied nodes' RF output");
  for (const auto& s : d.reaction_output) need_set(names, s, "*NODE PRINT RF");
  for (const auto& s : d.displacement_output) need_set(names, s, "*NODE PRINT U");
  const auto& in = d.increments;
  if (!(in.initial > 0 && in.period > 0 && in.minimum > 0 && in.maximum >= in.initial &&
        in.initial <= in.period && in.minimum <= in.initial && in.max_increments > 0))
    throw DeckError(
        "calculix deck: increments need 0 < minimum <= initial <= maximum, initial <= period");
}

// ccx's input reader takes at most 16 entries per data line for *NSET ("*NSET": "maximum 16
// entries per line"); 8 per line keeps lines short.
void write_id_list(std::ostream& os, const std::vector<fe::Index>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    os << ids[i] + 1;
    os << ((i + 1) % 8 == 0 || i + 1 == ids.size() ? "\n" : ",");
  }
}

const fe::NodeSet* find_set(const Deck& d, const std::string& name) {
  for (const auto& s : d.node_sets)
    if (s.name == name) return &s.nodes;
  return nullptr;  // a platen's set: no model node, so no tie host
}

// Per reaction_output set: (tie index, coefficient of the tied node's RF) for every tie whose
// coefficient sum_{host in set} w - [tied node in set] is not zero.
std::vector<std::vector<std::pair<std::size_t, double>>> tie_corrections(const Deck& d) {
  std::vector<std::vector<std::pair<std::size_t, double>>> out(d.reaction_output.size());
  for (std::size_t k = 0; k < d.reaction_output.size(); ++k) {
    const fe::NodeSet* nodes = find_set(d, d.reaction_output[k]);
    if (!nodes || d.ties.empty()) continue;
    const std::set<fe::Index> in(nodes->begin(), nodes->end());
    for (std::size_t t = 0; t < d.ties.size(); ++t) {
      double c = in.count(d.ties[t].node) ? -1.0 : 0.0;
      for (const auto& [n, w] : d.ties[t].terms)
        if (in.count(n)) c += w;
      if (c != 0.0) out[k].emplace_back(t, c);
    }
  }
  return out;
}

// The tied nodes of tie_corrections(), in node order (empty: no TIED_RF set is written).
fe::NodeSet tied_rf_nodes(const Deck& d) {
  std::set<fe::Index> nodes;
  for (const auto& per_set : tie_corrections(d))
    for (const auto& tc : per_set) nodes.insert(d.ties[tc.first].node);
  return {nodes.begin(), nodes.end()};
}

}  // namespace

std::string_view to_string(Element e) {
  switch (e) {
    case Element::C3D8: return "C3D8";
    case Element::C3D8I: return "C3D8I";
    case Element::C3D8R: return "C3D8R";
  }
  return "?";
}

std::vector<std::array<double, 3>> coordinates_of(const fe::Nodes& nodes) {
  std::vector<std::array<double, 3>> c(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i)
    c[i] = {nodes.X[0][i], nodes.X[1][i], nodes.X[2][i]};
  return c;
}

// Local nodes of the faces S1..S6 of the 8-node brick (CalculiX manual, *SURFACE / figure
// "8-node brick element"), in calib's (= ccx's) node order.
constexpr int kBrickFace[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1},
                                  {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}};

static bool on_plane(const std::array<double, 3>& x, const SymmetryPlane& p) {
  return p.axis >= 1 && p.axis <= 3 && std::abs(x[p.axis - 1] - p.coordinate) <= p.tolerance;
}

std::vector<std::pair<fe::Index, int>> exterior_faces(const fe::HexConnectivity& hexes) {
  auto key = [&](std::size_t e, int f) {
    std::array<fe::Index, 4> k{};
    for (int a = 0; a < 4; ++a) k[a] = hexes[e][kBrickFace[f][a]];
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<fe::Index, 4>, int> count;
  for (std::size_t e = 0; e < hexes.size(); ++e)
    for (int f = 0; f < 6; ++f) ++count[key(e, f)];
  std::vector<std::pair<fe::Index, int>> out;
  for (std::size_t e = 0; e < hexes.size(); ++e)
    for (int f = 0; f < 6; ++f)
      if (count[key(e, f)] == 1) out.emplace_back(static_cast<fe::Index>(e), f + 1);
  return out;
}

fe::NodeSet nodes_on(const SymmetryPlane& plane,
                     const std::vector<std::array<double, 3>>& coordinates) {
  fe::NodeSet out;
  for (std::size_t i = 0; i < coordinates.size(); ++i)
    if (on_plane(coordinates[i], plane)) out.push_back(static_cast<fe::Index>(i));
  return out;
}

std::vector<std::pair<fe::Index, int>> exterior_faces(
    const fe::HexConnectivity& hexes, const std::vector<std::array<double, 3>>& coordinates,
    const std::vector<SymmetryPlane>& symmetry) {
  auto on = [&](fe::Index n, const SymmetryPlane& p) {
    return on_plane(coordinates[static_cast<std::size_t>(n)], p);
  };
  std::vector<std::pair<fe::Index, int>> out;
  for (const auto& ef : exterior_faces(hexes)) {
    const auto& h = hexes[static_cast<std::size_t>(ef.first)];
    const int* face =
        kBrickFace[ef.second - 1];  // (not a structured binding: clang 14 cannot capture those)
    const bool in_plane =
        std::any_of(symmetry.begin(), symmetry.end(), [&](const SymmetryPlane& p) {
          return std::all_of(face, face + 4, [&](int a) { return on(h[a], p); });
        });
    if (!in_plane) out.push_back(ef);
  }
  return out;
}

namespace {

// Largest coordinate magnitude of the model and the platens: the scale of clean().
double coordinate_scale(const Deck& d) {
  double scale = 0.0;
  for (const auto& c : d.coordinates)
    for (double x : c) scale = std::max(scale, std::abs(x));
  for (const auto& p : d.platens)
    scale = std::max({scale, std::abs(p.x0), std::abs(p.x1), std::abs(p.y0), std::abs(p.y1),
                      std::abs(p.z) + p.thickness});
  return scale;
}

// The model's nodes, hexes and springs; returns the next free element id.
std::size_t write_model_mesh(std::ostream& os, const Deck& d, double scale) {
  auto coord = [&](double x) { return num(clean(x, scale)); };
  os << "*NODE, NSET=NALL\n";
  for (std::size_t i = 0; i < d.coordinates.size(); ++i)
    os << i + 1 << ", " << coord(d.coordinates[i][0]) << ", " << coord(d.coordinates[i][1]) << ", "
       << coord(d.coordinates[i][2]) << "\n";
  // Same node order as LS-DYNA / calib (see calculix.hpp header comment).
  os << "*ELEMENT, TYPE=" << to_string(d.element) << ", ELSET=EALL\n";
  for (std::size_t e = 0; e < d.hexes.size(); ++e) {
    os << e + 1;
    for (fe::Index n : d.hexes[e]) os << ", " << n + 1;
    os << "\n";
  }
  std::size_t next_id = d.hexes.size() + 1;
  for (const auto& g : d.springs) {
    os << "*ELEMENT, TYPE=SPRINGA, ELSET=" << g.elset << "\n";
    for (const auto& e : g.ends) os << next_id++ << ", " << e[0] + 1 << ", " << e[1] + 1 << "\n";
  }
  return next_id;
}

// Platens: (n+1)^2 nodes on each of two layers, lower layer first; C3D8 in the same order.
// Returns the ccx id of each platen's first element.
std::vector<std::size_t> write_platens(std::ostream& os, const Deck& d, double scale,
                                       std::size_t next_id) {
  auto coord = [&](double x) { return num(clean(x, scale)); };
  std::size_t next_node = d.coordinates.size() + 1;
  std::vector<std::size_t> platen_first_element;
  for (const auto& p : d.platens) {
    const int n = p.divisions;
    const double z_lo = p.facing > 0 ? p.z - p.thickness : p.z;
    const std::size_t base = next_node;
    auto id = [&](int i, int j, int k) {
      return base + static_cast<std::size_t>(i + (n + 1) * (j + (n + 1) * k));
    };
    os << "*NODE, NSET=" << p.name << "\n";
    for (int k = 0; k <= 1; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
          os << id(i, j, k) << ", " << coord(p.x0 + (p.x1 - p.x0) * i / n) << ", "
             << coord(p.y0 + (p.y1 - p.y0) * j / n) << ", " << coord(z_lo + p.thickness * k)
             << "\n";
    next_node = id(n, n, 1) + 1;
    os << "*ELEMENT, TYPE=C3D8, ELSET=E_" << p.name << "\n";
    platen_first_element.push_back(next_id);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        os << next_id++ << ", " << id(i, j, 0) << ", " << id(i + 1, j, 0) << ", "
           << id(i + 1, j + 1, 0) << ", " << id(i, j + 1, 0) << ", " << id(i, j, 1) << ", "
           << id(i + 1, j, 1) << ", " << id(i + 1, j + 1, 1) << ", " << id(i, j + 1, 1) << "\n";
  }
  return platen_first_element;
}

// The node sets, the symmetry planes' sets and the TIED_RF set (if any ties need it).
void write_node_sets(std::ostream& os, const Deck& d, const fe::NodeSet& tied_rf) {
  for (const auto& s : d.node_sets) {
    os << "*NSET, NSET=" << s.name << "\n";
    write_id_list(os, s.nodes);
  }
  for (std::size_t k = 0; k < d.symmetry.size(); ++k) {
    os << "*NSET, NSET=SYM_" << k + 1 << "\n";
    write_id_list(os, nodes_on(d.symmetry[k], d.coordinates));
  }
  if (!tied_rf.empty()) {
    os << "** " << kTiedRfSet
       << ": tied nodes with hosts in a reaction set. ccx's RF of a host node leaves out the "
          "force\n"
       << "** its *EQUATION passes on; the set's force is its RF total + sum over these nodes of "
          "(the node's weights\n"
       << "** on the set's nodes) x (the node's RF): calib's ccx runner adds it (calculix.hpp, "
          "set_forces).\n"
       << "*NSET, NSET=" << kTiedRfSet << "\n";
    write_id_list(os, tied_rf);
  }
}

// "*EQUATION": number of terms, then node, DOF, coefficient triples (exactly four per line
// but the last); the first term is the dependent DOF: u_b - sum_k w_k u_k = 0. A weight below
// 1e-12 (the round-off of a zero shape function, e.g. -6.4e-16 on the far face of the host)
// is left out.
void write_equations(std::ostream& os, const Deck& d) {
  if (!d.ties.empty()) os << "*EQUATION\n";
  for (const auto& t : d.ties) {
    std::vector<std::pair<fe::Index, double>> terms;
    for (const auto& [n, w] : t.terms)
      if (std::abs(w) >= 1e-12) terms.emplace_back(n, w);
    for (int dof = 1; dof <= 3; ++dof) {
      os << terms.size() + 1 << "\n" << t.node + 1 << ", " << dof << ", 1.";
      for (std::size_t k = 0; k < terms.size(); ++k)
        os << ((k + 1) % 4 == 0 ? "\n" : ", ") << terms[k].first + 1 << ", " << dof << ", "
           << num(-terms[k].second);
      os << "\n";
    }
  }
}

// Rubber, spring tables and the platens' material.
void write_materials(std::ostream& os, const Deck& d) {
  // "*HYPERELASTIC": MOONEY-RIVLIN data line C10, C01, D1 (split form, docs/theory.md 8.1), or
  // YEOH data line C10, C20, C30, D1, D2, D3 (models/yeoh.hpp: the volumetric part is (J-1)^2 / D1
  // alone, so D2 = D3 = io::kYeohNoHigherVolumetric: ccx replaces a zero D by its own value).
  os << "*MATERIAL, NAME=RUBBER\n"
     << "*DENSITY\n"
     << num(d.density) << "\n";
  if (d.yeoh)
    os << "*HYPERELASTIC, YEOH\n"
       << num(d.yeoh->C10) << ", " << num(d.yeoh->C20) << ", " << num(d.yeoh->C30) << ", "
       << num(d.yeoh->D1) << ", " << num(io::kYeohNoHigherVolumetric) << ", "
       << num(io::kYeohNoHigherVolumetric) << "\n";
  else
    os << "*HYPERELASTIC, MOONEY-RIVLIN\n"
       << num(d.law.C10) << ", " << num(d.law.C01) << ", " << num(d.law.D1) << "\n";
  os << "*SOLID SECTION, ELSET=EALL, MATERIAL=RUBBER\n";
  // "*SPRING": for SPRINGA the second line is empty (no DOFs), then force, elongation pairs in
  // increasing elongation; ccx interpolates linearly between them.
  for (const auto& g : d.springs) {
    const double slack = g.tension_only ? 0.0 : -g.stiffness * g.reach;
    os << "*SPRING, ELSET=" << g.elset << ", NONLINEAR\n\n"
       << num(slack) << ", " << num(-g.reach) << "\n"
       << "0., 0.\n"
       << num(g.stiffness * g.reach) << ", " << num(g.reach) << "\n";
  }
  // Platen material: only a stiffness for the (fully prescribed) platen elements.
  if (!d.platens.empty()) os << "*MATERIAL, NAME=PLATEN\n*ELASTIC\n210000., 0.3\n";
  for (const auto& p : d.platens)
    os << "*SOLID SECTION, ELSET=E_" << p.name << ", MATERIAL=PLATEN\n";
}

// The slave surface (every exterior face off the symmetry planes), one master surface per
// platen, the interaction and the contact pairs.
void write_contact(std::ostream& os, const Deck& d,
                   const std::vector<std::size_t>& platen_first_element) {
  const Contact& c = *d.contact;
  os << "*SURFACE, NAME=S_EXTERIOR, TYPE=ELEMENT\n";
  for (const auto& [e, f] : exterior_faces(d.hexes, d.coordinates, d.symmetry))
    os << e + 1 << ", S" << f << "\n";
  // Master faces: the top (S2) of a platen below the specimen, the bottom (S1) of one above.
  for (std::size_t k = 0; k < d.platens.size(); ++k) {
    const auto& p = d.platens[k];
    const std::size_t first = platen_first_element[k];
    const std::size_t count =
        static_cast<std::size_t>(p.divisions) * static_cast<std::size_t>(p.divisions);
    os << "*SURFACE, NAME=M_" << p.name << ", TYPE=ELEMENT\n";
    for (std::size_t e = first; e < first + count; ++e)
      os << e << ", S" << (p.facing > 0 ? 2 : 1) << "\n";
  }
  const bool n2s = c.type == Contact::Type::node_to_surface;
  os << "*SURFACE INTERACTION, NAME=PLATEN_CONTACT\n"
     << "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n"
     << num(c.penalty);
  if (n2s) os << ", " << num(c.tension) << ", 0.001";
  os << "\n";
  if (c.friction > 0) os << "*FRICTION\n" << num(c.friction) << ", " << num(c.stick_slope) << "\n";
  for (const auto& p : d.platens)
    os << "*CONTACT PAIR, INTERACTION=PLATEN_CONTACT, TYPE="
       << (n2s ? "NODE TO SURFACE" : "SURFACE TO SURFACE") << "\n"
       << "S_EXTERIOR, M_" << p.name << "\n";
}

// The *STATIC step: increments, boundary conditions, printed output.
void write_step(std::ostream& os, const Deck& d, const fe::NodeSet& tied_rf) {
  const auto& in = d.increments;
  os << "*STEP, NLGEOM, INC=" << in.max_increments << "\n"
     << "*STATIC\n"
     << num(in.initial) << ", " << num(in.period) << ", " << num(in.minimum) << ", "
     << num(in.maximum) << "\n";
  os << "*BOUNDARY\n";
  for (const auto& f : d.fixed)
    os << f.nset << ", " << f.first_dof << ", " << f.last_dof << ", 0.\n";
  for (const auto& p : d.prescribed)
    os << p.nset << ", " << p.dof << ", " << p.dof << ", " << num(p.value) << "\n";
  for (std::size_t k = 0; k < d.symmetry.size(); ++k)
    os << "SYM_" << k + 1 << ", " << d.symmetry[k].axis << ", " << d.symmetry[k].axis << ", 0.\n";
  for (const auto& p : d.platens)
    os << p.name << ", 1, 2, 0.\n" << p.name << ", 3, 3, " << num(p.displacement) << "\n";
  for (const auto& s : d.reaction_output) os << "*NODE PRINT, NSET=" << s << ", TOTALS=ONLY\nRF\n";
  if (!tied_rf.empty()) os << "*NODE PRINT, NSET=" << kTiedRfSet << "\nRF\n";
  for (const auto& s : d.displacement_output) os << "*NODE PRINT, NSET=" << s << "\nU\n";
  os << "*END STEP\n";
}

}  // namespace

std::string deck_text(const Deck& d) {
  validate(d);
  std::ostringstream os;
  os << "** " << d.heading << "\n"
     << "** written by calib (specimens/calculix.cpp); units mm, N, MPa, g/mm^3, step time "
        "0..period\n"
     << "*HEADING\n"
     << d.heading << "\n";
  const double scale = coordinate_scale(d);
  const std::size_t next_id = write_model_mesh(os, d, scale);
  const std::vector<std::size_t> platen_first_element = write_platens(os, d, scale, next_id);
  const fe::NodeSet tied_rf = tied_rf_nodes(d);
  write_node_sets(os, d, tied_rf);
  write_equations(os, d);
  write_materials(os, d);
  if (d.contact) write_contact(os, d, platen_first_element);
  write_step(os, d, tied_rf);
  return os.str();
}

void write_deck(const std::filesystem::path& file, const Deck& deck) {
  const std::string text = deck_text(deck);  // validate before touching the disk
  io::write_file_atomically(file, text);
}

std::map<std::string, std::vector<VectorSample>> set_forces(const Deck& deck,
                                                            const DatResults& dat) {
  std::map<std::string, std::vector<VectorSample>> out;
  const auto corrections = tie_corrections(deck);
  for (std::size_t k = 0; k < deck.reaction_output.size(); ++k) {
    const std::string& name = deck.reaction_output[k];
    const auto it = dat.reactions.find(name);
    if (it == dat.reactions.end()) continue;  // run() names the missing set
    std::vector<VectorSample> total = it->second;
    for (const auto& [t, c] : corrections[k]) {
      const int id = static_cast<int>(deck.ties[t].node) + 1;
      const auto blk = dat.forces.find(kTiedRfSet);
      const std::vector<VectorSample>* rf = nullptr;
      if (blk != dat.forces.end())
        if (const auto n = blk->second.find(id); n != blk->second.end()) rf = &n->second;
      if (!rf || rf->size() != total.size())
        throw RunError(
            "calculix: set " + name + ": the RF of tied node " + std::to_string(id) + " (set " +
            kTiedRfSet +
            ") is missing or has another number of increments than the set's totals in job.dat");
      for (std::size_t i = 0; i < total.size(); ++i) {
        if (std::abs((*rf)[i].time - total[i].time) > 1e-9 * std::max(1.0, std::abs(total[i].time)))
          throw RunError("calculix: set " + name + ": RF of tied node " + std::to_string(id) +
                         " at time " + std::to_string((*rf)[i].time) + " beside totals at " +
                         std::to_string(total[i].time));
        for (int d = 0; d < 3; ++d) total[i].value[d] += c * (*rf)[i].value[d];
      }
    }
    out[name] = std::move(total);
  }
  return out;
}

}  // namespace calib::specimens::calculix
