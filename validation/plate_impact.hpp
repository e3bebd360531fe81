// The run of the [KM07] section 7 validation event (plate_impact_model.hpp builds it): the
// ribbon flies onto the plate under one explicit integration, observed at every step; the
// result holds the histories and the measurements the paper's section 7.3 / 7.4 report
// (contact phases, energy partition, gauge strains, residual plastic strain).
//
// Stages (plate_impact.cpp): build the model, observe every step (ImpactRecorder: contact,
// impulse, energies, gauges, histories, VTU frames), then derive from the traces the contact
// and force intervals, the contact phases (plate_impact_contact.hpp), the end state and the
// plate's plastic maxima.
//
// Example:
//   auto setup = calib::specimens::PlateImpactSetup::paper();
//   auto res = calib::specimens::run_plate_impact(calib::models::MaterialSet{}, setup);
//   std::cout << calib::specimens::plate_impact_report(res);   // plate_impact_report.hpp
#pragma once

#include "validation/plate_impact_contact.hpp"
#include "validation/plate_impact_model.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace calib::specimens {

// Histories sampled every sample_dt (mJ for energies), t^n pairing as fe::Model documents.
struct PlateImpactHistory {
  std::vector<double> t;                                  // ms
  std::vector<double> ke_ribbon, ke_plate, ke_plate_rot;  // plate KE incl. rotational
  std::vector<double> ie_ribbon,
      ie_plate;  // deformation (rubber + cords incl. bulk viscosity; shells)
  std::vector<double> sliding, friction, hourglass, total,
      balance;                            // total = kinetic + internal + hg + contact
  std::vector<double> contact_force;      // N, |sum of contact forces on the ribbon|
  std::vector<int> active;                // contact nodes
  std::vector<double> penetration;        // mm, largest current over the slaves
  std::array<std::vector<double>, 4> sg;  // SG1..SG4 distal total strain
  std::vector<double> pitch_deg;  // ribbon long axis (back -> front) to the plate, + = nose down
};

struct PlateImpactResult {
  PlateImpactSetup setup;
  // Model bookkeeping.
  double ribbon_mass = 0, plate_mass = 0, kinetic_energy0 = 0, reduced_density = 0,
         volume_fraction = 0;
  double cord_angle_deg = 0;
  std::size_t hexes = 0, cables = 0, shells = 0, nodes = 0, slaves = 0;
  // Run.
  long steps = 0;
  double wall_seconds = 0, dt_first = 0, dt_smallest = 0;
  double energy_error = 0;  // max over the samples of |balance| / largest energy
  double energy_error_end = 0;
  double max_penetration = 0, max_penetration_ratio = 0;  // mm, / plate thickness
  double max_penetration_time = 0;                        // ms, absolute
  std::array<double, 3> max_penetration_at{};             // slave node position then (mm)
  double first_contact = 0;  // ms (absolute; intervals are reported relative to it too)
  // ms, absolute. Any slave in contact, separations < 0.02 ms merged, then blips < 0.02 ms
  // dropped (single nodes touching); and the same for the contact force, averaged over 0.02 ms
  // windows, above 10 % of its largest window mean (the sliding contacts of section 7.3; the
  // threshold was chosen after seeing the force trace - a definition, not a fit).
  std::vector<std::pair<double, double>> contact_intervals, force_intervals;
  double peak_contact_force = 0;  // N, largest 0.02 ms window mean
  // Energies (mJ): at the end and the peak over the run.
  double ke_ribbon_end = 0, ke_plate_peak = 0, ie_ribbon_peak = 0, ie_ribbon_end = 0,
         ie_plate_peak = 0, ie_plate_end = 0, sliding_end = 0, friction_end = 0, hourglass_end = 0,
         bulk_viscosity_end = 0;
  std::array<double, 4> peak_strain{};  // largest |strain| with its sign
  std::array<double, 4> peak_time{};    // ms
  double max_plastic_distal = 0, max_plastic_near = 0;
  std::array<double, 2> max_plastic_distal_at{}, max_plastic_near_at{};  // element centre (X, Y)
  double max_plastic_distal_secondary = 0;  // distal max outside 30 mm of the primary maximum
  // Measurements for the paper comparison (report.md "Differences over 20 %").
  std::vector<ContactPhase> phases;  // one per force interval; elements go to the nearest centre
  double normal_end = 0;             // sliding_end - friction_end: penalty-spring part, mJ
  double ke_plate_end = 0, ke_plate_rot_peak = 0, ke_plate_at_loss = 0,
         ke_plate_mean_after = 0;                       // mJ
  double ie_plate_at_ke_peak = 0, t_ke_plate_peak = 0;  // mJ, ms (absolute)
  double ke_ribbon_at_loss = 0;                         // mJ, at the end of the last force interval
  std::array<double, 3>
      impulse{};  // N ms = g m/s: time integral of the contact force on the ribbon
  std::array<double, 3> ribbon_velocity_end{};  // m/s, centre of mass
  double pitch0_deg = 0, pitch_at_loss_deg = 0, pitch_end_deg = 0;
  // Slave-cycles caught by the contact's convex-edge gap fallback (fe::NodeToSurfaceContact::
  // gap_contacts) and the first / last time one was (ms, absolute; 0 if none).
  long gap_contacts = 0;
  double gap_first = 0, gap_last = 0;
  PlateImpactHistory history;
  std::vector<std::string> vtu_files;
};

struct PlateImpactRunOptions {
  std::optional<std::filesystem::path> vtu_dir;        // ribbon_*.vtu + plate_*.vtu + .pvd
  std::function<void(double t, long steps)> progress;  // every ~0.1 ms
};

// Builds and runs the event; throws fe::SimulationFailure when a check fails.
PlateImpactResult run_plate_impact(const models::MaterialSet& material,
                                   const PlateImpactSetup& setup,
                                   const PlateImpactRunOptions& options = {});

}  // namespace calib::specimens
