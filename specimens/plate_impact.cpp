// [KM07] section 7: tyre ribbon on a clamped aluminium plate (see plate_impact.hpp).
#include "specimens/plate_impact.hpp"

#include "calib/fe/mesh.hpp"
#include "calib/fe/vtu.hpp"
#include "models/rubber_law.hpp"
#include "specimens/meshes.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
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

double node_set_kinetic(const fe::Nodes& nodes, const fe::NodeSet& set) {
  double e = 0;
  for (fe::Index i : set)
    e += 0.5 * nodes.m[i] *
         (nodes.v[0][i] * nodes.v[0][i] + nodes.v[1][i] * nodes.v[1][i] +
          nodes.v[2][i] * nodes.v[2][i]);
  return e;
}

std::array<double, 2> quad_centre(const fe::Nodes& nodes, const fe::Quad& q) {
  std::array<double, 2> c{0, 0};
  for (fe::Index i : q)
    for (int d = 0; d < 2; ++d) c[d] += 0.25 * nodes.X[d][i];
  return c;
}

// Same temporary + rename discipline as calib/fe/vtu.cpp (no reader sees a partial file).
void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("plate_impact: cannot open " + tmp.string());
    out << text;
    out.close();
    if (!out) throw std::runtime_error("plate_impact: write failed for " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

// The plate as VTK_QUAD (9) cells: fe::VtuFrame writes hexes and lines only.
std::string plate_vtu(const PlateImpactModel& b) {
  const fe::Nodes& n = b.model.nodes();
  const fe::ShellSet& sh = *b.plate;
  std::string s;
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
  s += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", b.plate_nodes.size(),
                   b.quads.size());
  std::vector<fe::Index> local(n.size(), -1);
  for (std::size_t k = 0; k < b.plate_nodes.size(); ++k)
    local[b.plate_nodes[k]] = static_cast<fe::Index>(k);
  s += "<PointData Vectors=\"displacement\">\n<DataArray type=\"Float64\" Name=\"displacement\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (fe::Index i : b.plate_nodes)
    s += fmt::format("{:.6g} {:.6g} {:.6g}\n", n.x[0][i] - n.X[0][i], n.x[1][i] - n.X[1][i],
                     n.x[2][i] - n.X[2][i]);
  s += "</DataArray>\n</PointData>\n<CellData Scalars=\"plastic_strain_distal\">\n";
  for (int side : {-1, 1}) {
    s += fmt::format("<DataArray type=\"Float64\" Name=\"plastic_strain_{}\" format=\"ascii\">\n",
                     side < 0 ? "distal" : "near");
    for (std::size_t e = 0; e < sh.size(); ++e)
      s += fmt::format("{:.6g}\n", sh.surface_plastic_strain(static_cast<fe::Index>(e), side));
    s += "</DataArray>\n";
  }
  s += "<DataArray type=\"Float64\" Name=\"strain_distal\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (std::size_t e = 0; e < sh.size(); ++e) {
    const auto eps = sh.surface_strain(static_cast<fe::Index>(e), -1);
    s += fmt::format("{:.6g} {:.6g} {:.6g}\n", eps[0], eps[1], eps[2]);
  }
  s += "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (fe::Index i : b.plate_nodes)
    s += fmt::format("{:.8g} {:.8g} {:.8g}\n", n.x[0][i], n.x[1][i], n.x[2][i]);
  s += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (const auto& q : b.quads)
    s += fmt::format("{} {} {} {}\n", local[q[0]], local[q[1]], local[q[2]], local[q[3]]);
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < b.quads.size(); ++e) s += fmt::format("{}\n", 4 * (e + 1));
  s += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < b.quads.size(); ++e) s += "9\n";
  s += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

std::string pvd(const std::vector<std::pair<double, std::string>>& frames) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : frames)
    s += fmt::format("<DataSet timestep=\"{}\" file=\"{}\"/>\n", t, f);
  s += "</Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace

PlateImpactModel build_plate_impact(const models::MaterialSet& material,
                                    const PlateImpactSetup& s) {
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

  fe::ModelOptions mo;
  mo.tssfac = s.tssfac;
  PlateImpactModel b{fe::Model(mo)};
  fe::Nodes& nodes = b.model.nodes();

  // --- Ribbon, built centred at the origin in its own axes (x' long, y' wide, z' deep), then
  // turned into the impact position (plate_impact.hpp: our reading of section 7.1's (0, 0, 30)).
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

  // --- Cords (section 7.2, Fig. 11; docs/theory.md 3.4): shared-node cables in 8 layers.
  const models::CableLaw<double> cord_law{material.cord_E, material.cord_area};
  std::vector<std::pair<fe::Index, fe::Index>> pairs;
  if (s.cord_layers > 0) {
    fe::CableSet probe("probe", cord_law, 1.0);
    for (int kl : layer_planes(s.ribbon_nz, s.cord_layers))
      fe::add_diagonal_cords(
          probe, nodes,
          {.ni = s.ribbon_nx + 1, .nj = s.ribbon_ny + 1, .k = s.cord_k, .stride = s.cord_stride},
          [&](int i, int j) { return blk.node(i, j, kl); });
    for (std::size_t e = 0; e < probe.size(); ++e) {
      pairs.emplace_back(probe.node1(e), probe.node2(e));
      b.cord_length += probe.reference_length(e);
    }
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
  if (!pairs.empty()) {
    auto cords = std::make_unique<fe::CableSet>("cords", cord_law, b.reduced_density);
    for (const auto& [p, q] : pairs) cords->add(nodes, p, q);
    b.cords = &b.model.add_set(std::move(cords));
  }

  // --- Plate (section 7.1, 7.2): clamped free span, mid-surface Z = 0.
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

  // Gauge elements (Fig. 12): right of the centre node; centres 100.75 mm from the +X edge.
  const int nc = s.plate_elements / 2, ncy = s.plate_elements_along_y() / 2;
  const double h = s.plate_span / s.plate_elements;
  const int i_far = std::max(0, static_cast<int>(std::floor((s.plate_span - 100.75) / h)));
  b.gauge_elements = {plate.element(nc, ncy - 1), plate.element(nc, ncy),
                      plate.element(i_far, ncy - 1), plate.element(i_far, ncy)};

  // --- Contact (section 7.2; docs/theory.md 7.1-7.4): all ribbon surface nodes on the shells.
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

  // --- Initial velocity along the ribbon axis, then masses and the impact energy.
  b.model.set_initial_velocity(b.ribbon_nodes,
                               {s.velocity * ex[0], s.velocity * ex[1], s.velocity * ex[2]});
  b.model.initialize();
  b.ribbon_mass = node_set_mass(nodes, b.ribbon_nodes);
  b.plate_mass = node_set_mass(nodes, b.plate_nodes);
  b.kinetic_energy0 = node_set_kinetic(nodes, b.ribbon_nodes);
  return b;
}

PlateImpactResult run_plate_impact(const models::MaterialSet& material, const PlateImpactSetup& s,
                                   const PlateImpactRunOptions& options) {
  PlateImpactModel b = build_plate_impact(material, s);
  fe::Model& model = b.model;
  const fe::Nodes& nodes = model.nodes();
  PlateImpactResult r;
  r.setup = s;
  r.ribbon_mass = b.ribbon_mass, r.plate_mass = b.plate_mass, r.kinetic_energy0 = b.kinetic_energy0;
  r.reduced_density = b.reduced_density, r.volume_fraction = b.volume_fraction,
  r.cord_angle_deg = b.cord_angle_deg;
  r.hexes = b.hexes.size(), r.cables = b.cords ? b.cords->size() : 0, r.shells = b.quads.size();
  r.nodes = nodes.size(), r.slaves = b.slaves.size();

  auto set_index = [&](const fe::ForceSet* p) -> long {
    for (std::size_t k = 0; k < model.sets().size(); ++k)
      if (model.sets()[k].get() == p) return static_cast<long>(k);
    return -1;
  };
  const long i_rubber = set_index(b.rubber), i_cords = set_index(b.cords),
             i_plate = set_index(b.plate);
  auto per_set = [](const fe::EnergyReport& E, long k) {
    return k >= 0 && static_cast<std::size_t>(k) < E.internal_per_set.size()
               ? E.internal_per_set[static_cast<std::size_t>(k)]
               : 0.0;
  };

  PlateImpactHistory& H = r.history;
  double next_sample = 0.0, next_progress = 0.1;
  std::size_t next_vtu = 0;
  bool in_contact = false;
  double t_on = 0.0;
  std::vector<std::pair<double, double>> raw;
  std::vector<std::pair<double, std::string>> ribbon_frames, plate_frames;
  std::optional<fe::PvdSeries> ribbon_series;
  std::vector<fe::Index> hex_conn;
  if (options.vtu_dir) {
    ribbon_series.emplace(*options.vtu_dir, "ribbon");
    for (const auto& hx : b.hexes) hex_conn.insert(hex_conn.end(), hx.begin(), hx.end());
  }
  bool first_seen = false;
  std::vector<std::pair<double, double>> force_trace;  // (t, |contact force|) every step
  double max_pen = 0.0;
  // Penetration-weighted slave position per step in contact (t, sum w X, sum w Y, sum w): where
  // each contact phase happened (section 7.3: initial vs secondary impact area).
  std::vector<std::array<double, 4>> where_trace;
  // Per step: the contact force split and friction state (ContactPhase, friction fields).
  struct FrictionSample {
    double t;
    std::array<double, 3> fn, ft;
    double stick, all, slip_w, e_fric;
  };
  std::vector<FrictionSample> fric_trace;
  std::array<double, 3> f_prev{0, 0, 0};
  double t_prev = 0.0;
  bool have_prev = false;
  auto centroid = [&](const fe::NodeSet& set) {
    std::array<double, 3> c{0, 0, 0};
    for (fe::Index i : set)
      for (int d = 0; d < 3; ++d) c[d] += nodes.x[d][i] / static_cast<double>(set.size());
    return c;
  };
  // Angle of the ribbon's long axis (back -> front face centroids) to the plate, + = nose down.
  auto pitch = [&] {
    const auto f = centroid(b.ribbon_front), k = centroid(b.ribbon_back);
    return std::atan2(k[2] - f[2], std::hypot(f[0] - k[0], f[1] - k[1])) * 180.0 / std::numbers::pi;
  };

  auto callback = [&](fe::Model& m) {
    const double t = m.output_time();
    const int act = b.contact->active();
    if (act > 0 && !in_contact) in_contact = true, t_on = t;
    if (act == 0 && in_contact) in_contact = false, raw.emplace_back(t_on, t);
    if (act > 0 && !first_seen) first_seen = true, r.first_contact = t;
    double pen_now = 0.0;
    std::array<double, 4> where{t, 0, 0, 0};
    if (act > 0)
      for (std::size_t k = 0; k < b.slaves.size(); ++k) {
        const double pen = b.contact->penetration(k);
        pen_now = std::max(pen_now, pen);
        if (pen > 0) {
          where[1] += pen * nodes.x[0][b.slaves[k]], where[2] += pen * nodes.x[1][b.slaves[k]],
              where[3] += pen;
        }
        if (pen > max_pen) {
          max_pen = pen, r.max_penetration_time = t;
          const fe::Index i = b.slaves[k];
          r.max_penetration_at = {nodes.x[0][i], nodes.x[1][i], nodes.x[2][i]};
        }
      }
    if (where[3] > 0) where_trace.push_back(where);
    if (b.contact->gap_contacts() > r.gap_contacts) {
      if (r.gap_contacts == 0) r.gap_first = t;
      r.gap_last = t, r.gap_contacts = b.contact->gap_contacts();
    }
    {
      const auto f = b.contact->slave_force();
      force_trace.emplace_back(t, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
      // Contact impulse on the ribbon (trapezoidal in the force-evaluation times t^n).
      if (have_prev)
        for (int d = 0; d < 3; ++d) r.impulse[d] += 0.5 * (f_prev[d] + f[d]) * (t - t_prev);
      f_prev = f, t_prev = t, have_prev = true;
      fric_trace.push_back({t, b.contact->normal_force(), b.contact->tangential_force(),
                            b.contact->normal_sticking(), b.contact->normal_total(),
                            b.contact->slip_weighted(), b.contact->friction_energy()});
    }
    const fe::EnergyReport& E = m.energies();
    r.energy_error = std::max(r.energy_error, E.relative_error());
    for (int g = 0; g < 4; ++g) {
      const double eps = b.plate->surface_strain(b.gauge_elements[g], -1)[b.gauge_component[g]];
      if (std::abs(eps) > std::abs(r.peak_strain[g])) r.peak_strain[g] = eps, r.peak_time[g] = t;
    }
    const double ie_rib = per_set(E, i_rubber) + per_set(E, i_cords), ie_pl = per_set(E, i_plate);
    const double ke_pl =
        node_set_kinetic(nodes, b.plate_nodes) + b.plate_rotations->kinetic_energy();
    r.ie_ribbon_peak = std::max(r.ie_ribbon_peak, ie_rib);
    r.ie_plate_peak = std::max(r.ie_plate_peak, ie_pl);
    if (ke_pl > r.ke_plate_peak)
      r.ke_plate_peak = ke_pl, r.t_ke_plate_peak = t, r.ie_plate_at_ke_peak = ie_pl;
    r.ke_plate_rot_peak = std::max(r.ke_plate_rot_peak, b.plate_rotations->kinetic_energy());
    if (t >= next_sample - 1e-12 || m.time() >= s.t_end - 1e-12) {  // and the final cycle
      next_sample += s.sample_dt;
      H.t.push_back(t);
      H.ke_ribbon.push_back(node_set_kinetic(nodes, b.ribbon_nodes));
      H.ke_plate.push_back(ke_pl);
      H.ke_plate_rot.push_back(b.plate_rotations->kinetic_energy());
      H.ie_ribbon.push_back(ie_rib);
      H.ie_plate.push_back(ie_pl);
      H.sliding.push_back(b.contact->sliding_energy());
      H.friction.push_back(b.contact->friction_energy());
      H.hourglass.push_back(E.hourglass);
      H.total.push_back(E.total());
      H.balance.push_back(E.balance_error());
      const auto f = b.contact->slave_force();
      H.contact_force.push_back(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
      H.active.push_back(act);
      H.penetration.push_back(pen_now);
      for (int g = 0; g < 4; ++g)
        H.sg[g].push_back(b.plate->surface_strain(b.gauge_elements[g], -1)[b.gauge_component[g]]);
      H.pitch_deg.push_back(pitch());
    }
    if (options.vtu_dir && next_vtu < s.vtu_times.size() && t >= s.vtu_times[next_vtu] - 1e-9) {
      while (next_vtu < s.vtu_times.size() && t >= s.vtu_times[next_vtu] - 1e-9) ++next_vtu;
      fe::VtuFrame frame(nodes);
      frame.add_hexes(hex_conn);
      frame.set_hex_field("stress", b.rubber->element_cauchy(nodes));
      if (b.cords) frame.add_cables(*b.cords);
      r.vtu_files.push_back(ribbon_series->add(t, frame).string());
      const std::string name = fmt::format("plate_{:06d}.vtu", plate_frames.size());
      write_text_atomically(*options.vtu_dir / name, plate_vtu(b));
      plate_frames.emplace_back(t, name);
      write_text_atomically(*options.vtu_dir / "plate.pvd", pvd(plate_frames));
      r.vtu_files.push_back((*options.vtu_dir / name).string());
    }
    if (options.progress && t >= next_progress) {
      next_progress += 0.1;
      options.progress(t, m.steps());
    }
  };
  const fe::RunStats st = model.run(s.t_end, fe::Output::every_steps(1), callback);
  if (in_contact) raw.emplace_back(t_on, model.output_time());

  // Contact intervals (see the header): merge short separations, then drop short blips.
  auto clean = [](const std::vector<std::pair<double, double>>& in) {
    std::vector<std::pair<double, double>> merged, out;
    for (const auto& iv : in) {
      if (!merged.empty() && iv.first - merged.back().second < 0.02)
        merged.back().second = iv.second;
      else
        merged.push_back(iv);
    }
    for (const auto& iv : merged)
      if (iv.second - iv.first >= 0.02) out.push_back(iv);
    return out;
  };
  r.contact_intervals = clean(raw);
  // Sliding-contact phases: the contact force averaged over 0.02 ms windows (the per-step force
  // is spiky: single nodes hitting segment edges) above 10 % of its largest window mean.
  {
    std::vector<std::pair<double, double>> mean;  // (window start, mean force)
    std::size_t k0 = 0;
    while (k0 < force_trace.size()) {
      std::size_t k1 = k0;
      double acc = 0.0;
      while (k1 < force_trace.size() && force_trace[k1].first < force_trace[k0].first + 0.02)
        acc += force_trace[k1++].second;
      mean.emplace_back(force_trace[k0].first, acc / static_cast<double>(k1 - k0));
      k0 = k1;
    }
    for (const auto& [t, f] : mean) r.peak_contact_force = std::max(r.peak_contact_force, f);
    std::vector<std::pair<double, double>> fraw;
    bool on = false;
    double ton = 0.0;
    for (std::size_t k = 0; k < mean.size(); ++k) {
      const bool now = mean[k].second > 0.1 * r.peak_contact_force;
      if (now && !on) on = true, ton = mean[k].first;
      if (!now && on) on = false, fraw.emplace_back(ton, mean[k].first);
    }
    if (on) fraw.emplace_back(ton, force_trace.back().first);
    r.force_intervals = clean(fraw);
  }
  r.steps = st.steps, r.wall_seconds = st.wall_seconds, r.dt_first = st.dt_first,
  r.dt_smallest = st.dt_smallest;
  r.energy_error_end = st.energy_error;
  r.max_penetration = b.contact->max_penetration();
  r.max_penetration_ratio = b.contact->max_penetration_ratio();
  const fe::EnergyReport& E = model.energies();
  r.ke_ribbon_end = node_set_kinetic(nodes, b.ribbon_nodes);
  r.ie_ribbon_end = per_set(E, i_rubber) + per_set(E, i_cords);
  r.ie_plate_end = per_set(E, i_plate);
  r.sliding_end = b.contact->sliding_energy();
  r.friction_end = b.contact->friction_energy();
  r.hourglass_end = E.hourglass;
  r.bulk_viscosity_end = b.rubber->bulk_viscosity_work();

  // Residual plastic strain (section 7.3, Fig. 18; 7.4.2): outermost Gauss points.
  for (std::size_t e = 0; e < b.quads.size(); ++e) {
    const auto id = static_cast<fe::Index>(e);
    const double d = b.plate->surface_plastic_strain(id, -1),
                 n = b.plate->surface_plastic_strain(id, 1);
    if (d > r.max_plastic_distal)
      r.max_plastic_distal = d, r.max_plastic_distal_at = quad_centre(nodes, b.quads[e]);
    if (n > r.max_plastic_near)
      r.max_plastic_near = n, r.max_plastic_near_at = quad_centre(nodes, b.quads[e]);
  }
  for (std::size_t e = 0; e < b.quads.size(); ++e) {
    const auto c = quad_centre(nodes, b.quads[e]);
    if (std::hypot(c[0] - r.max_plastic_distal_at[0], c[1] - r.max_plastic_distal_at[1]) > 30.0)
      r.max_plastic_distal_secondary =
          std::max(r.max_plastic_distal_secondary,
                   b.plate->surface_plastic_strain(static_cast<fe::Index>(e), -1));
  }
  // Measurements behind report.md's "differences over 20 %".
  r.normal_end = r.sliding_end - r.friction_end;
  r.ke_plate_end = H.ke_plate.empty() ? 0.0 : H.ke_plate.back();
  {
    double mx = 0, mv[3] = {0, 0, 0};
    for (fe::Index i : b.ribbon_nodes) {
      mx += nodes.m[i];
      for (int d = 0; d < 3; ++d) mv[d] += nodes.m[i] * nodes.v[d][i];
    }
    for (int d = 0; d < 3; ++d) r.ribbon_velocity_end[d] = mv[d] / mx;
  }
  const double t_loss =
      r.force_intervals.empty() ? model.output_time() : r.force_intervals.back().second;
  if (!H.t.empty()) {
    std::size_t kl = 0;
    while (kl + 1 < H.t.size() && H.t[kl] < t_loss) ++kl;
    r.ke_plate_at_loss = H.ke_plate[kl], r.ke_ribbon_at_loss = H.ke_ribbon[kl],
    r.pitch_at_loss_deg = H.pitch_deg[kl];
    double acc = 0;
    for (std::size_t k = kl; k < H.t.size(); ++k) acc += H.ke_plate[k];
    r.ke_plate_mean_after = acc / static_cast<double>(H.t.size() - kl);
    r.pitch0_deg = H.pitch_deg.front(), r.pitch_end_deg = H.pitch_deg.back();
  }
  for (const auto& [a, e] : r.force_intervals) {
    ContactPhase ph;
    ph.start = a, ph.end = e;
    double w = 0;
    for (const auto& q : where_trace)
      if (q[0] >= a && q[0] <= e) ph.centre[0] += q[1], ph.centre[1] += q[2], w += q[3];
    if (w > 0) ph.centre[0] /= w, ph.centre[1] /= w;
    // Friction state (trapezoidal in the force-evaluation times, as the impulse above).
    std::array<double, 3> In{0, 0, 0}, It{0, 0, 0};
    double i_stick = 0, i_all = 0, e0 = -1, e1 = 0, ws0 = 0, wa0 = 0, ws1 = 0, wa1 = 0;
    for (std::size_t k = 1; k < fric_trace.size(); ++k) {
      const auto &p = fric_trace[k - 1], &q = fric_trace[k];
      if (q.t < a || q.t > e) continue;
      const double dt = q.t - p.t;
      for (int d = 0; d < 3; ++d)
        In[d] += 0.5 * (p.fn[d] + q.fn[d]) * dt, It[d] += 0.5 * (p.ft[d] + q.ft[d]) * dt;
      i_stick += 0.5 * (p.stick + q.stick) * dt, i_all += 0.5 * (p.all + q.all) * dt;
      if (e0 < 0) e0 = p.e_fric;
      e1 = q.e_fric;
      if (q.t <= a + 0.02) ws0 += q.slip_w, wa0 += q.all;
      if (q.t >= e - 0.02) ws1 += q.slip_w, wa1 += q.all;
    }
    ph.normal_impulse = std::hypot(In[0], In[1], In[2]);
    ph.tangential_impulse = std::hypot(It[0], It[1], It[2]);
    ph.friction_work = e0 < 0 ? 0.0 : e1 - e0;
    ph.stick_share = i_all > 0 ? i_stick / i_all : 0.0;
    ph.slip_speed_start = wa0 > 0 ? ws0 / wa0 : 0.0;
    ph.slip_speed_end = wa1 > 0 ? ws1 / wa1 : 0.0;
    r.phases.push_back(ph);
  }
  if (!r.phases.empty())
    for (std::size_t e = 0; e < b.quads.size(); ++e) {
      const auto c = quad_centre(nodes, b.quads[e]);
      std::size_t best = 0;
      for (std::size_t p = 1; p < r.phases.size(); ++p)
        if (std::hypot(c[0] - r.phases[p].centre[0], c[1] - r.phases[p].centre[1]) <
            std::hypot(c[0] - r.phases[best].centre[0], c[1] - r.phases[best].centre[1]))
          best = p;
      const auto id = static_cast<fe::Index>(e);
      r.phases[best].max_plastic_distal =
          std::max(r.phases[best].max_plastic_distal, b.plate->surface_plastic_strain(id, -1));
      r.phases[best].max_plastic_near =
          std::max(r.phases[best].max_plastic_near, b.plate->surface_plastic_strain(id, 1));
    }
  if (options.vtu_dir) write_text_atomically(*options.vtu_dir / "plate.pvd", pvd(plate_frames));
  return r;
}

std::string plate_impact_energy_csv(const PlateImpactResult& r) {
  const auto& H = r.history;
  std::string s =
      "# [KM07] section 7.3 / Fig. 16 energy partition, J; plate KE includes the shell rotary KE; "
      "total = kinetic + "
      "internal + hourglass + sliding; balance = total - initial - external\n"
      "t_ms,projectile_ke,plate_ke,plate_ke_rot,projectile_deformation,plate_deformation,sliding,"
      "friction,hourglass,"
      "total,balance,contact_nodes,contact_force_N,penetration_mm\n";
  for (std::size_t k = 0; k < H.t.size(); ++k)
    s += fmt::format(
        "{:.5f},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.4g},{},{:.5g},{:."
        "4g}\n",
        H.t[k], 1e-3 * H.ke_ribbon[k], 1e-3 * H.ke_plate[k], 1e-3 * H.ke_plate_rot[k],
        1e-3 * H.ie_ribbon[k], 1e-3 * H.ie_plate[k], 1e-3 * H.sliding[k], 1e-3 * H.friction[k],
        1e-3 * H.hourglass[k], 1e-3 * H.total[k], 1e-3 * H.balance[k], H.active[k],
        H.contact_force[k], H.penetration[k]);
  return s;
}

nlohmann::json plate_impact_json(const PlateImpactResult& r) {
  nlohmann::json j;
  const double t0 = r.first_contact;
  j["contact_intervals_ms"] = nlohmann::json::array();
  for (const auto& [a, b] : r.contact_intervals)
    j["contact_intervals_ms"].push_back({a - t0, b - t0});
  j["contact_force_intervals_ms"] = nlohmann::json::array();
  for (const auto& [a, b] : r.force_intervals)
    j["contact_force_intervals_ms"].push_back({a - t0, b - t0});
  j["peak_contact_force_N"] = r.peak_contact_force;
  j["first_contact_ms"] = t0;
  j["energy_J"] = {{"initial_kinetic", 1e-3 * r.kinetic_energy0},
                   {"projectile_deformation_peak", 1e-3 * r.ie_ribbon_peak},
                   {"projectile_deformation_end", 1e-3 * r.ie_ribbon_end},
                   {"sliding_end", 1e-3 * r.sliding_end},
                   {"friction_end", 1e-3 * r.friction_end},
                   {"plate_kinetic_peak", 1e-3 * r.ke_plate_peak},
                   {"plate_deformation_peak", 1e-3 * r.ie_plate_peak},
                   {"plate_deformation_end", 1e-3 * r.ie_plate_end},
                   {"projectile_kinetic_end", 1e-3 * r.ke_ribbon_end},
                   {"hourglass_end", 1e-3 * r.hourglass_end},
                   {"bulk_viscosity_end", 1e-3 * r.bulk_viscosity_end}};
  j["energy_J"]["sliding_normal_end"] = 1e-3 * r.normal_end;
  j["energy_J"]["plate_kinetic_end"] = 1e-3 * r.ke_plate_end;
  j["energy_J"]["plate_kinetic_at_contact_loss"] = 1e-3 * r.ke_plate_at_loss;
  j["energy_J"]["plate_kinetic_mean_after_contact_loss"] = 1e-3 * r.ke_plate_mean_after;
  j["energy_J"]["plate_kinetic_rotary_peak"] = 1e-3 * r.ke_plate_rot_peak;
  j["energy_J"]["projectile_kinetic_at_contact_loss"] = 1e-3 * r.ke_ribbon_at_loss;
  j["contact_impulse_N_ms"] = r.impulse;
  j["ribbon_velocity_end_m_s"] = r.ribbon_velocity_end;
  j["pitch_deg"] = {
      {"start", r.pitch0_deg}, {"contact_loss", r.pitch_at_loss_deg}, {"end", r.pitch_end_deg}};
  j["contact_phases"] = nlohmann::json::array();
  for (const auto& ph : r.phases)
    j["contact_phases"].push_back(
        {{"start_ms", ph.start - t0},
         {"end_ms", ph.end - t0},
         {"centre_mm", ph.centre},
         {"max_plastic_strain_distal", ph.max_plastic_distal},
         {"max_plastic_strain_near", ph.max_plastic_near},
         {"normal_impulse_N_ms", ph.normal_impulse},
         {"tangential_impulse_N_ms", ph.tangential_impulse},
         {"tangential_over_normal",
          ph.normal_impulse > 0 ? ph.tangential_impulse / ph.normal_impulse : 0.0},
         {"friction_work_J", 1e-3 * ph.friction_work},
         {"stick_share_of_normal_impulse", ph.stick_share},
         {"slip_speed_first_0.02ms_m_s", ph.slip_speed_start},
         {"slip_speed_last_0.02ms_m_s", ph.slip_speed_end}});
  j["peak_strain"] = {{"SG1", r.peak_strain[0]},
                      {"SG2", r.peak_strain[1]},
                      {"SG3", r.peak_strain[2]},
                      {"SG4", r.peak_strain[3]}};
  j["max_plastic_strain_distal"] = r.max_plastic_distal;
  j["max_plastic_strain_distal_secondary"] = r.max_plastic_distal_secondary;
  j["max_plastic_strain_near"] = r.max_plastic_near;
  j["energy_error"] = r.energy_error;
  j["max_penetration_ratio"] = r.max_penetration_ratio;
  j["max_penetration_time_ms"] = r.max_penetration_time - t0;
  j["max_penetration_at_mm"] = r.max_penetration_at;
  j["ribbon_mass_g"] = r.ribbon_mass;
  j["contact_gap_fallback"] = {{"slave_cycles", r.gap_contacts},
                               {"first_ms", r.gap_first - t0},
                               {"last_ms", r.gap_last - t0}};
  j["plane"] = r.setup.plane == ImpactPlane::depth
                   ? "depth"
                   : "width";          // cross-section axis in the plane of incidence
  j["angle_deg"] = r.setup.angle_deg;  // between the ribbon's long axis (= velocity) and the plate
  j["ribbon_elements"] = {r.setup.ribbon_nx, r.setup.ribbon_ny, r.setup.ribbon_nz};
  j["steps"] = r.steps;
  j["wall_s"] = r.wall_seconds;
  return j;
}

std::string plate_impact_strain_csv(const PlateImpactResult& r) {
  const auto& H = r.history;
  std::string s =
      "# [KM07] Fig. 12 / 17: distal-surface total strain (docs/theory.md 5.7 end); SG1, SG3 x "
      "strain, SG2, SG4 y strain\n"
      "t_ms,SG1,SG2,SG3,SG4\n";
  for (std::size_t k = 0; k < H.t.size(); ++k)
    s += fmt::format("{:.5f},{:.6g},{:.6g},{:.6g},{:.6g}\n", H.t[k], H.sg[0][k], H.sg[1][k],
                     H.sg[2][k], H.sg[3][k]);
  return s;
}

namespace {

std::string diff(double ours, double paper) {
  if (paper == 0) return "";
  return fmt::format("{:+.0f} %", 100.0 * (ours - paper) / paper);
}

}  // namespace

std::string plate_impact_report(const PlateImpactResult& r) {
  const PaperPlateImpact P;
  const auto& s = r.setup;
  const double t0 = r.first_contact;
  std::string o;
  o += "# Validation: tyre ribbon on a clamped 2024 aluminium plate ([KM07] section 7)\n\n";
  o += fmt::format(
      "Impact {:.1f} m/s at {:.1f} deg to the plate (long axis = velocity), friction {:.3f}, "
      "TSSFAC {:.3f}, {:.2f} ms; ribbon plane of incidence: {}.\n\n",
      s.velocity, s.angle_deg, s.friction, s.tssfac, s.t_end,
      s.plane == ImpactPlane::width ? "width (15 mm) - side face slaps" : "depth (29.7 mm)");
  o += fmt::format("Aim: {}.\n\n",
                   s.aim == PlateImpactSetup::Aim::trajectory
                       ? "the ribbon centroid's line of flight passes through the plate centre"
                       : "the ribbon centroid starts over the plate centre");
  o += fmt::format("Contact penalty: SLSFAC {:.2f} on the master (plate) segments.\n\n",
                   0.1 * s.penalty_scale);
  o += "Interpretation of \"(0, 0, 30 deg)\": the ribbon flies along its long axis, inclined at 30 "
       "deg to the plate "
       "(velocity components 0.866 V along the plate towards +X, 0.5 V into it); the rotation is "
       "about the ribbon's own "
       "z' (depth) axis, so the 15 mm width lies in the plane of incidence. Section 7.3 (bending, "
       "sliding along the "
       "plate, a second contact at 0.68 ms from the ribbon's flexibility, slide marks nearer the "
       "edge) fits a "
       "shallow, along-the-axis impact.\n\n";
  o += "## Model\n\n| quantity | ours | paper |\n|---|---|---|\n";
  o += fmt::format("| ribbon mass | {:.3f} g | 28 g |\n", r.ribbon_mass);
  o += fmt::format("| impact kinetic energy | {:.2f} J | 255 J (1/2 0.028 135^2) |\n",
                   1e-3 * r.kinetic_energy0);
  o += fmt::format("| reduced density (both parts) | {:.1f} kg/m^3 (r = {:.3f}) | 28 g total |\n",
                   1e6 * r.reduced_density, r.volume_fraction);
  o += fmt::format("| cord angle | {:.2f} deg | 18.4 deg |\n", r.cord_angle_deg);
  o += fmt::format("| plate mass (free span) | {:.1f} g | (rho 2700 kg/m^3 assumed) |\n",
                   r.plate_mass);
  o += fmt::format(
      "| hexes / cables / shells / nodes / slave nodes | {} / {} / {} / {} / {} | 2592 hexes, 1600 "
      "shells |\n",
      r.hexes, r.cables, r.shells, r.nodes, r.slaves);
  o += fmt::format("| steps, first / smallest dt | {} , {:.3f} / {:.3f} us | |\n", r.steps,
                   1e3 * r.dt_first, 1e3 * r.dt_smallest);
  o += fmt::format("| wall time | {:.1f} s | |\n\n", r.wall_seconds);

  o += fmt::format("## Contact (times from first contact at {:.4f} ms)\n\n", t0);
  o += "| interval | any node in contact: start - end (ms) |\n|---|---|\n";
  for (std::size_t k = 0; k < r.contact_intervals.size(); ++k)
    o += fmt::format("| {} | {:.3f} - {:.3f} |\n", k + 1, r.contact_intervals[k].first - t0,
                     r.contact_intervals[k].second - t0);
  o += fmt::format(
      "\n| interval | contact force (0.02 ms means) > 10 % of its peak {:.0f} N: start - end (ms) "
      "|\n|---|---|\n",
      r.peak_contact_force);
  for (std::size_t k = 0; k < r.force_intervals.size(); ++k)
    o += fmt::format("| {} | {:.3f} - {:.3f} |\n", k + 1, r.force_intervals[k].first - t0,
                     r.force_intervals[k].second - t0);
  o += "\n(separations < 0.02 ms merged, blips < 0.02 ms dropped)\n\n| event (force intervals) | "
       "ours (ms) | paper (ms) | diff |\n|---|---|---|---|\n";
  const auto& F = r.force_intervals;
  if (!F.empty()) {
    const double e1 = F.front().second - t0;
    o += fmt::format("| first sliding contact ends | {:.3f} | {} | {} |\n", e1, P.contact1_end,
                     diff(e1, P.contact1_end));
    if (F.size() > 1) {
      const double s2 = F[1].first - t0;
      o += fmt::format("| second contact starts | {:.3f} | {} | {} |\n", s2, P.contact2_start,
                       diff(s2, P.contact2_start));
    } else {
      o +=
          fmt::format("| second contact starts | none (one interval) | {} | |\n", P.contact2_start);
    }
    const double el = F.back().second - t0;
    o += fmt::format("| contact lost (force) | {:.3f} | {} | {} |\n", el, P.contact_lost,
                     diff(el, P.contact_lost));
  }
  if (!r.contact_intervals.empty()) {
    const double el = r.contact_intervals.back().second - t0;
    o += fmt::format("| contact lost (any node) | {:.3f} | {} | {} |\n", el, P.contact_lost,
                     diff(el, P.contact_lost));
  }
  o += fmt::format(
      "\nMax penetration {:.4f} mm = {:.2f} % of the plate thickness, at {:.3f} ms, slave node at "
      "({:.1f}, {:.1f}, {:.2f}) mm.\n\n",
      r.max_penetration, 100 * r.max_penetration_ratio, r.max_penetration_time - t0,
      r.max_penetration_at[0], r.max_penetration_at[1], r.max_penetration_at[2]);

  o += "## Energies (J; Fig. 16, section 7.3)\n\n| quantity | ours (peak) | ours (at end) | paper "
       "| diff |\n|---|---|---|---|---|\n";
  o += fmt::format("| projectile deformation | {:.1f} | {:.1f} | {} | {} (peak) |\n",
                   1e-3 * r.ie_ribbon_peak, 1e-3 * r.ie_ribbon_end, P.ie_ribbon,
                   diff(1e-3 * r.ie_ribbon_peak, P.ie_ribbon));
  o += fmt::format("| sliding (friction part) | | {:.1f} ({:.1f}) | {} | {} (end) |\n",
                   1e-3 * r.sliding_end, 1e-3 * r.friction_end, P.sliding,
                   diff(1e-3 * r.sliding_end, P.sliding));
  o += fmt::format("| plate kinetic (incl. rotary) | {:.1f} | {:.1f} | {} | {} (peak) |\n",
                   1e-3 * r.ke_plate_peak,
                   r.history.ke_plate.empty() ? 0.0 : 1e-3 * r.history.ke_plate.back(), P.ke_plate,
                   diff(1e-3 * r.ke_plate_peak, P.ke_plate));
  o += fmt::format("| plate deformation | {:.1f} | {:.1f} | {} | {} (end) |\n",
                   1e-3 * r.ie_plate_peak, 1e-3 * r.ie_plate_end, P.ie_plate,
                   diff(1e-3 * r.ie_plate_end, P.ie_plate));
  o +=
      fmt::format("| projectile kinetic | | {:.1f} | (255 at t = 0) | |\n", 1e-3 * r.ke_ribbon_end);
  o += fmt::format("| hourglass (plate) | | {:.2f} | | |\n", 1e-3 * r.hourglass_end);
  o += fmt::format("| bulk viscosity (in projectile deformation) | | {:.2f} | | |\n",
                   1e-3 * r.bulk_viscosity_end);
  o += fmt::format(
      "\nEnergy balance: max |error| / largest energy over the run = {:.3f} % (at end {:.3f} "
      "%).\n\n",
      100 * r.energy_error, 100 * r.energy_error_end);

  o += "## Plate strains (distal surface; Fig. 12, 17)\n\n| gauge | component | peak | at (ms) | "
       "paper (Fig. 17b, read off) |\n|---|---|---|---|---|\n";
  const char* comp[4] = {"x", "y", "x", "y"};
  const char* paper_sg[4] = {"not stated (curve label near 0.006)", "0.014-0.016 (table 9 row 54)",
                             "not stated (near 0)", "not stated (small, negative)"};
  for (int g = 0; g < 4; ++g)
    o += fmt::format("| SG{} | {} | {:.5f} | {:.3f} | {} |\n", g + 1, comp[g], r.peak_strain[g],
                     r.peak_time[g] - t0, paper_sg[g]);
  o += fmt::format("\nSG2 vs paper {}: {}.\n\n", P.sg2_peak, diff(r.peak_strain[1], P.sg2_peak));
  o += "## Residual plastic strain (Fig. 18; section 7.4.2)\n\n| surface | max | at (X, Y) mm | "
       "paper |\n|---|---|---|---|\n";
  o += fmt::format(
      "| distal | {:.4f} | ({:.1f}, {:.1f}) | 0.048 (initial impact, mu 0.778) ({}) |\n",
      r.max_plastic_distal, r.max_plastic_distal_at[0], r.max_plastic_distal_at[1],
      diff(r.max_plastic_distal, P.max_plastic_distal));
  o += fmt::format("| distal, > 30 mm from that | {:.4f} | | 0.02 (secondary impact) |\n",
                   r.max_plastic_distal_secondary);
  o += fmt::format(
      "| near | {:.4f} | ({:.1f}, {:.1f}) | smaller, along the edge near the secondary impact "
      "|\n\n",
      r.max_plastic_near, r.max_plastic_near_at[0], r.max_plastic_near_at[1]);
  o += "Plastic strains are those of the outermost Gauss points (zeta = +-0.906), not the surface "
       "itself.\n\n";
  o += "| contact phase | start - end (ms) | centre (X, Y) mm | max distal | max near "
       "|\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < r.phases.size(); ++k)
    o += fmt::format("| {} | {:.3f} - {:.3f} | ({:.1f}, {:.1f}) | {:.4f} | {:.4f} |\n", k + 1,
                     r.phases[k].start - t0, r.phases[k].end - t0, r.phases[k].centre[0],
                     r.phases[k].centre[1], r.phases[k].max_plastic_distal,
                     r.phases[k].max_plastic_near);
  o += "\n(each plate element is assigned to the nearest penetration-weighted contact-phase "
       "centre)\n\n";

  // The measurements behind the differences over 20 % (specimens/plate_impact.md explains them).
  const double it = std::hypot(r.impulse[0], r.impulse[1]);
  o += "## Differences over 20 % from the paper: the measurements\n\n";
  o += "### Sliding energy\n\n";
  o += "Definition: LS-DYNA's GLSTAT \"sliding energy\" is the sum of the slave and master "
       "energies of SLEOUT, and the "
       "frictional energy is already included in them; subtracting the frictional energy leaves "
       "the energy needed to prevent "
       "penetration (dynasupport.com, \"Contact Energy\", "
       "http://www.dynasupport.com/howtos/general/contact-energy/; the same "
       "text at lsdyna.ansys.com/contact-energy-2). Ours (calib/fe/contact.hpp) is that quantity: "
       "the work of all contact forces, "
       "with the friction work booked separately. Like with like:\n\n";
  o += "| part | ours at the end (J) | paper (J) |\n|---|---|---|\n";
  o += fmt::format("| sliding interface energy (GLSTAT / SLEOUT SE + ME) | {:.1f} | 30 |\n",
                   1e-3 * r.sliding_end);
  o += fmt::format("| of which friction work (SLEOUT FE) | {:.1f} | |\n", 1e-3 * r.friction_end);
  o += fmt::format("| of which penalty (normal spring) part | {:.2f} | |\n\n", 1e-3 * r.normal_end);
  o += fmt::format(
      "Contact impulse on the projectile: X {:.0f}, Y {:.0f}, Z {:.0f} N ms (= g m/s; the "
      "projectile's momentum normal to "
      "the plate at impact is {:.0f} g m/s, along it {:.0f}); tangential / normal = {:.3f} (mu = "
      "{:.3f}: sliding throughout "
      "gives mu). Mean slip speed weighted by the friction force = friction work / |tangential "
      "impulse| = {:.1f} m/s "
      "(impact velocity along the plate {:.1f} m/s). Projectile centre-of-mass velocity at the "
      "end: X {:.1f}, Z {:.1f} m/s. "
      "Pitch of the long axis: {:.1f} deg at the start, {:.1f} deg at contact loss, {:.1f} deg at "
      "the end.\n\n",
      r.impulse[0], r.impulse[1], r.impulse[2],
      r.ribbon_mass * s.velocity * std::sin(s.angle_deg * std::numbers::pi / 180),
      r.ribbon_mass * s.velocity * std::cos(s.angle_deg * std::numbers::pi / 180),
      r.impulse[2] != 0 ? it / std::abs(r.impulse[2]) : 0.0, s.friction,
      it > 0 ? r.friction_end / it : 0.0,
      s.velocity * std::cos(s.angle_deg * std::numbers::pi / 180), r.ribbon_velocity_end[0],
      r.ribbon_velocity_end[2], r.pitch0_deg, r.pitch_at_loss_deg, r.pitch_end_deg);
  o += "### Plate kinetic energy at different instants\n\n| instant | plate KE (J) |\n|---|---|\n";
  o += fmt::format("| peak (at {:.3f} ms; plate deformation then {:.1f} J) | {:.1f} |\n",
                   r.t_ke_plate_peak - t0, 1e-3 * r.ie_plate_at_ke_peak, 1e-3 * r.ke_plate_peak);
  o += fmt::format("| at contact loss (force) | {:.1f} |\n", 1e-3 * r.ke_plate_at_loss);
  o +=
      fmt::format("| mean from contact loss to the end | {:.1f} |\n", 1e-3 * r.ke_plate_mean_after);
  o += fmt::format("| at the end ({:.2f} ms) | {:.1f} |\n", s.t_end, 1e-3 * r.ke_plate_end);
  o += fmt::format("| rotary part, peak | {:.2f} |\n\n", 1e-3 * r.ke_plate_rot_peak);
  // The explanations (measured in specimens/plate_impact.md, section "differences over 20 %").
  o += "### Explanations\n\n";
  o += fmt::format(
      "- Sliding: same definition as LS-DYNA's (above); the penalty part is {:.1f} % of it, so the "
      "difference to "
      "the paper's 30 J is friction work, not bookkeeping. Friction work = |tangential impulse| x "
      "mean slip speed = "
      "{:.0f} N ms x {:.1f} m/s; 30 J with these impulses needs a slip speed of {:.1f} m/s. "
      "Measured sensitivities "
      "(specimens/plate_impact.md): SLSFAC 0.1 -14 %; mu 0.6 / 0.95 within +5 %.\n",
      r.sliding_end > 0 ? 100 * r.normal_end / r.sliding_end : 0.0, it,
      it > 0 ? r.friction_end / it : 0.0, it > 0 ? 30e3 / it : 0.0);
  o += fmt::format(
      "- Plate KE: the peak is a transient of the last contact phase; after contact loss the plate "
      "KE averages "
      "{:.1f} J ({} vs the paper's 10 J), which is the level the paper quotes.\n",
      1e-3 * r.ke_plate_mean_after, diff(1e-3 * r.ke_plate_mean_after, P.ke_plate));
  o += "- Distal plastic strain: same element size, Gauss-point output and hardening; the paper's "
       "own friction study moves "
       "this maximum by +-40 % (0.028 / 0.048 / 0.033 at mu 0.6 / 0.778 / 0.95), ours by +-8 %.\n";
  return o;
}

PlateImpactSetup PlateImpactSetup::full_scale() {
  PlateImpactSetup s;
  s.title =
      "full-scale tyre fragment on a flat clamped 2024 aluminium panel ([KM07] section 8; panel "
      "assumed)";
  // Fragment (section 8, Fig. 19): 425 x 100 x 28 mm, 1.335 kg, hexes 7.46 x 7.2 x 3.5 mm:
  // 57 x 14 x 8 of exactly that size (425.2 x 100.8 x 28 mm; the waisted centre is not
  // dimensioned in the text, so the block is uniform and the mass sets the density).
  s.ribbon_nx = 57, s.ribbon_ny = 14, s.ribbon_nz = 8;
  s.ribbon_lx = 57 * 7.46, s.ribbon_ly = 14 * 7.2, s.ribbon_dz = 3.5;
  s.cord_layers = 7;                // section 8: seven layers
  s.cord_k = 3, s.cord_stride = 3;  // atan(7.2 / (3 x 7.46)) = 17.83 deg (paper 17.7)
  s.ribbon_mass = 1335.0;           // g
  // OUR ASSUMPTION (not in the text): flat 600 x 400 x 2 mm 2024 panel, clamped, 96 x 64 shells
  // of 6.25 mm (close to the 6.5 mm of section 7.2), Table 2 hardening.
  s.plate_span = 600.0, s.plate_span_y = 400.0, s.plate_thickness = 2.0;
  s.plate_elements = 96, s.plate_elements_y = 64;
  s.velocity = 114.0, s.angle_deg = 30.0;  // section 8 text (Fig. 20 caption: 110 m/s)
  // The fragment "un-wraps" and arrives flat: its 425 x 100 mm face towards the panel, i.e. the
  // 28 mm thickness in the plane of incidence (our reading; the text gives no orientation).
  s.plane = ImpactPlane::depth;
  s.gap = 0.5;
  s.t_end = 5.0;  // ms: the fragment's 425 mm pass at 114 cos 30 = 98.7 m/s is ~4.3 ms
  s.sample_dt = 0.005;
  s.vtu_times = {0.0, 1.0, 2.0, 3.0, 4.0, 5.0};
  return s;
}

PlateImpactSetup PlateImpactSetup::ribbon_refined(int n) const {
  if (n < 1) throw std::invalid_argument("plate_impact: ribbon refinement must be >= 1");
  PlateImpactSetup s = *this;
  s.ribbon_nx *= n, s.ribbon_ny *= n, s.ribbon_nz *= n;
  s.ribbon_dz /= n;
  s.cord_stride *= n;
  return s;
}

namespace {

std::string fmt_intervals(const std::vector<std::pair<double, double>>& iv, double t0) {
  std::string o;
  for (const auto& [a, e] : iv)
    o += fmt::format("{}{:.3f}-{:.3f}", o.empty() ? "" : ", ", a - t0, e - t0);
  return o.empty() ? "none" : o;
}

}  // namespace

std::vector<PlateImpactSetup> plate_impact_study_setups(Study study, const PlateImpactSetup& base) {
  std::vector<PlateImpactSetup> out;
  if (study == Study::velocity)
    for (double v : {55.0, 75.0, 95.0, 135.0}) {  // section 7.4.1, mu 0.778
      PlateImpactSetup s = base;
      s.velocity = v, s.friction = 0.778;
      out.push_back(s);
    }
  else
    for (double mu : {0.6, 0.778, 0.95}) {  // section 7.4.2, 135 m/s
      PlateImpactSetup s = base;
      s.velocity = 135.0, s.friction = mu;
      out.push_back(s);
    }
  return out;
}

std::string plate_impact_study_md(Study study, const std::vector<PlateImpactResult>& runs,
                                  const std::vector<double>& cpu) {
  std::string o;
  const bool vel = study == Study::velocity;
  const double angle = runs.empty() ? PlateImpactSetup{}.angle_deg : runs.front().setup.angle_deg;
  o += vel ? fmt::format(
                 "# Study: impact velocity ([KM07] section 7.4.1), {:g} deg to the plate, friction "
                 "0.778\n\n",
                 angle)
           : fmt::format(
                 "# Study: friction coefficient ([KM07] section 7.4.2), {:g} deg to the plate, 135 "
                 "m/s\n\n",
                 angle);
  o += "Times in ms from first contact. Contact phases: the contact force, averaged over 0.02 ms, "
       "above 10 % of its peak "
       "(plate_impact.hpp); 'any node' = any slave node in contact. Energies in J: projectile "
       "deformation = peak of rubber + "
       "cords; sliding = LS-DYNA's sliding interface energy (penalty + friction work, see "
       "report.md) at the end, split into "
       "friction work and penalty part; plate KE = peak (incl. rotary) and at the end. Plastic "
       "strain = outermost Gauss point "
       "(zeta = +-0.906); 'phase k' = elements nearest to the penetration-weighted centre of "
       "contact phase k (1 = initial "
       "impact, 2 = secondary).\n\n";
  o += "| run | contact phases (force) | any node | proj. def. | sliding (friction + penalty) | "
       "plate KE peak / end | plate def. end "
       "| SG1 | SG2 | SG3 | SG4 | distal max (X, Y) | distal phase 1 / phase 2 | near max (X, Y) | "
       "near phase 1 / 2 | pitch at loss "
       "| KE proj. end | energy err. | CPU s |\n";
  o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const double t0 = r.first_contact;
    auto ph = [&](std::size_t i, bool distal) {
      return i < r.phases.size() ? fmt::format("{:.4f}", distal ? r.phases[i].max_plastic_distal
                                                                : r.phases[i].max_plastic_near)
                                 : std::string("-");
    };
    o += fmt::format(
        "| {} | {} | {} | {:.1f} | {:.1f} ({:.1f} + {:.1f}) | {:.1f} / {:.1f} | {:.1f} | {:.4f} | "
        "{:.4f} | {:.4f} | {:.4f} | {:.4f} ({:.0f}, {:.0f}) "
        "| {} / {} | {:.4f} ({:.0f}, {:.0f}) | {} / {} | {:.0f} deg | {:.1f} | {:.2f} % | {:.0f} "
        "|\n",
        vel ? fmt::format("{:.0f} m/s", r.setup.velocity)
            : fmt::format("mu {:.3f}", r.setup.friction),
        fmt_intervals(r.force_intervals, t0), fmt_intervals(r.contact_intervals, t0),
        1e-3 * r.ie_ribbon_peak, 1e-3 * r.sliding_end, 1e-3 * r.friction_end, 1e-3 * r.normal_end,
        1e-3 * r.ke_plate_peak, 1e-3 * r.ke_plate_end, 1e-3 * r.ie_plate_end, r.peak_strain[0],
        r.peak_strain[1], r.peak_strain[2], r.peak_strain[3], r.max_plastic_distal,
        r.max_plastic_distal_at[0], r.max_plastic_distal_at[1], ph(0, true), ph(1, true),
        r.max_plastic_near, r.max_plastic_near_at[0], r.max_plastic_near_at[1], ph(0, false),
        ph(1, false), r.pitch_at_loss_deg, 1e-3 * r.ke_ribbon_end, 100 * r.energy_error,
        k < cpu.size() ? cpu[k] : r.wall_seconds);
  }
  o += "\nContact phase centres (X, Y mm) and impulse on the ribbon (N ms = g m/s):\n\n| run | "
       "phase centres | impulse X / Y / Z | "
       "mean slip speed = friction work / |tangential impulse| | ribbon velocity at end X / Z "
       "(m/s) |\n|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    std::string c;
    for (const auto& p : r.phases)
      c += fmt::format("{}({:.0f}, {:.0f})", c.empty() ? "" : ", ", p.centre[0], p.centre[1]);
    const double it = std::hypot(r.impulse[0], r.impulse[1]);
    o += fmt::format("| {} | {} | {:.0f} / {:.0f} / {:.0f} | {:.1f} m/s | {:.1f} / {:.1f} |\n",
                     vel ? fmt::format("{:.0f} m/s", r.setup.velocity)
                         : fmt::format("mu {:.3f}", r.setup.friction),
                     c.empty() ? "-" : c, r.impulse[0], r.impulse[1], r.impulse[2],
                     it > 0 ? r.friction_end / it : 0.0, r.ribbon_velocity_end[0],
                     r.ribbon_velocity_end[2]);
  }
  o += "\n## The paper's statements (quoted from the text; the figures' curves are not in the text "
       "and are not digitised)\n\n";
  if (vel) {
    o += "Section 7.4.1: \"The responses of the examined aluminium plate to 30 deg impacts with "
         "initial velocities 95, 75 and 55 m/s "
         "were simulated and compared. The projectile tends to tumble along the plate rather than "
         "to slide when decreasing the "
         "impact velocity but nevertheless it hits the plate twice and plastic deformations occur "
         "in both areas of the initial and "
         "secondary impact. The location of the maximum plastic strains also changes when "
         "decreasing the impact velocity. The "
         "largest plastic strains occur in the area of the initial impact for initial velocities "
         "95 m/s and higher, while lower "
         "velocity impacts cause larger plastic strains in the area of the secondary impact.\"\n\n";
    o += "Section 7.3 (135 m/s): first sliding phase until 0.6 ms, second contact at 0.68 ms, loss "
         "of contact at 1.16 ms; "
         "projectile deformation 70 J, sliding 30 J, plate kinetic 10 J, plate deformation 20 "
         "J.\n\n";
    o += "## Ours against those statements\n\n| run | two contact phases? | plastic strain in both "
         "areas? | larger distal max in | paper says |\n"
         "|---|---|---|---|---|\n";
    for (const auto& r : runs) {
      const bool two = r.phases.size() >= 2;
      const bool both =
          two && r.phases[0].max_plastic_distal > 0 && r.phases[1].max_plastic_distal > 0;
      std::string where = "-";
      if (two)
        where = r.phases[0].max_plastic_distal >= r.phases[1].max_plastic_distal ? "initial area"
                                                                                 : "secondary area";
      o += fmt::format(
          "| {:.0f} m/s | {} ({}) | {} | {} | {} |\n", r.setup.velocity, two ? "yes" : "no",
          r.phases.size(), both ? "yes" : "no", where,
          r.setup.velocity >= 95.0 ? "initial area (>= 95 m/s)" : "secondary area (< 95 m/s)");
    }
  } else {
    o += "Section 7.4.2: \"the variation of the friction coefficient does not influence the "
         "dynamics of the projectile for the "
         "particular impact velocity. The increase of the friction coefficient however causes "
         "variation of the plastic strains in "
         "the plate without affecting their locations. The largest plastic strains (max(ep) = "
         "0.048) develop at the distal surface "
         "in the area of the initial impact for friction coefficient 0.778, while the plastic "
         "strains in the area of the secondary "
         "impact are only 0.02. Comparable plastic strains occur in the areas of the initial and "
         "secondary impacts when assuming "
         "friction coefficients of 0.6 or 0.95. Maximum plastic strains 0.028 and 0.023 are "
         "associated with the friction "
         "coefficient 0.6, while values of 0.033 and 0.028 for the maximum plastic strains occur "
         "for the friction coefficient 0.95, "
         "but spread over a larger area. Plastic strains develop at the near surface in the area "
         "of the secondary impact as well, "
         "when assuming friction coefficient 0.95, which is not observed for friction coefficients "
         "0.6 and 0.778.\"\n\n";
    o += "## Ours against those numbers (distal maxima, initial / secondary area)\n\n| mu | ours "
         "phase 1 / phase 2 | paper initial / "
         "secondary | near surface, secondary area: ours | paper |\n|---|---|---|---|---|\n";
    for (const auto& r : runs) {
      const double mu = r.setup.friction;
      const char* paper = std::abs(mu - 0.6) < 1e-6    ? "0.028 / 0.023"
                          : std::abs(mu - 0.95) < 1e-6 ? "0.033 / 0.028"
                                                       : "0.048 / 0.02";
      const char* near = std::abs(mu - 0.95) < 1e-6 ? "present" : "not observed";
      auto ph = [&](std::size_t i, bool distal) {
        return i < r.phases.size() ? fmt::format("{:.4f}", distal ? r.phases[i].max_plastic_distal
                                                                  : r.phases[i].max_plastic_near)
                                   : std::string("-");
      };
      o += fmt::format("| {:.3f} | {} / {} | {} | {} | {} |\n", mu, ph(0, true), ph(1, true), paper,
                       ph(1, false), near);
    }
  }
  return o;
}

nlohmann::json plate_impact_study_json(Study study, const std::vector<PlateImpactResult>& runs) {
  nlohmann::json j;
  j["study"] = study == Study::velocity ? "velocity" : "friction";
  j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json x = plate_impact_json(r);
    x["velocity_m_s"] = r.setup.velocity;
    x["friction"] = r.setup.friction;
    j["runs"].push_back(std::move(x));
  }
  return j;
}

std::string full_scale_report(const PlateImpactResult& r, double beta, double cpu) {
  const auto& s = r.setup;
  const double t0 = r.first_contact;
  std::string o;
  o += "# Validation: full-scale tyre fragment ([KM07] section 8) on a flat clamped panel (our "
       "assumption)\n\n";
  o += "The paper's target, a wing access panel [24, 25], is not specified in the text. We use a "
       "flat, fully clamped 2024 "
       "aluminium panel (Table 2 hardening, E 72 GPa) - an assumption, so there are no paper "
       "numbers to compare with except the "
       "model data of section 8 and its run time (\"over a day on a large Sun server\").\n\n";
  o += "| quantity | ours | paper (section 8) |\n|---|---|---|\n";
  o += fmt::format(
      "| fragment | {:.1f} x {:.1f} x {:.1f} mm, uniform block | 425 x 100 x 28 mm, waisted centre "
      "|\n",
      s.ribbon_lx, s.ribbon_ly, s.ribbon_nz * s.ribbon_dz);
  o += fmt::format("| mass | {:.1f} g | 1335 g |\n", r.ribbon_mass);
  o += fmt::format("| hexes | {} of {:.2f} x {:.2f} x {:.2f} mm | 7.46 x 7.2 x 3.5 mm |\n", r.hexes,
                   s.ribbon_lx / s.ribbon_nx, s.ribbon_ly / s.ribbon_ny, s.ribbon_dz);
  o += fmt::format("| cord layers / angle | {} / {:.2f} deg | 7 / 17.7 deg |\n", s.cord_layers,
                   r.cord_angle_deg);
  o += fmt::format(
      "| cord scaling beta (Eq. 6) | {:.4f} (calib scale-cords, 28.572 / 9.365) | 3.047 |\n", beta);
  o += fmt::format("| cables | {} | |\n", r.cables);
  o += fmt::format(
      "| impact | {:.0f} m/s at {:.0f} deg, mu {:.3f}, KE {:.1f} J | 114 m/s (Fig. 20: 110), 30 "
      "deg |\n",
      s.velocity, s.angle_deg, s.friction, 1e-3 * r.kinetic_energy0);
  o += fmt::format(
      "| panel (ASSUMED) | {:.0f} x {:.0f} x {:.1f} mm, {} x {} shells, {:.1f} g | wing access "
      "panel, not given |\n",
      s.plate_span, s.plate_span_along_y(), s.plate_thickness, s.plate_elements,
      s.plate_elements_along_y(), r.plate_mass);
  o += fmt::format(
      "| orientation (ASSUMED) | long axis along the flight, {} in the plane of incidence | \"in "
      "the orientation required\" |\n",
      s.plane == ImpactPlane::depth ? "28 mm thickness (flat face hits)" : "100 mm width");
  o += fmt::format("| steps, first / smallest dt | {}, {:.3f} / {:.3f} us | |\n", r.steps,
                   1e3 * r.dt_first, 1e3 * r.dt_smallest);
  o += fmt::format(
      "| wall / CPU time | {:.1f} s / {:.1f} s ({:.2f} ms simulated) | over a day |\n\n",
      r.wall_seconds, cpu, s.t_end);
  o += fmt::format(
      "## Contact (from first contact at {:.4f} ms)\n\nForce phases: {}; any node: {}. Max "
      "penetration {:.3f} mm = {:.2f} % of t.\n\n",
      t0, fmt_intervals(r.force_intervals, t0), fmt_intervals(r.contact_intervals, t0),
      r.max_penetration, 100 * r.max_penetration_ratio);
  o += "## Energies (J)\n\n| quantity | peak | end |\n|---|---|---|\n";
  o += fmt::format("| fragment deformation | {:.1f} | {:.1f} |\n", 1e-3 * r.ie_ribbon_peak,
                   1e-3 * r.ie_ribbon_end);
  o += fmt::format("| fragment kinetic | {:.1f} (t = 0) | {:.1f} |\n", 1e-3 * r.kinetic_energy0,
                   1e-3 * r.ke_ribbon_end);
  o += fmt::format("| sliding (friction work + penalty part) | | {:.1f} ({:.1f} + {:.1f}) |\n",
                   1e-3 * r.sliding_end, 1e-3 * r.friction_end, 1e-3 * r.normal_end);
  o += fmt::format("| panel kinetic (incl. rotary) | {:.1f} | {:.1f} |\n", 1e-3 * r.ke_plate_peak,
                   1e-3 * r.ke_plate_end);
  o += fmt::format("| panel deformation | {:.1f} | {:.1f} |\n", 1e-3 * r.ie_plate_peak,
                   1e-3 * r.ie_plate_end);
  o += fmt::format("| hourglass | | {:.2f} |\n", 1e-3 * r.hourglass_end);
  o += fmt::format(
      "\nEnergy balance: max |error| / largest energy = {:.3f} % (at end {:.3f} %).\n\n",
      100 * r.energy_error, 100 * r.energy_error_end);
  o += fmt::format(
      "Residual plastic strain (outermost Gauss points): distal {:.4f} at ({:.0f}, {:.0f}) mm, "
      "near {:.4f} at ({:.0f}, {:.0f}) mm.\n",
      r.max_plastic_distal, r.max_plastic_distal_at[0], r.max_plastic_distal_at[1],
      r.max_plastic_near, r.max_plastic_near_at[0], r.max_plastic_near_at[1]);
  return o;
}

}  // namespace calib::specimens
