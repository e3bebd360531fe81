// The explicit run of the virtual laboratory, specimens::simulate() (see specimen.hpp): the
// model of build() integrated by central differences under the prescribed motion or the
// impactor, observed every step by a load cell and an extensometer that average over the output
// bins, with the quasi-static check. Setup::solver = static_equilibrium goes to
// static_simulate.cpp instead.
#include "specimens/specimen.hpp"

#include "specimens/quasi_static.hpp"
#include "specimens/ramp.hpp"
#include "specimens/specimen_measures.hpp"
#include "specimens/static_simulate.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace calib::specimens {

namespace {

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

// One run on several threads (SimulateOptions::threads): this thread's OpenMP team size set for
// the run and restored after.
class TeamSize {
 public:
  explicit TeamSize(int n) {
#ifdef _OPENMP
    if (n > 0) saved_ = omp_get_max_threads(), omp_set_num_threads(n);
#else
    (void)n;
#endif
  }
  ~TeamSize() {
#ifdef _OPENMP
    if (saved_ > 0) omp_set_num_threads(saved_);
#endif
  }
  TeamSize(const TeamSize&) = delete;
  TeamSize& operator=(const TeamSize&) = delete;

 private:
  int saved_ = 0;
};

}  // namespace

// In this file rather than in specimen_measures.cpp, with Built::prescribed_displacement below:
// the per-step observer of simulate() inlines them, and GCC's contraction of a * b + c into FMAs
// there (-ffp-contract=fast, C++'s default) follows from what is inlined; defined elsewhere, the
// curves' time-weighted velocity and support-force means moved in their last bit.
double Built::prescribed_displacement(double t) const {
  if (is_impact(setup.test)) return 0.0;
  return ramp_displacement(setup.speed, ramp_time, t);
}

namespace {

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

namespace detail {  // specimen_measures.hpp: the static path measures with the same definitions
double cord_mid_section_force(const Built& b) { return cord_section_force(b); }
void write_vtu_frame(fe::PvdSeries& series, const Built& b, const std::vector<fe::Index>& conn,
                     double t) {
  write_frame(series, b, conn, t);
}
}  // namespace detail

namespace {

// The measured curve of an impact: load-displacement in kN, the platen's velocity and the
// support's load.
Curve impact_curve(const std::vector<double>& c_disp, const std::vector<double>& c_force,
                   const std::vector<double>& c_time, const std::vector<double>& c_vel,
                   const std::vector<double>& c_support) {
  std::vector<double> load(c_force.size()), support_load(c_support.size());
  for (std::size_t i = 0; i < load.size(); ++i)
    load[i] = c_force[i] / 1e3, support_load[i] = c_support[i] / 1e3;
  Curve c;
  c.columns = {{"displacement", "displacement", "mm", c_disp},
               {"load", "force", "kN", load},
               {"time", "time", "ms", c_time},
               {"velocity", "velocity", "m/s", c_vel},
               {"support_load", "force", "kN", support_load}};
  return c;
}

// The verdict of a quasi-static curve (judge_quasi_static; frictionless rubber-only compression
// also against its homogeneous path).
QuasiStaticVerdict quasi_static_verdict(const models::MaterialSet& material, const Built& b,
                                        const Curve& curve, const std::vector<double>& ke_max) {
  const Setup& setup = b.setup;
  const auto& strain = curve.column("strain").values;
  const auto& stress = curve.column("stress").values;
  QuasiStaticVerdict v = judge_quasi_static(strain, stress, ke_max, setup.max_strain);
  if (!is_tension(setup.test) && setup.friction == 0.0 && !b.cords) {
    std::vector<double> prony_time;  // the Prony clock of each point (HexSet::set_prony)
    if (material.prony_terms > 0)
      for (double t : curve.column("time").values)
        prony_time.push_back(t * b.rubber->prony_time_scale());
    judge_homogeneous_path(material, setup.max_strain, strain, stress, v, prony_time);
  }
  return v;
}

}  // namespace

// The run, observed every step by a load cell and an extensometer (`measure`).
//
// Output bins: the measured force is averaged over each bin (impulse / time), which is what a
// load cell behind a filter reports and removes the step-to-step chatter of a kinematic contact;
// the displacement is averaged the same way (time-weighted), so the pair is consistent. Bin
// width: t_end / (points - 1) (quasi-static), or the time the impactor would need for
// max_displacement / (points - 1) at its initial speed (impacts). The per-step observer stays
// one lambda over the run's locals: its floating-point accumulations are compiled as they were
// (GCC contracts a * b + c into FMAs differently once they are members of an object).
Result simulate(const models::MaterialSet& material, const Setup& setup,
                const SimulateOptions& options) {
  if (setup.solver == Solver::static_equilibrium)
    return detail::simulate_static(material, setup, options);  // static_simulate.cpp
  if (options.threads < 0) throw std::invalid_argument("specimens::simulate: threads must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  Built b = build(material, setup);
  fe::Model& model = b.model;
  // One run on several threads: the hex set's batches in parallel whatever its size.
  const TeamSize team(options.threads);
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
  if (impact)
    r.curve = impact_curve(c_disp, c_force, c_time, c_vel, c_support);
  else {
    r.curve = detail::quasi_static_curve(b, c_time, c_disp, c_force, c_cord, c_support, c_ke);
    r.stats.verdict = quasi_static_verdict(material, b, r.curve, c_ke_max);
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
  detail::record_model(b, st);
  return r;
}

}  // namespace calib::specimens
