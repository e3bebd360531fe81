// [KM07] section 8's full-scale case: its set-up and its report (see full_scale.hpp).
#include "validation/full_scale.hpp"

#include "validation/plate_impact_report.hpp"

#include <fmt/format.h>

namespace calib::specimens {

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
      t0, format_intervals(r.force_intervals, t0), format_intervals(r.contact_intervals, t0),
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
