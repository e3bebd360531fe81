// The section 7.4 studies of the plate impact (see plate_impact_study.hpp).
#include "validation/plate_impact_study.hpp"

#include "validation/plate_impact_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace calib::specimens {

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

namespace {

// The run's label in the study tables: its velocity or its friction coefficient.
std::string run_label(bool vel, const PlateImpactResult& r) {
  return vel ? fmt::format("{:.0f} m/s", r.setup.velocity)
             : fmt::format("mu {:.3f}", r.setup.friction);
}

// Residual plastic maximum of contact phase i (distal or near surface), "-" without it.
std::string phase_plastic(const PlateImpactResult& r, std::size_t i, bool distal) {
  return i < r.phases.size() ? fmt::format("{:.4f}", distal ? r.phases[i].max_plastic_distal
                                                            : r.phases[i].max_plastic_near)
                             : std::string("-");
}

// One row per run: contact phases, energies, gauges, plastic maxima, pitch, cost.
void study_runs_table(std::string& o, bool vel, const std::vector<PlateImpactResult>& runs,
                      const std::vector<double>& cpu) {
  o += "| run | contact phases (force) | any node | proj. def. | sliding (friction + penalty) | "
       "plate KE peak / end | plate def. end "
       "| SG1 | SG2 | SG3 | SG4 | distal max (X, Y) | distal phase 1 / phase 2 | near max (X, Y) | "
       "near phase 1 / 2 | pitch at loss "
       "| KE proj. end | energy err. | CPU s |\n";
  o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const double t0 = r.first_contact;
    o += fmt::format(
        "| {} | {} | {} | {:.1f} | {:.1f} ({:.1f} + {:.1f}) | {:.1f} / {:.1f} | {:.1f} | {:.4f} | "
        "{:.4f} | {:.4f} | {:.4f} | {:.4f} ({:.0f}, {:.0f}) "
        "| {} / {} | {:.4f} ({:.0f}, {:.0f}) | {} / {} | {:.0f} deg | {:.1f} | {:.2f} % | {:.0f} "
        "|\n",
        run_label(vel, r), format_intervals(r.force_intervals, t0),
        format_intervals(r.contact_intervals, t0), 1e-3 * r.ie_ribbon_peak, 1e-3 * r.sliding_end,
        1e-3 * r.friction_end, 1e-3 * r.normal_end, 1e-3 * r.ke_plate_peak, 1e-3 * r.ke_plate_end,
        1e-3 * r.ie_plate_end, r.peak_strain[0], r.peak_strain[1], r.peak_strain[2],
        r.peak_strain[3], r.max_plastic_distal, r.max_plastic_distal_at[0],
        r.max_plastic_distal_at[1], phase_plastic(r, 0, true), phase_plastic(r, 1, true),
        r.max_plastic_near, r.max_plastic_near_at[0], r.max_plastic_near_at[1],
        phase_plastic(r, 0, false), phase_plastic(r, 1, false), r.pitch_at_loss_deg,
        1e-3 * r.ke_ribbon_end, 100 * r.energy_error, k < cpu.size() ? cpu[k] : r.wall_seconds);
  }
}

// Contact phase centres, the impulse on the ribbon and the mean slip speed per run.
void study_centres_table(std::string& o, bool vel, const std::vector<PlateImpactResult>& runs) {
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
                     run_label(vel, r), c.empty() ? "-" : c, r.impulse[0], r.impulse[1],
                     r.impulse[2], it > 0 ? r.friction_end / it : 0.0, r.ribbon_velocity_end[0],
                     r.ribbon_velocity_end[2]);
  }
}

// Section 7.4.1's statements and ours against them.
void velocity_statements(std::string& o, const std::vector<PlateImpactResult>& runs) {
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
}

// Section 7.4.2's statements and numbers and ours against them.
void friction_statements(std::string& o, const std::vector<PlateImpactResult>& runs) {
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
    o += fmt::format("| {:.3f} | {} / {} | {} | {} | {} |\n", mu, phase_plastic(r, 0, true),
                     phase_plastic(r, 1, true), paper, phase_plastic(r, 1, false), near);
  }
}

}  // namespace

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
  study_runs_table(o, vel, runs, cpu);
  study_centres_table(o, vel, runs);
  o += "\n## The paper's statements (quoted from the text; the figures' curves are not in the text "
       "and are not digitised)\n\n";
  if (vel)
    velocity_statements(o, runs);
  else
    friction_statements(o, runs);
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

}  // namespace calib::specimens
