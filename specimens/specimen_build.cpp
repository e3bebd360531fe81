// The model of one virtual test, specimens::build() (see specimen.hpp for the choices and their
// sources): the rubber mesh with its loaded faces, the cords, the sets at the reduced density,
// and the loading (grips or walls).
#include "specimens/specimen.hpp"

#include "calib/fe/boundary.hpp"
#include "calib/fe/embedded.hpp"
#include "calib/fe/mesh.hpp"
#include "specimens/corded_rubber.hpp"
#include "specimens/meshes.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace calib::specimens {

namespace {

struct CordPair {
  fe::Index a, b;
  bool cut_end = false;  // compression: a segment ending on a cut (traction-free) lateral face
};

bool builds_cords(const Setup& s) {
  return s.cords != CordPlacement::none && s.cord_layers > 0 &&
         s.test != Test::compression_cylinder;
}

void check_setup(const models::MaterialSet& material, const Setup& s) {
  if (!(s.lx > 0 && s.ly > 0 && s.lz > 0) || s.nx < 1 || s.ny < 1 || s.nz < 1)
    throw std::invalid_argument("specimen: dimensions and element counts must be positive");
  if (!(s.speed > 0)) throw std::invalid_argument("specimen: speed must be > 0");
  if (!(s.tssfac > 0 && s.tssfac <= 1))
    throw std::invalid_argument("specimen: tssfac must lie in (0, 1]");
  if (s.output_points < 2) throw std::invalid_argument("specimen: output_points must be >= 2");
  // Small-strain shear modulus of the law (2 (A1 + A2) for both Mooney-Rivlin forms).
  if (!(models::rubber_shear_modulus(material) > 0) || !(material.nu > -1 && material.nu < 0.5))
    throw std::invalid_argument(
        "specimen: rubber needs a shear modulus > 0 (A1 + A2 > 0 for Mooney-Rivlin) and -1 < nu < "
        "0.5");
  const bool with_cords = builds_cords(s);
  if (with_cords && !(material.cord_E > 0 && material.cord_area > 0))
    throw std::invalid_argument("specimen: cords need cord_E > 0 and cord_area > 0");
  if (s.specimen_angle_deg != 0.0 && !(with_cords && s.cords == CordPlacement::embedded))
    throw std::invalid_argument(
        "specimen: specimen_angle_deg needs embedded cords (shared-node cords follow the mesh)");
  if (!(std::abs(s.specimen_angle_deg) <= 90.0))
    throw std::invalid_argument("specimen: specimen_angle_deg must lie in [-90, 90]");
  if (!(s.cord_cut_length >= 0.0))
    throw std::invalid_argument("specimen: cord_cut_length must be >= 0 (mm)");
  if (const auto why = models::prony_error(material))
    throw std::invalid_argument("specimen: " + *why);
  if (!(s.test_speed >= 0.0) || !std::isfinite(s.test_speed))
    throw std::invalid_argument("specimen: test_speed must be >= 0 (0: the run's own speed)");
}

// The Prony clock (docs/theory.md 1.9): a quasi-static test run at `speed` stands for the
// laboratory's test at `test_speed`, so its history advances by speed / test_speed of the run's
// time; impacts run at their own speed.
double prony_time_scale(const Setup& s) {
  if (is_impact(s.test) || !(s.test_speed > 0.0)) return 1.0;
  return s.speed / s.test_speed;
}

// The rubber's hexes; the block (not for the cylinder) and its in-plane cell sizes, which set
// the cord angle.
struct RubberMesh {
  fe::HexConnectivity hexes;
  fe::Block blk;
  double dx = 0, dy = 0;
};

// The rubber mesh and the two loaded faces, the load direction and the nominal-stress area.
RubberMesh add_rubber_mesh(Built& b, const Setup& s) {
  fe::Nodes& nodes = b.model.nodes();
  RubberMesh mesh;
  if (s.test == Test::compression_cylinder) {
    const CylinderMesh cyl = add_cylinder(nodes, 0.5 * s.lx, s.lz, s.nx, s.ny, s.nz);
    mesh.hexes = cyl.hexes;
    b.load_nodes = cyl.top;
    b.support_nodes = cyl.bottom;
    // Nominal stress on the true circle's area, as the laboratory divides by pi D^2 / 4.
    b.area0 = std::numbers::pi * cyl.radius * cyl.radius;
  } else {
    const fe::Block& blk = mesh.blk = fe::add_block(
        nodes, {.nx = s.nx, .ny = s.ny, .nz = s.nz, .lx = s.lx, .ly = s.ly, .lz = s.lz});
    mesh.hexes = blk.hexes;
    mesh.dx = s.lx / s.nx, mesh.dy = s.ly / s.ny;
    if (s.test == Test::tension_x) {
      b.load_nodes = blk.face(fe::Face::xmax), b.support_nodes = blk.face(fe::Face::xmin),
      b.load_dof = 0;
      b.area0 = s.ly * s.lz;
    } else if (s.test == Test::tension_y) {
      b.load_nodes = blk.face(fe::Face::ymax), b.support_nodes = blk.face(fe::Face::ymin),
      b.load_dof = 1;
      b.area0 = s.lx * s.lz;
    } else {
      b.load_nodes = blk.face(fe::Face::zmax), b.support_nodes = blk.face(fe::Face::zmin),
      b.load_dof = 2;
      b.area0 = s.lx * s.ly;
    }
  }
  if (s.test != Test::tension_x && s.test != Test::tension_y) b.load_dof = 2;
  return mesh;
}

// Compression specimens are cut from the tyre: a cord segment that ends on a lateral face
// carries no force (see shared_node_pairs()); both placements. Traction-free ends over a
// physical length (Setup::cord_cut_length). A cut cord takes its load from the rubber by shear
// over the shear-lag length; Cox's shear lag for a cord of radius r_f = 0.975 mm (A = 3 mm^2),
// E_f = 250 MPa in rubber of G = 2 (A1 + A2) = 9.4 MPa at the prism's fibre fraction
// V_f = r / (1 + r) = 0.26 (R / r_f = V_f^-1/2 = 1.96): beta = sqrt(2 G / (E_f r_f^2 ln(R / r_f)))
// = 0.34 / mm, 90 % of the far-field tension after 2.3 / beta ~ 7 mm. Cutting only the segment
// that ends on the face made that length the mesh's (7.8 mm shared-node on the paper's prism,
// 3.9 mm halved, <= 2.5 mm embedded): on the halved mesh and with embedded cords the cords then
// pulled on nodes 2-4 mm from the free face and the prism inverted an element at 66-70 % strain
// (findings_test.cpp). With the length fixed: the halved prism with cords runs to 75 % and
// changes by 1.14 % of peak (findings_test.cpp), embedded and shared-node prisms agree within
// 1.9 % of peak, and the paper's shared-node prism is unchanged to the last bit.
class CutEnds {
 public:
  CutEnds(const fe::Nodes& nodes, const Setup& s)
      : nodes_(nodes),
        s_(s),
        cut_faces_(!is_tension(s.test)),
        cut_tol_(1e-9 * std::max(s.lx, s.ly)) {}

  bool operator()(fe::Index a, fe::Index c) const {
    if (!cut_faces_) return false;
    if (on_cut_face(a) || on_cut_face(c)) return true;
    return s_.cord_cut_length > 0.0 && along_cord_to_face(a, c) < s_.cord_cut_length;
  }

 private:
  bool on_cut_face(fe::Index q) const {
    const double x = nodes_.X[0][q], y = nodes_.X[1][q];
    return x < cut_tol_ || y < cut_tol_ || x > s_.lx - cut_tol_ || y > s_.ly - cut_tol_;
  }
  // Distance along the (straight) cord from the segment's midpoint to the nearer lateral face
  // it runs into, either way.
  double along_cord_to_face(fe::Index a, fe::Index c) const {
    const double mx = 0.5 * (nodes_.X[0][a] + nodes_.X[0][c]),
                 my = 0.5 * (nodes_.X[1][a] + nodes_.X[1][c]);
    const double dx_ = nodes_.X[0][c] - nodes_.X[0][a], dy_ = nodes_.X[1][c] - nodes_.X[1][a];
    const double len = std::hypot(dx_, dy_);
    const double ux = std::abs(dx_) / len, uy = std::abs(dy_) / len;
    double d = std::numeric_limits<double>::infinity();
    if (ux > 1e-12) d = std::min({d, mx / ux, (s_.lx - mx) / ux});
    if (uy > 1e-12) d = std::min({d, my / uy, (s_.ly - my) / uy});
    return d;
  }

  const fe::Nodes& nodes_;
  const Setup& s_;
  const bool cut_faces_;
  const double cut_tol_;
};

// Shared-node cords: node planes nearest to equal z spacing, along (i, j) -> (i + k, j + 1)
// (corded_rubber.hpp). Compression specimens are cut from the tyre, so each cord ends on a free
// lateral face, where its tension must vanish (traction-free end; the load enters the cord by
// shear over the shear-lag length, [KM07] §8: "the cords are attached only in the common
// nodes"). A shared-node end segment instead pulls its full E A eps on one side-face node: with
// the lateral (Poisson) expansion of z compression that is up to ~400 N (eps ~ 50 %) at 60 %
// strain, which drags the cord-layer nodes of the free face ~4 mm inwards, wrinkles the face
// between the cord layers until the folds snap (kinetic energy 0.19 -> 4.0 J in 0.05 ms at 64 %
// strain, cords releasing 0.5 J), and, being a point load, worsens on refinement
// (Setup::refined(2) aborted at 61 %). Such segments keep their mass (the fibre volume is
// there: r and the reduced density are unchanged, 3.5) and carry no force. Tension specimens
// keep them: there the cords must carry the load into the gripped ends.
std::vector<CordPair> shared_node_pairs(Built& b, const RubberMesh& mesh,
                                        const models::CableLaw<double>& cord_law, const Setup& s,
                                        const CutEnds& is_cut_end) {
  const CordSegments seg =
      shared_node_cords(b.model.nodes(), mesh.blk, cord_law,
                        {.layers = s.cord_layers, .k = s.cord_k, .stride = s.cord_stride});
  std::vector<CordPair> pairs;
  for (const auto& [a, c] : seg.pairs) pairs.push_back({a, c, is_cut_end(a, c)});
  b.cord_angle_deg = fe::diagonal_cord_angle(mesh.dx, mesh.dy, s.cord_k) * 180.0 / std::numbers::pi;
  return pairs;
}

// Embedded cords: straight at the material's angle with the shared-node layout's perpendicular
// spacing (stride / k cells in y, times cos theta), at exact equal z spacing. They are cut by
// the lateral faces too: their end segments (ending on a face) carry no force in the
// compression specimens, as the shared-node ones (measured without it: the embedded prism 15 %
// stiffer than the shared-node one at 5-60 % strain, the face folding at 74 %).
std::vector<CordPair> embedded_pairs(Built& b, const RubberMesh& mesh,
                                     const models::MaterialSet& material,
                                     const models::CableLaw<double>& cord_law, const Setup& s,
                                     const CutEnds& is_cut_end) {
  fe::Nodes& nodes = b.model.nodes();
  const double theta_mesh = fe::diagonal_cord_angle(mesh.dx, mesh.dy, s.cord_k);
  const double spacing = s.cord_stride * mesh.dx * std::sin(theta_mesh);
  const double dz = s.lz / s.nz;
  std::vector<double> z = layer_heights(s.lz, s.cord_layers);
  for (double& zl : z) {
    // An embedded node may not be a hex node: move a layer off a node plane.
    const double q = zl / dz;
    if (std::abs(q - std::round(q)) < 1e-6) zl += 1e-3 * dz;
  }
  fe::CableSet probe("probe", cord_law, 1.0);
  const fe::StraightCords sc = fe::make_straight_cords(
      nodes, probe,
      {.lo = {0.0, 0.0, 0.0},
       .hi = {s.lx, s.ly, s.lz},
       .angle = (material.cord_angle_deg - s.specimen_angle_deg) * std::numbers::pi / 180.0,
       .spacing = spacing,
       .phase = 0.0,
       .z = z,
       .node_spacing = std::min(mesh.dx, mesh.dy)});
  std::vector<CordPair> pairs;
  for (std::size_t e = 0; e < probe.size(); ++e) {
    const fe::Index a = probe.node1(e), c = probe.node2(e);
    pairs.push_back({a, c, is_cut_end(a, c)});
  }
  b.cord_nodes = sc.nodes;
  b.cord_angle_deg = material.cord_angle_deg - s.specimen_angle_deg;
  return pairs;
}

// The rubber set first (sets() order is the energies' order), then the load-carrying cords and
// the traction-free cut ends, all at the reduced density.
void add_sets(Built& b, const fe::HexConnectivity& hexes, const std::vector<CordPair>& pairs,
              const models::MaterialSet& material, const models::CableLaw<double>& cord_law) {
  fe::Nodes& nodes = b.model.nodes();
  b.rubber = &b.model.add_hexes("rubber", hexes, models::rubber_law(material), b.reduced_density);
  b.rubber->set_step_estimate(b.setup.step_estimate);
  if (material.prony_terms > 0)
    b.rubber->set_prony(models::prony_series(material), prony_time_scale(b.setup));
  if (std::any_of(pairs.begin(), pairs.end(), [](const CordPair& p) { return !p.cut_end; })) {
    auto cords = std::make_unique<fe::CableSet>("cords", cord_law, b.reduced_density);
    for (const auto& p : pairs)
      if (!p.cut_end) cords->add(nodes, p.a, p.b);
    b.cords = &b.model.add_set(std::move(cords));
  }
  if (std::any_of(pairs.begin(), pairs.end(), [](const CordPair& p) { return p.cut_end; })) {
    // Traction-free cut ends (CutEnds): the same cable, mass rho CA L0 (3.2), with a zero
    // stress-strain curve (an LCID card of *MAT_CABLE_DISCRETE_BEAM, 3.1): no force, no step limit.
    models::CableLaw<double> free_end = cord_law;
    free_end.curve_strain = {0.0, 1.0};
    free_end.curve_stress = {0.0, 0.0};
    auto ends = std::make_unique<fe::CableSet>("cord_cut_ends", free_end, b.reduced_density);
    for (const auto& p : pairs)
      if (p.cut_end) ends->add(nodes, p.a, p.b);
    b.model.add_set(std::move(ends));
  }
}

// Default ramp: one wave transit at the paper's speed, four above 1 m/s.
double ramp_time_of(const Built& b, const Setup& s) {
  return s.ramp_time > 0 ? s.ramp_time : (s.speed > 1.0 ? 4.0 : 1.0) * b.transit_time;
}

// §4: both ends pulled at constant speed, displacements perpendicular to tension fixed.
void add_grips(Built& b, const Setup& s) {
  b.ramp_time = ramp_time_of(b, s);
  const unsigned lateral =
      s.test == Test::tension_x ? (fe::kDofY | fe::kDofZ) : (fe::kDofX | fe::kDofZ);
  b.model.bc().prescribe_velocity(b.load_nodes, b.load_dof, fe::smooth_ramp(s.speed, b.ramp_time));
  b.model.bc().prescribe_velocity(b.support_nodes, b.load_dof,
                                  fe::smooth_ramp(-s.speed, b.ramp_time));
  b.model.bc().fix(b.load_nodes, lateral);
  b.model.bc().fix(b.support_nodes, lateral);
  const double per_end = 0.5 * s.max_strain * b.gauge_length;
  b.t_end =
      per_end >= 0.5 * s.speed * b.ramp_time ? per_end / s.speed + 0.5 * b.ramp_time : b.ramp_time;
}

// §5: rigid walls with the measured static friction 0.778 on both faces; every solid node is a
// slave so that a bulging side that folds onto a platen is caught too. The top wall is a driven
// platen (quasi-static) or the free impactor mass (impacts).
void add_walls(Built& b, const Setup& s, fe::Index n_solid) {
  fe::NodeSet solid_nodes(static_cast<std::size_t>(n_solid));
  for (fe::Index i = 0; i < n_solid; ++i) solid_nodes[static_cast<std::size_t>(i)] = i;
  fe::RigidWall::Options bottom;
  bottom.point = {0, 0, 0}, bottom.normal = {0, 0, 1}, bottom.friction = s.friction;
  b.bottom_wall =
      &b.model.add_constraint(std::make_unique<fe::RigidWall>("support", bottom, solid_nodes));
  fe::RigidWall::Options top;
  top.point = {0, 0, s.lz}, top.normal = {0, 0, -1}, top.friction = s.friction;
  if (is_impact(s.test)) {
    top.motion = fe::RigidWall::Motion::free_mass;
    top.mass = s.impactor_mass;
    top.velocity = s.speed;
    b.t_end = 4.0 * s.max_displacement / s.speed +
              10.0 * b.transit_time;  // stopped earlier by simulate()
  } else {
    b.ramp_time = ramp_time_of(b, s);
    top.motion = fe::RigidWall::Motion::prescribed_velocity;
    top.velocity = s.speed;
    top.velocity_of_time = fe::smooth_ramp(s.speed, b.ramp_time);
    const double d = s.max_strain * b.gauge_length;
    b.t_end = d >= 0.5 * s.speed * b.ramp_time ? d / s.speed + 0.5 * b.ramp_time : b.ramp_time;
  }
  b.top_wall = &b.model.add_constraint(std::make_unique<fe::RigidWall>("platen", top, solid_nodes));
}

}  // namespace

Built build(const models::MaterialSet& material, const Setup& s) {
  check_setup(material, s);
  fe::ModelOptions mo;
  mo.tssfac = s.tssfac;
  mo.mass_damping = s.mass_damping;
  Built b(fe::Model(mo), s);
  fe::Nodes& nodes = b.model.nodes();

  const RubberMesh mesh = add_rubber_mesh(b, s);
  const fe::Index n_solid = static_cast<fe::Index>(nodes.size());
  for (const auto& h : mesh.hexes) b.rubber_volume += fe::hex_volume(nodes, h);
  b.gauge_length = s.test == Test::tension_x ? s.lx : s.test == Test::tension_y ? s.ly : s.lz;

  // Cords (docs/theory.md 3.4): the node pairs first, so that the reduced density (3.5), which
  // the CableSet takes at construction, follows from the cords actually built.
  std::vector<CordPair> pairs;
  const models::CableLaw<double> cord_law{material.cord_E, material.cord_area};
  if (builds_cords(s)) {
    const CutEnds is_cut_end(nodes, s);
    pairs = s.cords == CordPlacement::shared_node
                ? shared_node_pairs(b, mesh, cord_law, s, is_cut_end)
                : embedded_pairs(b, mesh, material, cord_law, s, is_cut_end);
    for (const auto& p : pairs) {
      double L2 = 0;
      for (int d = 0; d < 3; ++d) L2 += std::pow(nodes.X[d][p.b] - nodes.X[d][p.a], 2);
      b.cord_length += std::sqrt(L2);
    }
  }
  b.volume_fraction = b.cord_length * material.cord_area / b.rubber_volume;
  b.reduced_density = material.reduced_density(b.volume_fraction);
  add_sets(b, mesh.hexes, pairs, material, cord_law);

  // Wave transit (bar speed of the rubber, E = 2 mu (1 + nu)) sets the default ramp.
  const double mu = models::rubber_shear_modulus(material);
  const double c_bar = std::sqrt(2.0 * mu * (1.0 + material.nu) / b.reduced_density);
  b.transit_time = b.gauge_length / c_bar;

  if (is_tension(s.test))
    add_grips(b, s);
  else
    add_walls(b, s, n_solid);
  // Embedded-node kinematics after the walls (calib/fe/embedded.hpp).
  if (s.cords == CordPlacement::embedded && b.cords) {
    const std::vector<fe::Index> conn = flat_connectivity(mesh.hexes);
    auto tie = std::make_unique<fe::EmbeddedCords>(nodes, conn, b.cord_nodes);
    tie->couple(*b.cords);
    b.model.add_constraint(std::move(tie));
  }
  return b;
}

std::vector<fe::Index> flat_connectivity(const fe::HexConnectivity& hexes) {
  std::vector<fe::Index> c;
  c.reserve(hexes.size() * 8);
  for (const auto& h : hexes) c.insert(c.end(), h.begin(), h.end());
  return c;
}

}  // namespace calib::specimens
