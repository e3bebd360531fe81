// The contact history of the plate impact as [KM07] section 7.3 describes it: intervals in
// contact, the sliding-contact phases of the contact force, and per phase where it happened and
// what friction did. Pure functions of the per-step traces that run_plate_impact() records
// (plate_impact.hpp), so that each definition can be checked on a hand-made trace.
//
// Example:
//   std::vector<std::pair<double, double>> raw = {{0.10, 0.20}, {0.21, 0.60}, {0.90, 0.905}};
//   auto iv = calib::specimens::merge_contact_intervals(raw);   // {{0.10, 0.60}}
#pragma once

#include <array>
#include <utility>
#include <vector>

namespace calib::specimens {

using Intervals = std::vector<std::pair<double, double>>;  // (start, end), ms

// One contact phase (a force interval): where it happened and what it did.
struct ContactPhase {
  double start = 0, end = 0;       // ms, absolute
  std::array<double, 2> centre{};  // penetration-weighted mean slave position (X, Y), mm
  double max_plastic_distal = 0, max_plastic_near = 0;  // residual, elements nearest to this phase
  // Friction state over the phase (fe::NodeToSurfaceContact's split of the contact force, every
  // step): |integral of the normal / tangential force on the ribbon| (N ms), the friction work
  // (mJ), the share of the normal impulse carried by sticking slaves (trial force inside the
  // Coulomb cone), and the normal-force-weighted slip speed |v_t| over the phase's first and
  // last 0.02 ms (m/s). Rigid-body impact theory: once slip stops, the tangential impulse and
  // the friction loss are set by the kinematics, not by mu (whether it stops:
  // docs/validation-plate-impact.md, "Sliding energy" item 5).
  double normal_impulse = 0, tangential_impulse = 0, friction_work = 0, stick_share = 0;
  double slip_speed_start = 0, slip_speed_end = 0;
};

// Per step in contact: t, then the penetration-weighted slave position sum w X, sum w Y and
// sum w (w = penetration): where each phase happened (section 7.3: initial vs secondary area).
using WhereSample = std::array<double, 4>;
// Per step: the contact force split and the friction state (fe::NodeToSurfaceContact).
struct FrictionSample {
  double t;
  std::array<double, 3> fn, ft;  // normal and tangential force on the ribbon, N
  double stick, all, slip_w, e_fric;
};

// Separations shorter than 0.02 ms merged, then intervals shorter than 0.02 ms dropped (single
// nodes touching): PlateImpactResult::contact_intervals from the raw on/off intervals.
Intervals merge_contact_intervals(const Intervals& raw);

// The sliding-contact phases: the contact force (t, |F|) of every step averaged over 0.02 ms
// windows (the per-step force is spiky: single nodes hitting segment edges), above 10 % of its
// largest window mean, then merged as merge_contact_intervals(). `peak` receives that largest
// window mean (N).
Intervals force_intervals(const std::vector<std::pair<double, double>>& force_trace, double& peak);

// One ContactPhase per force interval: centre and friction state from the traces
// (trapezoidal in the force-evaluation times); the plastic maxima are the caller's.
std::vector<ContactPhase> contact_phases(const Intervals& force_intervals,
                                         const std::vector<WhereSample>& where_trace,
                                         const std::vector<FrictionSample>& friction_trace);

}  // namespace calib::specimens
