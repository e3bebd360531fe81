// The virtual laboratory of [KM07] §3-5 (see specimen.hpp for the choices and their sources).
#include "specimens/specimen.hpp"

#include "calib/fe/boundary.hpp"
#include "calib/fe/embedded.hpp"
#include "calib/fe/mesh.hpp"
#include "calib/fe/vtu.hpp"
#include "specimens/meshes.hpp"
#include "specimens/static_simulate.hpp"
#include "models/homogeneous.hpp"
#include "models/rubber_law.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace calib::specimens {

const char* to_string(Test t) {
  switch (t) {
    case Test::tension_x: return "tension_x";
    case Test::tension_y: return "tension_y";
    case Test::compression_prism: return "compression_prism";
    case Test::compression_cylinder: return "compression_cylinder";
    case Test::drop_hammer: return "drop_hammer";
    case Test::gas_gun: return "gas_gun";
  }
  return "?";
}

const char* to_string(CordPlacement c) {
  switch (c) {
    case CordPlacement::none: return "none";
    case CordPlacement::shared_node: return "shared_node";
    case CordPlacement::embedded: return "embedded";
  }
  return "?";
}

Test test_from_string(const std::string& s0) {
  std::string s = s0;
  std::replace(s.begin(), s.end(), '-', '_');
  for (Test t : {Test::tension_x, Test::tension_y, Test::compression_prism,
                 Test::compression_cylinder, Test::drop_hammer, Test::gas_gun})
    if (s == to_string(t)) return t;
  throw std::invalid_argument(
      "unknown test '" + s0 +
      "' (tension_x, tension_y, compression_prism, compression_cylinder, drop_hammer, gas_gun)");
}

CordPlacement placement_from_string(const std::string& s0) {
  std::string s = s0;
  std::replace(s.begin(), s.end(), '-', '_');
  for (CordPlacement c : {CordPlacement::none, CordPlacement::shared_node, CordPlacement::embedded})
    if (s == to_string(c)) return c;
  throw std::invalid_argument("unknown cord placement '" + s0 + "' (none, shared_node, embedded)");
}

const char* to_string(QuasiStaticLoss l) {
  switch (l) {
    case QuasiStaticLoss::none: return "none";
    case QuasiStaticLoss::kinetic_energy: return "kinetic_energy";
    case QuasiStaticLoss::load_drop: return "load_drop";
    case QuasiStaticLoss::newton_failure: return "newton_failure";
    case QuasiStaticLoss::tangent_indefinite: return "tangent_indefinite";
    case QuasiStaticLoss::left_homogeneous_path: return "left_homogeneous_path";
  }
  return "?";
}

void QuasiStaticVerdict::lose(QuasiStaticLoss why, double strain, std::string what) {
  if (!quasi_static && lost_at_strain <= strain) return;
  quasi_static = false;
  reason = why;
  lost_at_strain = strain;
  detail = std::move(what);
}

QuasiStaticVerdict judge_quasi_static(const std::vector<double>& strain,
                                      const std::vector<double>& stress,
                                      const std::vector<double>& ke_ie, double max_strain,
                                      const QuasiStaticLimits& limits) {
  QuasiStaticVerdict v;
  const auto pct = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  for (std::size_t i = 0; i < strain.size() && i < ke_ie.size(); ++i)
    if (ke_ie[i] > limits.kinetic_internal) {
      v.lose(QuasiStaticLoss::kinetic_energy, strain[i],
             "kinetic / internal energy " + pct(ke_ie[i]) + " > " + pct(limits.kinetic_internal));
      break;
    }
  double peak = 0.0;
  const std::size_t n = std::min(strain.size(), stress.size());
  // A fall that the next load_drop_points points do not climb back out of (above the peak
  // before it): contact chatter of the frictional prism, a bin that catches side nodes folding
  // onto a platen, dips by ~1 % and is back above the peak at the next point.
  const auto sustained = [&](std::size_t i, double pk) {
    for (std::size_t j = i + 1; j < n && j <= i + static_cast<std::size_t>(limits.load_drop_points);
         ++j)
      if (stress[j] >= pk) return false;
    return true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const bool rising = i > 0 && strain[i] > strain[i - 1];
    if (rising && strain[i] >= limits.load_drop_from * max_strain &&
        stress[i] < (1.0 - limits.load_drop) * peak && sustained(i, peak)) {
      v.lose(QuasiStaticLoss::load_drop, strain[i],
             "nominal stress " + pct(stress[i]) + " MPa fell " +
                 pct(100.0 * (1.0 - stress[i] / peak)) + " % below its peak " + pct(peak) +
                 " MPa (limit " + pct(100.0 * limits.load_drop) + " %)");
      break;
    }
    peak = std::max(peak, stress[i]);
  }
  return v;
}

bool is_impact(Test t) { return t == Test::drop_hammer || t == Test::gas_gun; }
bool is_tension(Test t) { return t == Test::tension_x || t == Test::tension_y; }

// ---------------------------------------------------------------------------------------------
// Set-ups.

Setup Setup::paper(Test t) {
  Setup s;
  s.test = t;
  const double side = 12.5 * std::sqrt(std::numbers::pi);  // c = R sqrt(pi), §3
  switch (t) {
    case Test::tension_x: break;  // the defaults of the struct
    case Test::tension_y:
      s.lx = 20.0, s.ly = 75.0, s.nx = 9, s.ny = 33;
      s.max_strain = 1.10;  // §4: the y test ends at 110 %
      break;
    case Test::compression_prism:
    case Test::drop_hammer:
    case Test::gas_gun:
      s.lx = s.ly = side, s.lz = 18.0, s.nx = s.ny = 9, s.nz = 11;
      // 5 layers at stride 3 give r = 0.357, i.e. the paper's 0.737 rho0 of §5.
      s.cord_layers = 5;
      // Traction-free cord ends (Setup::cord_cut_length): one shared-node segment of this mesh.
      s.cord_cut_length = std::hypot(s.cord_k * s.lx / s.nx, s.ly / s.ny);
      s.max_strain = 0.75;
      if (t == Test::drop_hammer) s.speed = 7.0, s.impactor_mass = 12.0e3;
      if (t == Test::gas_gun) s.speed = 50.0, s.impactor_mass = 385.0;
      break;
    case Test::compression_cylinder:
      s.lx = s.ly = 25.0, s.lz = 18.0, s.nx = 8, s.ny = 3, s.nz = 11;
      s.cords = CordPlacement::none;  // Fig. 8 compares rubber-only models
      s.cord_layers = 0;
      s.max_strain = 0.75;
      break;
  }
  return s;
}

Setup Setup::fast(Test t) {
  Setup s = paper(t);
  if (is_impact(t)) return s;
  // Loading times of ~10-20 bar-wave transits (see the quasi-static test): KE/IE stays below
  // 1 % and the curve within 2 % of the 0.5 m/s one.
  if (t == Test::tension_x) s.speed = 5.0;
  if (t == Test::tension_y) s.speed = 10.0;
  if (t == Test::compression_prism || t == Test::compression_cylinder) s.speed = 2.0;
  s.ramp_time = 0.0;  // computed: several transits
  return s;
}

Setup Setup::refined(int factor) const {
  if (factor < 1) throw std::invalid_argument("refined: factor must be >= 1");
  Setup s = *this;
  s.nx *= factor, s.ny *= factor, s.nz *= factor;
  if (s.test != Test::compression_cylinder) s.cord_stride *= factor;  // the same cords
  return s;
}

// ---------------------------------------------------------------------------------------------
// Curve.

const Column& Curve::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return c;
  throw std::out_of_range("curve has no column '" + name + "'");
}

double Curve::interpolate(const std::string& xname, const std::string& yname, double at) const {
  const auto& x = column(xname).values;
  const auto& y = column(yname).values;
  if (x.empty()) throw std::out_of_range("empty curve");
  if (at <= x.front()) return y.front();
  for (std::size_t i = 1; i < x.size(); ++i)
    if (at <= x[i]) {
      const double t = x[i] > x[i - 1] ? (at - x[i - 1]) / (x[i] - x[i - 1]) : 1.0;
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  return y.back();
}

// ---------------------------------------------------------------------------------------------
// Build.

namespace {

// Displacement of fe::smooth_ramp(v, tr) at time t: the integral of v (1 - cos(pi t / tr)) / 2.
double ramp_displacement(double v, double tr, double t) {
  if (t <= 0) return 0.0;
  if (!(tr > 0)) return v * t;
  if (t < tr)
    return v * (0.5 * t - tr / (2 * std::numbers::pi) * std::sin(std::numbers::pi * t / tr));
  return v * (t - 0.5 * tr);
}

// Acceleration of fe::smooth_ramp(v, tr) at time t: d/dt of v (1 - cos(pi t / tr)) / 2.
double ramp_acceleration(double v, double tr, double t) {
  if (!(tr > 0) || t <= 0 || t >= tr) return 0.0;
  return v * std::numbers::pi / (2 * tr) * std::sin(std::numbers::pi * t / tr);
}

struct CordPair {
  fe::Index a, b;
  bool cut_end = false;  // compression: a segment ending on a cut (traction-free) lateral face
};

}  // namespace

double Built::prescribed_displacement(double t) const {
  if (is_impact(setup.test)) return 0.0;
  return ramp_displacement(setup.speed, ramp_time, t);
}

Built build(const models::MaterialSet& material, const Setup& s) {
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
  const bool with_cords =
      s.cords != CordPlacement::none && s.cord_layers > 0 && s.test != Test::compression_cylinder;
  if (with_cords && !(material.cord_E > 0 && material.cord_area > 0))
    throw std::invalid_argument("specimen: cords need cord_E > 0 and cord_area > 0");
  if (s.specimen_angle_deg != 0.0 && !(with_cords && s.cords == CordPlacement::embedded))
    throw std::invalid_argument(
        "specimen: specimen_angle_deg needs embedded cords (shared-node cords follow the mesh)");
  if (!(std::abs(s.specimen_angle_deg) <= 90.0))
    throw std::invalid_argument("specimen: specimen_angle_deg must lie in [-90, 90]");
  if (!(s.cord_cut_length >= 0.0))
    throw std::invalid_argument("specimen: cord_cut_length must be >= 0 (mm)");

  fe::ModelOptions mo;
  mo.tssfac = s.tssfac;
  mo.mass_damping = s.mass_damping;
  Built b(fe::Model(mo), s);
  fe::Nodes& nodes = b.model.nodes();
  fe::HexConnectivity hexes;

  // --- Rubber mesh and the two loaded faces.
  double dx = 0, dy = 0;  // in-plane cell sizes of the block (cord angle)
  fe::Block blk;
  if (s.test == Test::compression_cylinder) {
    const CylinderMesh cyl = add_cylinder(nodes, 0.5 * s.lx, s.lz, s.nx, s.ny, s.nz);
    hexes = cyl.hexes;
    b.load_nodes = cyl.top;
    b.support_nodes = cyl.bottom;
    // Nominal stress on the true circle's area, as the laboratory divides by pi D^2 / 4.
    b.area0 = std::numbers::pi * cyl.radius * cyl.radius;
  } else {
    blk = fe::add_block(nodes,
                        {.nx = s.nx, .ny = s.ny, .nz = s.nz, .lx = s.lx, .ly = s.ly, .lz = s.lz});
    hexes = blk.hexes;
    dx = s.lx / s.nx, dy = s.ly / s.ny;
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
  const fe::Index n_solid = static_cast<fe::Index>(nodes.size());
  for (const auto& h : hexes) b.rubber_volume += fe::hex_volume(nodes, h);
  b.gauge_length = s.test == Test::tension_x ? s.lx : s.test == Test::tension_y ? s.ly : s.lz;

  // --- Cords (docs/theory.md 3.4): the node pairs first, so that the reduced density (3.5),
  // which the CableSet takes at construction, follows from the cords actually built.
  std::vector<CordPair> pairs;
  const models::CableLaw<double> cord_law{material.cord_E, material.cord_area};
  // Compression specimens are cut from the tyre: a cord segment that ends on a lateral face
  // carries no force (see the shared-node comment below); both placements.
  const bool cut_faces = !is_tension(s.test);
  const double cut_tol = 1e-9 * std::max(s.lx, s.ly);
  auto on_cut_face = [&](fe::Index q) {
    const double x = nodes.X[0][q], y = nodes.X[1][q];
    return x < cut_tol || y < cut_tol || x > s.lx - cut_tol || y > s.ly - cut_tol;
  };
  // Traction-free ends over a physical length (Setup::cord_cut_length). A cut cord takes its
  // load from the rubber by shear over the shear-lag length; Cox's shear lag for a cord of radius
  // r_f = 0.975 mm (A = 3 mm^2), E_f = 250 MPa in rubber of G = 2 (A1 + A2) = 9.4 MPa at the
  // prism's fibre fraction V_f = r / (1 + r) = 0.26 (R / r_f = V_f^-1/2 = 1.96):
  // beta = sqrt(2 G / (E_f r_f^2 ln(R / r_f))) = 0.34 / mm, 90 % of the far-field tension
  // after 2.3 / beta ~ 7 mm. Cutting only the segment that ends
  // on the face made that length the mesh's (7.8 mm shared-node on the paper's prism, 3.9 mm
  // halved, <= 2.5 mm embedded): on the halved mesh and with embedded cords the cords then
  // pulled on nodes 2-4 mm from the free face and the prism inverted an element at 66-70 %
  // strain (findings_test.cpp). With the length fixed: the halved prism with cords
  // runs to 75 % and changes by 1.14 % of peak (findings_test.cpp), embedded and shared-node prisms
  // agree within 1.9 % of peak, and the paper's shared-node prism is unchanged to the last bit.
  // Distance along the (straight) cord from the segment's midpoint to the nearer lateral face
  // it runs into, either way.
  auto along_cord_to_face = [&](fe::Index a, fe::Index c) {
    const double mx = 0.5 * (nodes.X[0][a] + nodes.X[0][c]),
                 my = 0.5 * (nodes.X[1][a] + nodes.X[1][c]);
    const double dx_ = nodes.X[0][c] - nodes.X[0][a], dy_ = nodes.X[1][c] - nodes.X[1][a];
    const double len = std::hypot(dx_, dy_);
    const double ux = std::abs(dx_) / len, uy = std::abs(dy_) / len;
    double d = std::numeric_limits<double>::infinity();
    if (ux > 1e-12) d = std::min({d, mx / ux, (s.lx - mx) / ux});
    if (uy > 1e-12) d = std::min({d, my / uy, (s.ly - my) / uy});
    return d;
  };
  auto is_cut_end = [&](fe::Index a, fe::Index c) {
    if (!cut_faces) return false;
    if (on_cut_face(a) || on_cut_face(c)) return true;
    return s.cord_cut_length > 0.0 && along_cord_to_face(a, c) < s.cord_cut_length;
  };
  if (with_cords) {
    if (s.cords == CordPlacement::shared_node) {
      // Cords at node planes nearest to equal z spacing, along (i, j) -> (i + k, j + 1).
      fe::CableSet probe("probe", cord_law, 1.0);
      for (int kl : layer_planes(s.nz, s.cord_layers))
        fe::add_diagonal_cords(
            probe, nodes, {.ni = s.nx + 1, .nj = s.ny + 1, .k = s.cord_k, .stride = s.cord_stride},
            [&](int i, int j) { return blk.node(i, j, kl); });
      // Compression specimens are cut from the tyre, so each cord ends on a free lateral face,
      // where its tension must vanish (traction-free end; the load enters the cord by shear over
      // the shear-lag length, [KM07] §8: "the cords are attached only in the common nodes").
      // A shared-node end segment instead pulls its full E A eps on one side-face node: with
      // the lateral (Poisson) expansion of z compression that is up to ~400 N (eps ~ 50 %) at
      // 60 % strain, which drags the cord-layer nodes of the free face ~4 mm inwards, wrinkles
      // the face between the cord layers until the folds snap (kinetic energy 0.19 -> 4.0 J in
      // 0.05 ms at 64 % strain, cords releasing 0.5 J), and, being a point load, worsens on
      // refinement (Setup::refined(2) aborted at 61 %). Such segments keep their mass (the
      // fibre volume is there: r and the reduced density are unchanged, 3.5) and carry no force.
      // Tension specimens keep them: there the cords must carry the load into the gripped ends.
      for (std::size_t e = 0; e < probe.size(); ++e) {
        const fe::Index a = probe.node1(e), c = probe.node2(e);
        pairs.push_back({a, c, is_cut_end(a, c)});
      }
      b.cord_angle_deg = fe::diagonal_cord_angle(dx, dy, s.cord_k) * 180.0 / std::numbers::pi;
    } else {
      // Straight cords at the material's angle with the shared-node layout's perpendicular
      // spacing (stride / k cells in y, times cos theta), at exact equal z spacing.
      const double theta_mesh = fe::diagonal_cord_angle(dx, dy, s.cord_k);
      const double spacing = s.cord_stride * dx * std::sin(theta_mesh);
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
           .node_spacing = std::min(dx, dy)});
      // Embedded cords are cut by the lateral faces too: their end segments (ending on a face)
      // carry no force in the compression specimens, as the shared-node ones (measured without
      // it: the embedded prism 15 % stiffer than the shared-node one at 5-60 % strain, the
      // face folding at 74 %).
      for (std::size_t e = 0; e < probe.size(); ++e) {
        const fe::Index a = probe.node1(e), c = probe.node2(e);
        pairs.push_back({a, c, is_cut_end(a, c)});
      }
      b.cord_nodes = sc.nodes;
      b.cord_angle_deg = material.cord_angle_deg - s.specimen_angle_deg;
    }
    for (const auto& p : pairs) {
      double L2 = 0;
      for (int d = 0; d < 3; ++d) L2 += std::pow(nodes.X[d][p.b] - nodes.X[d][p.a], 2);
      b.cord_length += std::sqrt(L2);
    }
  }
  b.volume_fraction = b.cord_length * material.cord_area / b.rubber_volume;
  b.reduced_density = material.reduced_density(b.volume_fraction);

  // --- Sets. Rubber first (sets() order is the energies' order).
  b.rubber = &b.model.add_hexes("rubber", hexes, models::rubber_law(material), b.reduced_density);
  b.rubber->set_step_estimate(s.step_estimate);
  if (std::any_of(pairs.begin(), pairs.end(), [](const CordPair& p) { return !p.cut_end; })) {
    auto cords = std::make_unique<fe::CableSet>("cords", cord_law, b.reduced_density);
    for (const auto& p : pairs)
      if (!p.cut_end) cords->add(nodes, p.a, p.b);
    b.cords = &b.model.add_set(std::move(cords));
  }
  if (std::any_of(pairs.begin(), pairs.end(), [](const CordPair& p) { return p.cut_end; })) {
    // Traction-free cut ends (above): the same cable, mass rho CA L0 (3.2), with a zero
    // stress-strain curve (an LCID card of *MAT_CABLE_DISCRETE_BEAM, 3.1): no force, no step limit.
    models::CableLaw<double> free_end = cord_law;
    free_end.curve_strain = {0.0, 1.0};
    free_end.curve_stress = {0.0, 0.0};
    auto ends = std::make_unique<fe::CableSet>("cord_cut_ends", free_end, b.reduced_density);
    for (const auto& p : pairs)
      if (p.cut_end) ends->add(nodes, p.a, p.b);
    b.model.add_set(std::move(ends));
  }

  // --- Wave transit (bar speed of the rubber, E = 2 mu (1 + nu)) sets the default ramp.
  const double mu = models::rubber_shear_modulus(material);
  const double c_bar = std::sqrt(2.0 * mu * (1.0 + material.nu) / b.reduced_density);
  b.transit_time = b.gauge_length / c_bar;

  // --- Loading.
  fe::NodeSet solid_nodes(static_cast<std::size_t>(n_solid));
  for (fe::Index i = 0; i < n_solid; ++i) solid_nodes[static_cast<std::size_t>(i)] = i;
  if (is_tension(s.test)) {
    // §4: both ends pulled at constant speed, displacements perpendicular to tension fixed.
    b.ramp_time = s.ramp_time > 0 ? s.ramp_time : (s.speed > 1.0 ? 4.0 : 1.0) * b.transit_time;
    const unsigned lateral =
        s.test == Test::tension_x ? (fe::kDofY | fe::kDofZ) : (fe::kDofX | fe::kDofZ);
    b.model.bc().prescribe_velocity(b.load_nodes, b.load_dof,
                                    fe::smooth_ramp(s.speed, b.ramp_time));
    b.model.bc().prescribe_velocity(b.support_nodes, b.load_dof,
                                    fe::smooth_ramp(-s.speed, b.ramp_time));
    b.model.bc().fix(b.load_nodes, lateral);
    b.model.bc().fix(b.support_nodes, lateral);
    const double per_end = 0.5 * s.max_strain * b.gauge_length;
    b.t_end = per_end >= 0.5 * s.speed * b.ramp_time ? per_end / s.speed + 0.5 * b.ramp_time
                                                     : b.ramp_time;
  } else {
    // §5: rigid walls with the measured static friction 0.778 on both faces; every solid node
    // is a slave so that a bulging side that folds onto a platen is caught too.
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
      b.ramp_time = s.ramp_time > 0 ? s.ramp_time : (s.speed > 1.0 ? 4.0 : 1.0) * b.transit_time;
      top.motion = fe::RigidWall::Motion::prescribed_velocity;
      top.velocity = s.speed;
      top.velocity_of_time = fe::smooth_ramp(s.speed, b.ramp_time);
      const double d = s.max_strain * b.gauge_length;
      b.t_end = d >= 0.5 * s.speed * b.ramp_time ? d / s.speed + 0.5 * b.ramp_time : b.ramp_time;
    }
    b.top_wall =
        &b.model.add_constraint(std::make_unique<fe::RigidWall>("platen", top, solid_nodes));
  }
  // Embedded-node kinematics after the walls (calib/fe/embedded.hpp).
  if (s.cords == CordPlacement::embedded && b.cords) {
    const std::vector<fe::Index> conn = flat_connectivity(hexes);
    auto tie = std::make_unique<fe::EmbeddedCords>(nodes, conn, b.cord_nodes);
    tie->couple(*b.cords);
    b.model.add_constraint(std::move(tie));
  }
  return b;
}

// ---------------------------------------------------------------------------------------------
// Simulate.

namespace {

// Cord force through the mid-plane of the gauge (reference coordinates), along the load: the
// cords' part of the section force ([KM07] Fig. 6a records the middle cross-section).
double cord_section_force(const Built& b) {
  if (!b.cords) return 0.0;
  const fe::Nodes& n = b.model.nodes();
  const int d = b.load_dof;
  const double mid = 0.5 * b.gauge_length;
  double F = 0;
  const fe::CableSet& c = *b.cords;
  for (std::size_t e = 0; e < c.size(); ++e) {
    const fe::Index a = c.node1(e), bb = c.node2(e);
    const double Xa = n.X[d][a], Xb = n.X[d][bb];
    if ((Xa - mid) * (Xb - mid) > 0 || Xa == Xb) continue;
    if (std::max(Xa, Xb) == mid)
      continue;  // a cable ending on the plane is counted once, by its neighbour
    const double L = c.length(e);
    if (!(L > 0)) continue;
    const double comp = std::abs(n.x[d][bb] - n.x[d][a]) / L;
    F += c.force(e) * comp;
  }
  return F;
}

// Kinetic energy of v - v_affine (RunStats::kinetic_internal_max). Tension: the ends move at
// +-v_end along the load, v_affine = v_end (2 X / L - 1); compression: the platen at v_end
// (towards -z), v_affine = -v_end Z / H along z. Mid-step velocities: a check, not a balance.
double excess_kinetic_energy(const Built& b, double v_end) {
  const fe::Nodes& n = b.model.nodes();
  const int d = b.load_dof;
  const double L = b.gauge_length;
  const bool tension = is_tension(b.setup.test);
  double ke = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!(n.m[i] > 0)) continue;
    double e2 = 0;
    for (int c = 0; c < 3; ++c) {
      double va = 0;
      if (c == d) va = tension ? v_end * (2.0 * n.X[d][i] / L - 1.0) : -v_end * n.X[d][i] / L;
      e2 += (n.v[c][i] - va) * (n.v[c][i] - va);
    }
    ke += 0.5 * n.m[i] * e2;
  }
  return ke;
}

// Inertia of the start-up ramp (quasi-static tests, explicit path). While the driven end
// accelerates at a(t), the affine velocity field of the prescribed motion accelerates with it,
// a(X) = a phi(X) (tension: phi = 2 X / L - 1, both ends at +-v; compression: phi = Z / H, the
// support fixed), and the axial force varies along the specimen as the momentum balance of a
// uniformly driven bar requires: N(X) = F_driven - integral_X^L rho A a phi ds. The nominal
// strain is the elongation over L, i.e. the mean strain, so the quasi-static force that goes
// with it is the mean force: (1/L) integral_0^L N dX = F_driven - a integral_0^L rho A phi(s) s / L
// ds (order of integration swapped). This is Rayleigh's effective mass of a spring with distributed
// mass (The Theory of Sound, vol. 1; the "m/3 of the spring" of textbook vibration): if every point
// moves with the static (here affine) shape, the distributed mass acts as a lumped mass at the
// driven end, weighted by that shape. Continuous bar: m/6 in tension (integral of (2u - 1) u over
// [0, 1] = 1/6), m/3 in compression (integral of u^2 = 1/3). Here from the model's lumped nodal
// masses (rubber and cords, embedded cord masses already moved to their host nodes by
// initialize()):
//   m_eff = sum_i m_i phi(X_i) X_i / L,  F_quasi-static = F_driven - m_eff a(t),
// the driven-end nodes (X = L, phi = 1) entering with their full mass, since the reaction or
// wall force includes their own m a. First order (long-wavelength): exact for the affine field,
// what is left is the ramp's free wave, which the ramp of several transits keeps small.
// Within the first transits the field is not yet affine and the corrected force undershoots
// (tension_y with cords at 10 m/s: down to -0.008 MPa below 1e-4 strain, uncorrected up to +0.016).
// Impacts are not corrected: their force is the measured dynamic one; nor is the compression
// support_force column (a second load cell, recorded as measured).
double affine_effective_mass(const Built& b) {
  const fe::Nodes& n = b.model.nodes();
  const int d = b.load_dof;
  const double L = b.gauge_length;
  const bool tension = is_tension(b.setup.test);
  double m_eff = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double u = n.X[d][i] / L;
    m_eff += n.m[i] * (tension ? 2.0 * u - 1.0 : u) * u;
  }
  return m_eff;
}

void write_frame(fe::PvdSeries& series, const Built& b, const std::vector<fe::Index>& conn,
                 double t) {
  fe::VtuFrame frame(b.model.nodes());
  frame.add_hexes(conn);
  const auto sig = b.rubber->element_cauchy(b.model.nodes());
  auto& f = frame.cell_field("stress", 6).hex;
  f.reserve(sig.size() * 6);
  for (const auto& s : sig) f.insert(f.end(), s.begin(), s.end());
  if (b.cords) frame.add_cables(*b.cords);
  series.add(t, frame);
}

}  // namespace

std::vector<fe::Index> flat_connectivity(const fe::HexConnectivity& hexes) {
  std::vector<fe::Index> c;
  c.reserve(hexes.size() * 8);
  for (const auto& h : hexes) c.insert(c.end(), h.begin(), h.end());
  return c;
}

namespace detail {  // for the static path (static_simulate.hpp): one definition of each measurement
double cord_mid_section_force(const Built& b) { return cord_section_force(b); }
void write_vtu_frame(fe::PvdSeries& series, const Built& b, const std::vector<fe::Index>& conn,
                     double t) {
  write_frame(series, b, conn, t);
}
}  // namespace detail

namespace {

// The fundamental state of a rubber-only block or cylinder between frictionless walls is the
// homogeneous uniaxial compression of its law (models/homogeneous.hpp): a run whose nominal
// stress leaves it has bifurcated (docs/prism-bifurcation.md). Judged from the same start as the
// load drop; a law without a homogeneous state there (a MAT_027 volumetric term that is not
// convex, homogeneous.hpp) is not judged.
void judge_homogeneous_path(const models::MaterialSet& m, const Setup& setup,
                            const std::vector<double>& strain, const std::vector<double>& stress,
                            QuasiStaticVerdict& verdict) {
  const QuasiStaticLimits lim;
  const models::RubberLaw law = models::rubber_law(m);
  auto closed = [&](double e) {
    return std::visit(
        [&](const auto& l) {
          return -models::homogeneous_compressible(models::Mode::uniaxial, l, 1.0 - e).P;
        },
        law);
  };
  try {
    for (std::size_t i = 0; i < strain.size(); ++i) {
      if (strain[i] < lim.load_drop_from * setup.max_strain || !(strain[i] < 1.0)) continue;
      const double ref = closed(strain[i]);
      const double d = stress[i] / ref - 1.0;
      if (std::abs(d) > lim.homogeneous_path) {
        char what[200];
        std::snprintf(what, sizeof what,
                      "nominal stress %.4g MPa is %+.1f %% off the homogeneous closed form %.4g "
                      "MPa (limit %.0f %%)",
                      stress[i], 100 * d, ref, 100 * lim.homogeneous_path);
        verdict.lose(QuasiStaticLoss::left_homogeneous_path, strain[i], what);
        return;
      }
    }
  } catch (const std::exception&) {}
}

}  // namespace

Result simulate(const models::MaterialSet& material, const Setup& setup,
                const SimulateOptions& options) {
  if (setup.solver == Solver::static_equilibrium) {
#ifdef CALIB_HAVE_FE_STATIC
    return detail::simulate_static(material, setup, options);  // static_simulate.cpp
#else
    throw std::invalid_argument(
        "specimens::simulate: this build has no calib/fe/static (static-equilibrium path)");
#endif
  }
  if (options.threads < 0) throw std::invalid_argument("specimens::simulate: threads must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  Built b = build(material, setup);
  fe::Model& model = b.model;
  // One run on several threads (SimulateOptions::threads): the hex set's batches in parallel
  // whatever its size, and this thread's OpenMP team size set for the run and restored after.
  struct TeamSize {
    int saved = 0;
    explicit TeamSize(int n) {
#ifdef _OPENMP
      if (n > 0) saved = omp_get_max_threads(), omp_set_num_threads(n);
#else
      (void)n;
#endif
    }
    ~TeamSize() {
#ifdef _OPENMP
      if (saved > 0) omp_set_num_threads(saved);
#endif
    }
    TeamSize(const TeamSize&) = delete;
    TeamSize& operator=(const TeamSize&) = delete;
  } team(options.threads);
  if (options.threads > 1) b.rubber->set_min_parallel_batches(1);
  model.initialize();
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const bool impact = is_impact(setup.test);
  const bool tension = is_tension(setup.test);
  const double ramp_mass = impact ? 0.0 : affine_effective_mass(b);  // g; see affine_effective_mass
  // Output bins: the measured force is averaged over each bin (impulse / time), which is what
  // a load cell behind a filter reports and removes the step-to-step chatter of a kinematic
  // contact; the displacement is averaged the same way (time-weighted), so the pair is
  // consistent. Bin width: t_end / (points - 1) (quasi-static), or the time the impactor
  // would need for max_displacement / (points - 1) at its initial speed (impacts).
  const int np = setup.output_points;
  const double bin = impact ? setup.max_displacement / setup.speed / (np - 1) : b.t_end / (np - 1);
  std::vector<double> c_time{0.0}, c_disp{0.0}, c_force{0.0}, c_cord{0.0}, c_vel, c_ke{0.0},
      c_support{0.0};
  // Per output point the largest excess KE / IE sampled in its bin (the verdict's criterion:
  // c_ke keeps the bin's last sample, a spike inside a bin must still trip it).
  std::vector<double> c_ke_max{0.0};
  double bin_ke_max = 0.0;
  if (impact) c_vel.push_back(setup.speed);
  double acc_t = 0, acc_f = 0, acc_d = 0, acc_c = 0, acc_time = 0, acc_v = 0, acc_s = 0;
  double ke_ie_max = 0, ke_ie_raw_max = 0, last_ke_ie = 0, cord_share = 0, cord_force_max = 0;
  bool share_taken = false;
  const double share_disp = setup.cord_share_strain * b.gauge_length;
  const std::vector<fe::Index> conn =
      (options.vtu_dir ? flat_connectivity(b.rubber->connectivity()) : std::vector<fe::Index>{});
  std::optional<fe::PvdSeries> series;
  if (options.vtu_dir) series.emplace(*options.vtu_dir, to_string(setup.test));
  const double frame_dt = (impact ? setup.max_displacement / setup.speed * 1.5 : b.t_end) /
                          std::max(1, options.vtu_frames - 1);
  double next_frame = 0.0;

  // One output point: the time-weighted means of the bin just ended.
  auto close_bin = [&] {
    c_time.push_back(acc_t / acc_time);
    c_disp.push_back(acc_d / acc_time);
    c_force.push_back(acc_f / acc_time);
    c_cord.push_back(acc_c / acc_time);
    c_ke.push_back(last_ke_ie);
    c_ke_max.push_back(bin_ke_max);
    bin_ke_max = 0.0;
    c_support.push_back(acc_s / acc_time);
    if (impact) c_vel.push_back(acc_v / acc_time);
    acc_t = acc_f = acc_d = acc_c = acc_time = acc_v = acc_s = 0;
  };
  auto measure = [&](fe::Model& m) {
    const double dt = m.dt();
    if (!(dt > 0)) {
      if (series && next_frame <= 0.0) write_frame(*series, b, conn, 0.0), next_frame = frame_dt;
      return;
    }
    const double t = m.output_time();
    double disp = 0, force = 0, vel = 0, vel_load = 0, support = 0;
    if (tension) {
      disp = 2.0 * b.prescribed_displacement(t);  // elongation: both ends move
      force = m.reaction(b.load_nodes)[b.load_dof];
      vel_load = m.nodes().v[b.load_dof][b.load_nodes.front()];
    } else {
      disp = b.top_wall->displacement() - b.top_wall->velocity() * dt;
      force = b.top_wall->force();
      // The fixed support's force too: under an impact it differs from the platen's by the
      // rate of the specimen's momentum (F_support - F_platen = -dp/dt), i.e. it is what a load
      // cell under the specimen reads; quasi-statically the two are equal.
      support = b.bottom_wall->force();
      vel = b.top_wall->velocity();
      vel_load = vel;
    }
    if (!impact)
      force -= ramp_mass * ramp_acceleration(setup.speed, b.ramp_time, t);  // g mm/ms^2 = N
    const double cord = tension ? cord_section_force(b) : 0.0;
    if (b.cords)
      for (double F : b.cords->forces()) cord_force_max = std::max(cord_force_max, F);
    // Kinetic / internal after 10 % of the loading (quasi-static check).
    const auto& E = m.energies();
    if (!impact && disp > 0.1 * setup.max_strain * b.gauge_length && E.internal > 0 &&
        m.steps() % 10 == 0) {
      ke_ie_raw_max = std::max(ke_ie_raw_max, E.kinetic / E.internal);
      last_ke_ie = excess_kinetic_energy(b, vel_load) / E.internal;
      ke_ie_max = std::max(ke_ie_max, last_ke_ie);
      bin_ke_max = std::max(bin_ke_max, last_ke_ie);
    }
    if (tension && !share_taken && disp >= share_disp) {
      share_taken = true;
      cord_share = force != 0 ? cord / force : 0.0;
    }
    acc_t += t * dt, acc_d += disp * dt, acc_f += force * dt, acc_c += cord * dt, acc_v += vel * dt,
        acc_s += support * dt, acc_time += dt;
    const double t_next = bin * static_cast<double>(c_time.size());
    if (t >= t_next - 1e-12 * bin) close_bin();
    if (series && m.time() >= next_frame) {
      write_frame(*series, b, conn, m.time());
      next_frame += frame_dt;
    }
    if (impact && (disp >= setup.max_displacement || (vel <= 0.0 && disp > 0.0))) m.stop();
    if (options.progress) options.progress(m.time() / b.t_end);
  };
  const fe::RunStats rs = model.run(b.t_end, fe::Output::every_steps(1), measure);
  if (acc_time > 0.5 * bin) close_bin();  // last partial bin

  Result r;
  if (impact) {
    std::vector<double> load(c_force.size()), support_load(c_support.size());
    for (std::size_t i = 0; i < load.size(); ++i)
      load[i] = c_force[i] / 1e3, support_load[i] = c_support[i] / 1e3;
    r.curve.columns = {{"displacement", "displacement", "mm", c_disp},
                       {"load", "force", "kN", load},
                       {"time", "time", "ms", c_time},
                       {"velocity", "velocity", "m/s", c_vel},
                       {"support_load", "force", "kN", support_load}};
  } else {
    std::vector<double> strain(c_disp.size()), stress(c_force.size());
    for (std::size_t i = 0; i < strain.size(); ++i) {
      strain[i] = c_disp[i] / b.gauge_length;
      stress[i] = c_force[i] / b.area0;
    }
    r.curve.columns = {{"strain", "strain", "-", strain},
                       {"stress", "stress", "MPa", stress},
                       {"force", "force", "N", c_force},
                       {"displacement", "displacement", "mm", c_disp},
                       {"time", "time", "ms", c_time}};
    if (tension)
      r.curve.columns.push_back({"cord_force", "force", "N", c_cord});
    else
      r.curve.columns.push_back({"support_force", "force", "N", c_support});
    r.curve.columns.push_back({"kinetic_internal", "ratio", "-", c_ke});
    r.stats.verdict = judge_quasi_static(strain, stress, c_ke_max, setup.max_strain);
    if (!tension && setup.friction == 0.0 && !b.cords)
      judge_homogeneous_path(material, setup, strain, stress, r.stats.verdict);
  }
  RunStats& st = r.stats;
  st.steps = rs.steps;
  st.wall_seconds = rs.wall_seconds;
  st.build_seconds = build_seconds;
  st.t_end = rs.t_end;
  st.dt_first = rs.dt_first;
  st.dt_smallest = rs.dt_smallest;
  st.energy_error = rs.energy_error;
  st.kinetic_internal_max = ke_ie_max;
  st.kinetic_internal_raw_max = ke_ie_raw_max;
  st.cord_force_share = cord_share;
  st.cord_force_max = cord_force_max;
  st.volume_fraction = b.volume_fraction;
  st.reduced_density = b.reduced_density;
  st.cord_angle_deg = b.cord_angle_deg;
  st.hexes = b.rubber->size();
  st.cables = b.cords ? b.cords->size() : 0;
  st.nodes = model.nodes().size();
  st.cord_length = b.cord_length;
  st.rubber_volume = b.rubber_volume;
  st.area0 = b.area0;
  st.gauge_length = b.gauge_length;
  return r;
}

}  // namespace calib::specimens
