// The plate impact as text: CSV histories, JSON measurements and the markdown comparison with
// [KM07] section 7 (see plate_impact_report.hpp).
#include "validation/plate_impact_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace calib::specimens {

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

// The run's set-up, our reading of the impact geometry and the model against the paper's.
void report_setup_and_model(std::string& o, const PlateImpactResult& r) {
  const auto& s = r.setup;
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
}

// Contact and force intervals against section 7.3's times, and the largest penetration.
void report_contact(std::string& o, const PlateImpactResult& r) {
  const PaperPlateImpact P;
  const double t0 = r.first_contact;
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
}

// The energy partition (Fig. 16, section 7.3) and the energy balance.
void report_energies(std::string& o, const PlateImpactResult& r) {
  const PaperPlateImpact P;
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
}

// Peak gauge strains on the distal surface (Fig. 12, 17).
void report_strains(std::string& o, const PlateImpactResult& r) {
  const PaperPlateImpact P;
  const double t0 = r.first_contact;
  o += "## Plate strains (distal surface; Fig. 12, 17)\n\n| gauge | component | peak | at (ms) | "
       "paper (Fig. 17b, read off) |\n|---|---|---|---|---|\n";
  const char* comp[4] = {"x", "y", "x", "y"};
  const char* paper_sg[4] = {"not stated (curve label near 0.006)", "0.014-0.016 (table 9 row 54)",
                             "not stated (near 0)", "not stated (small, negative)"};
  for (int g = 0; g < 4; ++g)
    o += fmt::format("| SG{} | {} | {:.5f} | {:.3f} | {} |\n", g + 1, comp[g], r.peak_strain[g],
                     r.peak_time[g] - t0, paper_sg[g]);
  o += fmt::format("\nSG2 vs paper {}: {}.\n\n", P.sg2_peak, diff(r.peak_strain[1], P.sg2_peak));
}

// Residual plastic strain (Fig. 18; section 7.4.2), overall and per contact phase.
void report_plastic(std::string& o, const PlateImpactResult& r) {
  const PaperPlateImpact P;
  const double t0 = r.first_contact;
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
}

// The measurements behind the differences over 20 % from the paper: sliding energy, impulse,
// slip speed, pitch, plate kinetic energy at different instants.
void report_differences(std::string& o, const PlateImpactResult& r) {
  const auto& s = r.setup;
  const double t0 = r.first_contact;
  // The measurements behind the differences over 20 % (explained in
  // docs/validation-plate-impact.md).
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
}

// What those measurements say about each difference over 20 %.
void report_explanations(std::string& o, const PlateImpactResult& r) {
  const PaperPlateImpact P;
  const double it = std::hypot(r.impulse[0], r.impulse[1]);
  // The explanations: docs/validation-plate-impact.md "The differences over 20 %".
  o += "### Explanations\n\n";
  o += fmt::format(
      "- Sliding: same definition as LS-DYNA's (above); the penalty part is {:.1f} % of it, so the "
      "difference to "
      "the paper's 30 J is friction work, not bookkeeping. Friction work = |tangential impulse| x "
      "mean slip speed = "
      "{:.0f} N ms x {:.1f} m/s; 30 J with these impulses needs a slip speed of {:.1f} m/s. "
      "Measured sensitivities "
      "(docs/validation-plate-impact.md): SLSFAC 0.1 -14 %; mu 0.6 / 0.95 within +5 %.\n",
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
}

}  // namespace

std::string plate_impact_report(const PlateImpactResult& r) {
  std::string o;
  report_setup_and_model(o, r);
  report_contact(o, r);
  report_energies(o, r);
  report_strains(o, r);
  report_plastic(o, r);
  report_differences(o, r);
  report_explanations(o, r);
  return o;
}

std::string format_intervals(const std::vector<std::pair<double, double>>& iv, double t0) {
  std::string o;
  for (const auto& [a, e] : iv)
    o += fmt::format("{}{:.3f}-{:.3f}", o.empty() ? "" : ", ", a - t0, e - t0);
  return o.empty() ? "none" : o;
}

}  // namespace calib::specimens
