// [KM07] section 7: the tyre ribbon and the clamped aluminium plate as one explicit model (see
// plate_impact_model.hpp for the choices and their sources).
#include "validation/plate_impact_model.hpp"

#include "calib/fe/mesh.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"
#include "specimens/corded_rubber.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace calib::specimens {

namespace {

double node_set_mass(const fe::Nodes& nodes, const fe::NodeSet& set) {
  double m = 0;
  for (fe::Index i : set) m += nodes.m[i];
  return m;
}

void check_setup(const PlateImpactSetup& s) {
  if (s.ribbon_nx < 1 || s.ribbon_ny < 1 || s.ribbon_nz < 1 ||
      !(s.ribbon_lx > 0 && s.ribbon_ly > 0 && s.ribbon_dz > 0))
    throw std::invalid_argument(
        "plate_impact: ribbon dimensions and element counts must be positive");
  if (s.plate_elements < 2 || s.plate_elements % 2 != 0 || s.plate_elements_along_y() < 2 ||
      s.plate_elements_along_y() % 2 != 0)
    throw std::invalid_argument(
        "plate_impact: plate_elements (and plate_elements_y) must be even (a node at the plate "
        "centre, Fig. 12)");
  if (!(s.velocity > 0) || !(s.angle_deg > 0 && s.angle_deg <= 90))
    throw std::invalid_argument("plate_impact: velocity > 0 and 0 < angle <= 90 deg required");
  if (!(s.tssfac > 0 && s.tssfac <= 1))
    throw std::invalid_argument("plate_impact: tssfac must lie in (0, 1]");
  if (!(s.friction >= 0)) throw std::invalid_argument("plate_impact: friction must be >= 0");
  if (!(s.ribbon_mass > 0)) throw std::invalid_argument("plate_impact: ribbon_mass must be > 0");
}

// The ribbon, built centred at the origin in its own axes (x' long, y' wide, z' deep), then
// turned into the impact position (plate_impact_model.hpp: our reading of section 7.1's
// (0, 0, 30)). Sets the ribbon's node sets, hexes, flight direction and rubber volume.
fe::Block place_ribbon(PlateImpactModel& b, const PlateImpactSetup& s) {
  fe::Nodes& nodes = b.model.nodes();
  const double lz = s.ribbon_nz * s.ribbon_dz;
  const fe::Block blk =
      fe::add_block(nodes, {.nx = s.ribbon_nx,
                            .ny = s.ribbon_ny,
                            .nz = s.ribbon_nz,
                            .lx = s.ribbon_lx,
                            .ly = s.ribbon_ly,
                            .lz = lz,
                            .origin = {-0.5 * s.ribbon_lx, -0.5 * s.ribbon_ly, -0.5 * lz}});
  b.hexes = blk.hexes;
  b.ribbon_nodes = blk.all_nodes();
  b.ribbon_front = blk.face(fe::Face::xmax);
  b.ribbon_back = blk.face(fe::Face::xmin);
  const double a = s.angle_deg * std::numbers::pi / 180.0, ca = std::cos(a), sa = std::sin(a);
  const std::array<double, 3> ex{ca, 0.0,
                                 -sa};  // long axis = flight direction: down and towards +X
  std::array<double, 3> ey{sa, 0.0, ca}, ez{0.0, -1.0, 0.0};  // width in the plane of incidence
  if (s.plane == ImpactPlane::depth) ey = {0.0, 1.0, 0.0}, ez = {sa, 0.0, ca};
  fe::map_nodes(nodes, b.ribbon_nodes, [&](std::array<double, 3> p) {
    return std::array<double, 3>{p[0] * ex[0] + p[1] * ey[0] + p[2] * ez[0],
                                 p[0] * ex[1] + p[1] * ey[1] + p[2] * ez[1],
                                 p[0] * ex[2] + p[1] * ey[2] + p[2] * ez[2]};
  });
  double zmin = 1e300;
  for (fe::Index i : b.ribbon_nodes) zmin = std::min(zmin, nodes.X[2][i]);
  const double lift = 0.5 * s.plate_thickness + s.gap - zmin;
  // Centroid at (0, 0, lift); with Aim::trajectory shifted back along X so that its line of
  // flight meets the plate's upper face at the centre.
  const double shift_x = s.aim == PlateImpactSetup::Aim::trajectory
                             ? -(lift - 0.5 * s.plate_thickness) * ca / sa
                             : 0.0;
  fe::map_nodes(nodes, b.ribbon_nodes, [&](std::array<double, 3> p) {
    return std::array<double, 3>{p[0] + shift_x, p[1], p[2] + lift};
  });
  b.direction = ex;
  for (const auto& h : b.hexes) b.rubber_volume += fe::hex_volume(nodes, h);
  return blk;
}

// Cords (section 7.2, Fig. 11; docs/theory.md 3.4): shared-node cables in cord_layers layers,
// then the rubber and cord sets at the reduced density (3.5) that makes the ribbon's mass.
void add_ribbon_sets(PlateImpactModel& b, const fe::Block& blk, const models::MaterialSet& material,
                     const PlateImpactSetup& s) {
  fe::Nodes& nodes = b.model.nodes();
  const models::CableLaw<double> cord_law{material.cord_E, material.cord_area};
  std::vector<std::pair<fe::Index, fe::Index>> pairs;
  if (s.cord_layers > 0) {
    const CordSegments seg = shared_node_cords(
        nodes, blk, cord_law, {.layers = s.cord_layers, .k = s.cord_k, .stride = s.cord_stride});
    pairs = seg.pairs;
    for (double L0 : seg.lengths) b.cord_length += L0;
    b.cord_angle_deg =
        fe::diagonal_cord_angle(s.ribbon_lx / s.ribbon_nx, s.ribbon_ly / s.ribbon_ny, s.cord_k) *
        180.0 / std::numbers::pi;
  }
  b.cord_count = static_cast<int>(pairs.size());
  // Reduced density of both parts (docs/theory.md 3.5) such that the ribbon weighs 28 g
  // (section 7.1): rho = m / (V_rubber (1 + r)), r = V_cords / V_rubber.
  b.volume_fraction = b.cord_length * material.cord_area / b.rubber_volume;
  b.reduced_density = s.ribbon_mass / (b.rubber_volume * (1.0 + b.volume_fraction));
  b.rubber = &b.model.add_hexes("rubber", b.hexes, models::rubber_law(material), b.reduced_density);
  // Prony terms (models/prony.hpp) on the impact's own clock.
  if (const auto why = models::prony_error(material))
    throw std::invalid_argument("plate impact: " + *why);
  if (material.prony_terms > 0) b.rubber->set_prony(models::prony_series(material));
  if (!pairs.empty()) {
    auto cords = std::make_unique<fe::CableSet>("cords", cord_law, b.reduced_density);
    for (const auto& [p, q] : pairs) cords->add(nodes, p, q);
    b.cords = &b.model.add_set(std::move(cords));
  }
}

// Plate (section 7.1, 7.2): clamped free span, mid-surface Z = 0; and its gauges (Fig. 12):
// right of the centre node, centres 100.75 mm from the +X edge.
fe::Shells add_plate(PlateImpactModel& b, const PlateImpactSetup& s) {
  fe::Nodes& nodes = b.model.nodes();
  const double half = 0.5 * s.plate_span, half_y = 0.5 * s.plate_span_along_y();
  const fe::Plate plate = fe::add_plate(nodes, {.nx = s.plate_elements,
                                                .ny = s.plate_elements_along_y(),
                                                .lx = s.plate_span,
                                                .ly = s.plate_span_along_y(),
                                                .origin = {-half, -half_y, 0.0}});
  b.quads = plate.quads;
  b.plate_nodes = plate.all_nodes();
  b.clamped = plate.boundary();
  fe::ShellOptions so;
  so.thickness = s.plate_thickness;
  so.nip = s.plate_nip;
  fe::Shells sh = fe::add_shells(b.model, "plate", plate.quads, models::paper_plate_material(), so);
  fe::clamp(b.model, sh, b.clamped);
  b.plate = &sh.set;
  b.plate_rotations = &sh.rotations;

  const int nc = s.plate_elements / 2, ncy = s.plate_elements_along_y() / 2;
  const double h = s.plate_span / s.plate_elements;
  const int i_far = std::max(0, static_cast<int>(std::floor((s.plate_span - 100.75) / h)));
  b.gauge_elements = {plate.element(nc, ncy - 1), plate.element(nc, ncy),
                      plate.element(i_far, ncy - 1), plate.element(i_far, ncy)};
  return sh;
}

// Contact (section 7.2; docs/theory.md 7.1-7.4): all ribbon surface nodes on the shells.
void add_contact(PlateImpactModel& b, const fe::Block& blk, const fe::Shells& sh,
                 const PlateImpactSetup& s) {
  fe::NodeSet slaves;
  for (fe::Face f : {fe::Face::xmin, fe::Face::xmax, fe::Face::ymin, fe::Face::ymax, fe::Face::zmin,
                     fe::Face::zmax})
    slaves = fe::merge(std::move(slaves), blk.face(f));
  b.slaves = slaves;
  fe::ContactOptions co;
  co.slsfac = 0.1 * s.penalty_scale;
  co.side = fe::PenaltySide::master;
  co.fs = co.fd = s.friction;
  co.limit_time_step = s.contact_limits_step;
  b.contact = &b.model.add_set(std::make_unique<fe::NodeToSurfaceContact>(
      "ribbon_on_plate", slaves, std::vector<double>{}, fe::shell_master_surface(sh.set), co));
}

}  // namespace

double node_set_kinetic(const fe::Nodes& nodes, const fe::NodeSet& set) {
  double e = 0;
  for (fe::Index i : set)
    e += 0.5 * nodes.m[i] *
         (nodes.v[0][i] * nodes.v[0][i] + nodes.v[1][i] * nodes.v[1][i] +
          nodes.v[2][i] * nodes.v[2][i]);
  return e;
}

PlateImpactModel build_plate_impact(const models::MaterialSet& material,
                                    const PlateImpactSetup& s) {
  check_setup(s);
  fe::ModelOptions mo;
  mo.tssfac = s.tssfac;
  PlateImpactModel b{fe::Model(mo)};
  fe::Nodes& nodes = b.model.nodes();
  const fe::Block blk = place_ribbon(b, s);
  add_ribbon_sets(b, blk, material, s);
  const fe::Shells sh = add_plate(b, s);
  add_contact(b, blk, sh, s);
  // Initial velocity along the ribbon axis, then masses and the impact energy.
  const std::array<double, 3>& ex = b.direction;
  b.model.set_initial_velocity(b.ribbon_nodes,
                               {s.velocity * ex[0], s.velocity * ex[1], s.velocity * ex[2]});
  b.model.initialize();
  b.ribbon_mass = node_set_mass(nodes, b.ribbon_nodes);
  b.plate_mass = node_set_mass(nodes, b.plate_nodes);
  b.kinetic_energy0 = node_set_kinetic(nodes, b.ribbon_nodes);
  return b;
}

PlateImpactSetup PlateImpactSetup::ribbon_refined(int n) const {
  if (n < 1) throw std::invalid_argument("plate_impact: ribbon refinement must be >= 1");
  PlateImpactSetup s = *this;
  s.ribbon_nx *= n, s.ribbon_ny *= n, s.ribbon_nz *= n;
  s.ribbon_dz /= n;
  s.cord_stride *= n;
  return s;
}

}  // namespace calib::specimens
