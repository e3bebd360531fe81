// The validation event of [KM07] section 7: a 28 g tyre ribbon hits a clamped 2024 aluminium
// plate at 30 deg and 135 m/s (docs/theory.md table 9, rows 30-60).
//
// Model (section 7.2):
//   ribbon  60 long x 15 wide x 29.7 deep mm (x', y', z' of the ribbon), 24 x 6 x 18 hexes of
//           2.5 x 2.5 x 1.65 mm (Fig. 11), Mooney-Rivlin (Table 1) + 8 cord layers parallel to
//           (x', y') on the node planes nearest to equal z' spacing, shared-node cables along the
//           diagonal family (i, j) -> (i + 3, j + 1) every third line: 18.43 deg to x', cord
//           spacing one cell (2.5 mm) in y' ([KM07] section 8: (dy fz)_fine = 9.365 mm^2).
//           Reduced density rho = m / (V_rubber (1 + r)) for both parts so that the ribbon
//           weighs the measured 28 g (section 7.1; docs/theory.md 3.5 with the mass given).
//   plate   260 x 260 x 1.6 mm free span in the global (X, Y) plane, mid-surface Z = 0,
//           40 x 40 Belytschko-Tsay shells of 6.5 mm, 5 Gauss points, MAT_024 with Table 2,
//           E = 72 GPa (nu 0.33, rho 2700 kg/m^3 assumed, docs/theory.md 10.7), all six DOFs
//           of the boundary nodes fixed (clamped, 5.8).
//   contact *CONTACT_NODES_TO_SURFACE: every ribbon surface node a slave, the plate's shell
//           segments the master, both faces (+-t/2), Coulomb mu = 0.778 (section 7.2, 7.3).
//           Penalty from the master segment (7.2: k = SLSFAC K A / diagonal, SLSFAC 0.2, see
//           penalty_scale) - the rubber's own
//           nodal stiffness is ~90 times softer and lets the ribbon sink a quarter of the
//           plate thickness into it; the contact springs enter the stable step (6.3).
//   step    TSSFAC 0.45 = half the LS-DYNA default 0.9 (section 7.2; docs/theory.md 6.3).
//
// Impact geometry (our reading of "(0, 0, 30 deg)" and of section 7.3, see the report): the
// ribbon flies along its long axis x', which is inclined at 30 deg to the plate and lies in the
// (X, Z) plane, pointing down (-Z) and in the direction of impact (+X, where the gauges SG3/SG4
// are). The rotation (0, 0, 30 deg) is about the ribbon's own z' axis, so z' (the 29.7 mm depth)
// lies along the plate (global -Y) and the 15 mm width y' is in the plane of incidence: the
// ribbon's 60 x 29.7 mm side face slaps onto the plate and the ribbon bends in its flexible
// direction (ImpactPlane::width). ImpactPlane::depth puts z' in the plane of incidence instead.
// The ribbon centroid starts over the plate centre (X = Y = 0, section 7.1), its lowest corner
// `gap` above the plate's upper face.
//
// Gauges (5.7 end, Fig. 12): distal (-Z) surface total strain of four elements: SG1 (x strain)
// and SG2 (y strain) in the elements just right of the centre, below and above the X axis;
// SG3 (x) and SG4 (y) in the elements whose centres are 100.75 mm from the +X edge.
//
// This header: the set-up and the built model (plate_impact_model.cpp); the run is
// plate_impact.hpp, its reports plate_impact_report.hpp, the section 7.4 studies
// plate_impact_study.hpp and section 8's full-scale case full_scale.hpp.
//
// Example:
//   auto setup = calib::specimens::PlateImpactSetup::paper();
//   auto model = calib::specimens::build_plate_impact(calib::models::MaterialSet{}, setup);
//   double m = model.ribbon_mass;   // g, 28 by construction (section 7.1)
#pragma once

#include "calib/fe/cable.hpp"
#include "calib/fe/contact.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"
#include "models/material_set.hpp"
#include "specimens/corded_rubber.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace calib::specimens {

// Which cross-section axis of the ribbon lies in the plane of incidence (see above).
enum class ImpactPlane { width, depth };

struct PlateImpactSetup {
  // Ribbon (section 7.1, 7.2, Fig. 11).
  double ribbon_lx = 60.0, ribbon_ly = 15.0, ribbon_dz = 1.65;  // mm; depth = nz dz = 29.7
  int ribbon_nx = 24, ribbon_ny = 6, ribbon_nz = 18;
  int cord_layers = 8, cord_k = 3, cord_stride = 3;
  double ribbon_mass = 28.0;  // g
  // Plate (section 7.1, 7.2).
  double plate_span = 260.0, plate_thickness = 1.6;  // mm (span along X)
  int plate_elements = 40;                           // along X: 6.5 mm shells
  // A rectangular panel (section 8's full-scale case): span and elements along Y; 0 = square.
  double plate_span_y = 0.0;
  int plate_elements_y = 0;
  int plate_nip = 5;
  // Impact (section 7.3).
  double velocity = 135.0;  // m/s = mm/ms
  double angle_deg = 30.0;  // between the ribbon's long axis (= velocity) and the plate
  ImpactPlane plane = ImpactPlane::width;
  double gap = 0.2;  // mm, lowest ribbon node above the plate's upper face at t = 0
  // Where "the plate centre coincides with the centre of the ribbon" (section 7.1) holds:
  // trajectory - the ribbon centroid's line of flight passes through the plate centre (a gun
  // aimed at the centre; first contact then ~15 mm before it); over_centre - the centroid starts
  // over the plate centre (first contact ~22 mm beyond it, at +X).
  enum class Aim { trajectory, over_centre } aim = Aim::trajectory;
  double friction = 0.778;  // section 7.2
  // x SLSFAC 0.1 of the master penalty (7.2). 2 (SLSFAC 0.2): with LS-DYNA's 0.1 the leading
  // edge, crushed against the plate at ~0.16 ms (~3 kN on one node), sinks 6.1 % of t (1.5: 4.8 %,
  // 2: 3.9 %; energy error 0.2 / 0.7 / 1.1 %).
  double penalty_scale = 2.0;
  bool contact_limits_step = true;
  // Run.
  double tssfac = 0.45;      // docs/theory.md 6.3, open point 10.2
  double t_end = 3.5;        // ms (Fig. 16)
  double sample_dt = 0.002;  // ms between history samples
  std::vector<double> vtu_times{0.0, 0.3, 0.6, 0.68, 0.8, 1.16, 2.0, 3.5};  // ms (Figs. 14, 15)

  std::string title = "tyre ribbon on a clamped 2024 aluminium plate ([KM07] section 7)";

  static PlateImpactSetup paper() { return {}; }
  // [KM07] section 8's full-scale fragment (425 x 100 x 28 mm, 1.335 kg, 7.46 x 7.2 x 3.5 mm
  // hexes, seven cord layers at ~17.7 deg, 114 m/s, 30 deg) on OUR ASSUMED target: a flat
  // clamped 600 x 400 x 2 mm 2024 panel of 6.25 mm shells (the paper's wing access panel is not
  // specified in the text). The cord area is the caller's (scale by beta, Eq. 6).
  static PlateImpactSetup full_scale();
  // The same ribbon on an n times finer hex mesh (mesh sensitivity): n x the elements along each
  // axis, dz / n, and cord_stride x n, so that the kept cord lines (c = i - k j, c % stride == 0)
  // are the same lines in space (every 3 x 2.5 = 7.5 mm along x' for the paper's ribbon), cut
  // into n x as many cables; cord angle atan(dy / (k dx)) and total mass unchanged.
  PlateImpactSetup ribbon_refined(int n) const;
  double plate_span_along_y() const { return plate_span_y > 0 ? plate_span_y : plate_span; }
  int plate_elements_along_y() const {
    return plate_elements_y > 0 ? plate_elements_y : plate_elements;
  }
};

// The built model. Observers point into `model` (sets live on the heap: moving is fine).
// The ribbon is a CordedRubber (specimens/corded_rubber.hpp), as the virtual tests' specimens.
struct PlateImpactModel : CordedRubber {
  explicit PlateImpactModel(fe::Model m) : model(std::move(m)) {}
  fe::Model model;
  fe::ShellSet* plate = nullptr;
  fe::ShellRotations* plate_rotations = nullptr;
  fe::NodeToSurfaceContact* contact = nullptr;
  fe::NodeSet ribbon_nodes, plate_nodes, clamped, slaves;
  fe::NodeSet ribbon_front,
      ribbon_back;  // x' = max (leading) and x' = min end faces: the ribbon's pitch
  fe::HexConnectivity hexes;
  fe::QuadConnectivity quads;
  std::array<fe::Index, 4> gauge_elements{};                          // SG1..SG4
  std::array<int, 4> gauge_component{0, 1, 0, 1};                     // x, y, x, y
  std::array<double, 3> direction{};                                  // unit velocity of the ribbon
  double ribbon_mass = 0.0, plate_mass = 0.0, kinetic_energy0 = 0.0;  // g, g, mJ
  int cord_count = 0;
};

PlateImpactModel build_plate_impact(const models::MaterialSet& material,
                                    const PlateImpactSetup& setup);

// Translational kinetic energy of a node set (mJ in g, mm, ms): the ribbon's, the plate's.
double node_set_kinetic(const fe::Nodes& nodes, const fe::NodeSet& set);

}  // namespace calib::specimens
