// [KM07] section 7: the run of the tyre ribbon on the clamped aluminium plate (see
// plate_impact.hpp for its stages).
#include "validation/plate_impact.hpp"

#include "calib/fe/vtu.hpp"
#include "calib/io/atomic_file.hpp"
#include "validation/plate_impact_vtu.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace calib::specimens {

namespace {

std::array<double, 2> quad_centre(const fe::Nodes& nodes, const fe::Quad& q) {
  std::array<double, 2> c{0, 0};
  for (fe::Index i : q)
    for (int d = 0; d < 2; ++d) c[d] += 0.25 * nodes.X[d][i];
  return c;
}

// Index of a set in model.sets(), which is the order of EnergyReport::internal_per_set; -1 if
// absent (no cords).
long set_index(const fe::Model& model, const fe::ForceSet* p) {
  for (std::size_t k = 0; k < model.sets().size(); ++k)
    if (model.sets()[k].get() == p) return static_cast<long>(k);
  return -1;
}

double per_set(const fe::EnergyReport& E, long k) {
  return k >= 0 && static_cast<std::size_t>(k) < E.internal_per_set.size()
             ? E.internal_per_set[static_cast<std::size_t>(k)]
             : 0.0;
}

double force_norm(const std::array<double, 3>& f) {
  return std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
}

// The model's size and bookkeeping, copied into the result.
void record_model(const PlateImpactModel& b, PlateImpactResult& r) {
  r.ribbon_mass = b.ribbon_mass, r.plate_mass = b.plate_mass, r.kinetic_energy0 = b.kinetic_energy0;
  r.reduced_density = b.reduced_density, r.volume_fraction = b.volume_fraction,
  r.cord_angle_deg = b.cord_angle_deg;
  r.hexes = b.hexes.size(), r.cables = b.cords ? b.cords->size() : 0, r.shells = b.quads.size();
  r.nodes = b.model.nodes().size(), r.slaves = b.slaves.size();
}

// The observer of every step: the contact, the impulse and friction state, the energies and
// their peaks, the gauges, the sampled histories and the VTU frames. The traces it keeps are
// what the contact phases are derived from after the run (plate_impact_contact.hpp).
class ImpactRecorder {
 public:
  ImpactRecorder(const PlateImpactModel& b, const PlateImpactSetup& s,
                 const PlateImpactRunOptions& options, PlateImpactResult& r)
      : b_(b),
        s_(s),
        options_(options),
        r_(r),
        nodes_(b.model.nodes()),
        i_rubber_(set_index(b.model, b.rubber)),
        i_cords_(set_index(b.model, b.cords)),
        i_plate_(set_index(b.model, b.plate)) {
    if (options.vtu_dir) {
      ribbon_series_.emplace(*options.vtu_dir, "ribbon");
      for (const auto& hx : b.hexes) hex_conn_.insert(hex_conn_.end(), hx.begin(), hx.end());
    }
  }

  void operator()(fe::Model& m) {
    const double t = m.output_time();
    const int act = b_.contact->active();
    const double pen_now = track_contact(t, act);
    track_forces(t);
    const fe::EnergyReport& E = m.energies();
    r_.energy_error = std::max(r_.energy_error, E.relative_error());
    for (int g = 0; g < 4; ++g) {
      const double eps = gauge_strain(g);
      if (std::abs(eps) > std::abs(r_.peak_strain[g])) r_.peak_strain[g] = eps, r_.peak_time[g] = t;
    }
    const double ie_rib = ribbon_internal(E), ie_pl = per_set(E, i_plate_);
    const double ke_pl =
        node_set_kinetic(nodes_, b_.plate_nodes) + b_.plate_rotations->kinetic_energy();
    r_.ie_ribbon_peak = std::max(r_.ie_ribbon_peak, ie_rib);
    r_.ie_plate_peak = std::max(r_.ie_plate_peak, ie_pl);
    if (ke_pl > r_.ke_plate_peak)
      r_.ke_plate_peak = ke_pl, r_.t_ke_plate_peak = t, r_.ie_plate_at_ke_peak = ie_pl;
    r_.ke_plate_rot_peak = std::max(r_.ke_plate_rot_peak, b_.plate_rotations->kinetic_energy());
    if (t >= next_sample_ - 1e-12 || m.time() >= s_.t_end - 1e-12) {  // and the final cycle
      next_sample_ += s_.sample_dt;
      sample_history(t, act, pen_now, E, ie_rib, ie_pl, ke_pl);
    }
    if (options_.vtu_dir && next_vtu_ < s_.vtu_times.size() &&
        t >= s_.vtu_times[next_vtu_] - 1e-9) {
      while (next_vtu_ < s_.vtu_times.size() && t >= s_.vtu_times[next_vtu_] - 1e-9) ++next_vtu_;
      write_frames(t);
    }
    if (options_.progress && t >= next_progress_) {
      next_progress_ += 0.1;
      options_.progress(t, m.steps());
    }
  }

  // After the run: closes a contact interval still open at the end.
  void finish(double t_end) {
    if (in_contact_) raw_.emplace_back(t_on_, t_end);
  }
  void write_plate_collection() const {
    io::write_file_atomically(*options_.vtu_dir / "plate.pvd", detail::pvd(plate_frames_));
  }

  double ribbon_internal(const fe::EnergyReport& E) const {
    return per_set(E, i_rubber_) + per_set(E, i_cords_);
  }
  double plate_internal(const fe::EnergyReport& E) const { return per_set(E, i_plate_); }

  const Intervals& raw_contact() const { return raw_; }
  const std::vector<std::pair<double, double>>& force_trace() const { return force_trace_; }
  const std::vector<WhereSample>& where_trace() const { return where_trace_; }
  const std::vector<FrictionSample>& friction_trace() const { return fric_trace_; }

 private:
  double gauge_strain(int g) const {
    return b_.plate->surface_strain(b_.gauge_elements[g], -1)[b_.gauge_component[g]];
  }

  // Contact on / off, first contact, the largest penetration and where it is; the
  // penetration-weighted slave position; the convex-edge gap fallback. Returns the largest
  // current penetration.
  double track_contact(double t, int act) {
    if (act > 0 && !in_contact_) in_contact_ = true, t_on_ = t;
    if (act == 0 && in_contact_) in_contact_ = false, raw_.emplace_back(t_on_, t);
    if (act > 0 && !first_seen_) first_seen_ = true, r_.first_contact = t;
    double pen_now = 0.0;
    WhereSample where{t, 0, 0, 0};
    if (act > 0)
      for (std::size_t k = 0; k < b_.slaves.size(); ++k) {
        const double pen = b_.contact->penetration(k);
        pen_now = std::max(pen_now, pen);
        if (pen > 0) {
          where[1] += pen * nodes_.x[0][b_.slaves[k]], where[2] += pen * nodes_.x[1][b_.slaves[k]],
              where[3] += pen;
        }
        if (pen > max_pen_) {
          max_pen_ = pen, r_.max_penetration_time = t;
          const fe::Index i = b_.slaves[k];
          r_.max_penetration_at = {nodes_.x[0][i], nodes_.x[1][i], nodes_.x[2][i]};
        }
      }
    if (where[3] > 0) where_trace_.push_back(where);
    if (b_.contact->gap_contacts() > r_.gap_contacts) {
      if (r_.gap_contacts == 0) r_.gap_first = t;
      r_.gap_last = t, r_.gap_contacts = b_.contact->gap_contacts();
    }
    return pen_now;
  }

  // The contact force of this step, the impulse on the ribbon (trapezoidal in the
  // force-evaluation times t^n) and the friction state.
  void track_forces(double t) {
    const auto f = b_.contact->slave_force();
    force_trace_.emplace_back(t, force_norm(f));
    if (have_prev_)
      for (int d = 0; d < 3; ++d) r_.impulse[d] += 0.5 * (f_prev_[d] + f[d]) * (t - t_prev_);
    f_prev_ = f, t_prev_ = t, have_prev_ = true;
    fric_trace_.push_back({t, b_.contact->normal_force(), b_.contact->tangential_force(),
                           b_.contact->normal_sticking(), b_.contact->normal_total(),
                           b_.contact->slip_weighted(), b_.contact->friction_energy()});
  }

  // Angle of the ribbon's long axis (back -> front face centroids) to the plate, + = nose down.
  std::array<double, 3> centroid(const fe::NodeSet& set) const {
    std::array<double, 3> c{0, 0, 0};
    for (fe::Index i : set)
      for (int d = 0; d < 3; ++d) c[d] += nodes_.x[d][i] / static_cast<double>(set.size());
    return c;
  }
  double pitch() const {
    const auto f = centroid(b_.ribbon_front), k = centroid(b_.ribbon_back);
    return std::atan2(k[2] - f[2], std::hypot(f[0] - k[0], f[1] - k[1])) * 180.0 / std::numbers::pi;
  }

  void sample_history(double t, int act, double pen_now, const fe::EnergyReport& E, double ie_rib,
                      double ie_pl, double ke_pl) {
    PlateImpactHistory& H = r_.history;
    H.t.push_back(t);
    H.ke_ribbon.push_back(node_set_kinetic(nodes_, b_.ribbon_nodes));
    H.ke_plate.push_back(ke_pl);
    H.ke_plate_rot.push_back(b_.plate_rotations->kinetic_energy());
    H.ie_ribbon.push_back(ie_rib);
    H.ie_plate.push_back(ie_pl);
    H.sliding.push_back(b_.contact->sliding_energy());
    H.friction.push_back(b_.contact->friction_energy());
    H.hourglass.push_back(E.hourglass);
    H.total.push_back(E.total());
    H.balance.push_back(E.balance_error());
    H.contact_force.push_back(force_norm(b_.contact->slave_force()));
    H.active.push_back(act);
    H.penetration.push_back(pen_now);
    for (int g = 0; g < 4; ++g) H.sg[g].push_back(gauge_strain(g));
    H.pitch_deg.push_back(pitch());
  }

  // The ribbon through fe::PvdSeries, the plate as its own series (plate_impact_vtu.hpp).
  void write_frames(double t) {
    fe::VtuFrame frame(nodes_);
    frame.add_hexes(hex_conn_);
    frame.set_hex_field("stress", b_.rubber->element_cauchy(nodes_));
    if (b_.cords) frame.add_cables(*b_.cords);
    r_.vtu_files.push_back(ribbon_series_->add(t, frame).string());
    const std::string name = fmt::format("plate_{:06d}.vtu", plate_frames_.size());
    io::write_file_atomically(*options_.vtu_dir / name, detail::plate_vtu(b_));
    plate_frames_.emplace_back(t, name);
    write_plate_collection();
    r_.vtu_files.push_back((*options_.vtu_dir / name).string());
  }

  const PlateImpactModel& b_;
  const PlateImpactSetup& s_;
  const PlateImpactRunOptions& options_;
  PlateImpactResult& r_;
  const fe::Nodes& nodes_;
  const long i_rubber_, i_cords_, i_plate_;
  double next_sample_ = 0.0, next_progress_ = 0.1;
  std::size_t next_vtu_ = 0;
  bool in_contact_ = false, first_seen_ = false;
  double t_on_ = 0.0;
  Intervals raw_;
  std::vector<std::pair<double, std::string>> plate_frames_;
  std::optional<fe::PvdSeries> ribbon_series_;
  std::vector<fe::Index> hex_conn_;
  std::vector<std::pair<double, double>> force_trace_;  // (t, |contact force|) every step
  double max_pen_ = 0.0;
  std::vector<WhereSample> where_trace_;
  std::vector<FrictionSample> fric_trace_;
  std::array<double, 3> f_prev_{0, 0, 0};
  double t_prev_ = 0.0;
  bool have_prev_ = false;
};

// Residual plastic strain (section 7.3, Fig. 18; 7.4.2): the outermost Gauss points' maxima
// over the plate, distal and near, and the distal maximum more than 30 mm from the first.
void record_plastic_maxima(const PlateImpactModel& b, PlateImpactResult& r) {
  const fe::Nodes& nodes = b.model.nodes();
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
}

// The ribbon's centre-of-mass velocity at the end, and the plate KE and ribbon state at and
// after the loss of contact (the end of the last force interval; the end of the run if none).
void record_after_contact(const PlateImpactModel& b, double t_end, PlateImpactResult& r) {
  const fe::Nodes& nodes = b.model.nodes();
  const PlateImpactHistory& H = r.history;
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
  const double t_loss = r.force_intervals.empty() ? t_end : r.force_intervals.back().second;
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
}

// Each plate element's residual plastic strain goes to the phase whose centre is nearest.
void assign_plastic_to_phases(const PlateImpactModel& b, std::vector<ContactPhase>& phases) {
  if (phases.empty()) return;
  const fe::Nodes& nodes = b.model.nodes();
  for (std::size_t e = 0; e < b.quads.size(); ++e) {
    const auto c = quad_centre(nodes, b.quads[e]);
    std::size_t best = 0;
    for (std::size_t p = 1; p < phases.size(); ++p)
      if (std::hypot(c[0] - phases[p].centre[0], c[1] - phases[p].centre[1]) <
          std::hypot(c[0] - phases[best].centre[0], c[1] - phases[best].centre[1]))
        best = p;
    const auto id = static_cast<fe::Index>(e);
    phases[best].max_plastic_distal =
        std::max(phases[best].max_plastic_distal, b.plate->surface_plastic_strain(id, -1));
    phases[best].max_plastic_near =
        std::max(phases[best].max_plastic_near, b.plate->surface_plastic_strain(id, 1));
  }
}

}  // namespace

PlateImpactResult run_plate_impact(const models::MaterialSet& material, const PlateImpactSetup& s,
                                   const PlateImpactRunOptions& options) {
  PlateImpactModel b = build_plate_impact(material, s);
  fe::Model& model = b.model;
  PlateImpactResult r;
  r.setup = s;
  record_model(b, r);

  ImpactRecorder recorder(b, s, options, r);
  const fe::RunStats st =
      model.run(s.t_end, fe::Output::every_steps(1), [&](fe::Model& m) { recorder(m); });
  recorder.finish(model.output_time());

  r.contact_intervals = merge_contact_intervals(recorder.raw_contact());
  r.force_intervals = force_intervals(recorder.force_trace(), r.peak_contact_force);
  r.steps = st.steps, r.wall_seconds = st.wall_seconds, r.dt_first = st.dt_first,
  r.dt_smallest = st.dt_smallest;
  r.energy_error_end = st.energy_error;
  r.max_penetration = b.contact->max_penetration();
  r.max_penetration_ratio = b.contact->max_penetration_ratio();
  const fe::EnergyReport& E = model.energies();
  r.ke_ribbon_end = node_set_kinetic(model.nodes(), b.ribbon_nodes);
  r.ie_ribbon_end = recorder.ribbon_internal(E);
  r.ie_plate_end = recorder.plate_internal(E);
  r.sliding_end = b.contact->sliding_energy();
  r.friction_end = b.contact->friction_energy();
  r.hourglass_end = E.hourglass;
  r.bulk_viscosity_end = b.rubber->bulk_viscosity_work();

  record_plastic_maxima(b, r);
  record_after_contact(b, model.output_time(), r);
  r.phases = contact_phases(r.force_intervals, recorder.where_trace(), recorder.friction_trace());
  assign_plastic_to_phases(b, r.phases);
  if (options.vtu_dir) recorder.write_plate_collection();
  return r;
}

}  // namespace calib::specimens
