// Runnable input decks of the virtual tests, with the calibrated material, so that a user can
// rerun the laboratory test of a fit in their own solver: the same mesh, cords, loading and
// measured quantity as specimens::build() (specimen.hpp), written as
//
//   CalculiX / Abaqus .inp (quasi-static tests: tension_x, tension_y, compression_prism,
//     compression_cylinder): one *STATIC, NLGEOM step along the prescribed motion; rubber
//     C3D8I with *HYPERELASTIC, MOONEY-RIVLIN (C10 = A1, C01 = A2, D1 from nu, the split form
//     of calculix.hpp); cords as tension-only SPRINGA springs (calculix.hpp SpringGroup, one
//     *SPRING table per distinct E CA / L0), embedded cord nodes tied to their host hexes by
//     *EQUATION with the trilinear weights (calculix.hpp LinearTie); tension: grip faces moved
//     +-U/2 along the load with the lateral DOFs held (the specimens' grips, [KM07] §4);
//     compression with friction > 0: the platen faces bonded (no slip; the explicit specimen's
//     walls have friction 0.778, which holds the contact faces in stick over most of the test,
//     and calib's own static path uses the same stick condition); with friction 0: the platen
//     faces slide freely (held in z only, the in-plane rigid motion removed at two support
//     nodes that a homogeneous lateral expansion leaves in place). Reaction totals of LOAD and
//     SUPPORT per increment in job.dat. Impacts are dynamic and not written (ccx's implicit
//     *DYNAMIC is not the explicit test): use the LS-DYNA deck.
//   LS-DYNA keyword .k (every test): the material cards of calib/io/lsdyna_cards.hpp (MAT_027,
//     MAT_071 + SECTION_BEAM ELFORM 6) and *NODE, *ELEMENT_SOLID (ELFORM 2, the selectively
//     reduced hex, closest to calib's F-bar hex), *ELEMENT_BEAM for shared-node cords,
//     *ELEMENT_MASS for the traction-free cut cord ends of compression specimens (their mass,
//     no stiffness); tension: *BOUNDARY_PRESCRIBED_MOTION_SET velocity curves (the smooth ramp
//     of the specimen then constant speed) and *BOUNDARY_SPC_SET on the grips,
//     *DATABASE_NODAL_FORCE_GROUP of the load face; compression and impacts: rigid shell
//     platens (*MAT_RIGID) in *CONTACT_AUTOMATIC_NODES_TO_SURFACE with FS = FD = friction,
//     the top platen driven by *BOUNDARY_PRESCRIBED_MOTION_RIGID (quasi-static) or given the
//     impactor mass and *INITIAL_VELOCITY_GENERATION (drop hammer, gas gun), *DATABASE_RCFORC.
//     Embedded cords are not written for LS-DYNA (their *CONSTRAINED_BEAM_IN_SOLID card is
//     not verified here): DeckError.
//   The plate impact of [KM07] section 7 (and the full-scale case of section 8) as an LS-DYNA
//   deck: lsdyna_plate_impact_deck() below.
// Units throughout: mm, ms, g, N, MPa (models/units.hpp), stated at the top of each deck.
//
// Example:
//   auto setup = calib::specimens::Setup::paper(calib::specimens::Test::tension_y);
//   auto deck = calib::specimens::calculix_specimen_deck(material, setup);
//   calib::specimens::calculix::write_deck("tension_y.inp", deck);       // or calculix::run(deck)
//   auto curve = calib::specimens::curve_from_calculix(run_result, setup, material);
//   calib::io::write_file_atomically("tension_y.k",
//   calib::specimens::lsdyna_specimen_deck(material, setup));
#pragma once

#include "decks/calculix.hpp"
#include "specimens/specimen.hpp"
#include "validation/plate_impact_model.hpp"

#include <string>

namespace calib::specimens {

struct CalculixDeckOptions {
  calculix::Element element = calculix::Element::C3D8I;
  // Increment control of the *STATIC step (step time 0..1 = 0..max_strain): also the output
  // spacing (one RF total per converged increment).
  double increment = 0.02;
  double minimum_increment = 1e-6;
  int max_increments = 2000;
};

// The CalculiX deck of a quasi-static test (see the header comment). Throws DeckError for an
// impact test and std::invalid_argument for a Setup that specimens::build() rejects.
calculix::Deck calculix_specimen_deck(const models::MaterialSet& material, const Setup& setup,
                                      const CalculixDeckOptions& options = {});

// What the laboratory measures, from a ccx run of calculix_specimen_deck(): the columns
// strain (-), stress (MPa, nominal, positive in tension and in compression as specimens'
// curves), force (N) of the LOAD set's reaction along the load, one row per increment.
Curve curve_from_calculix(const calculix::RunResult& run, const models::MaterialSet& material,
                          const Setup& setup);

// The LS-DYNA keyword deck of any test (see the header comment). Throws DeckError for
// embedded cords.
std::string lsdyna_specimen_deck(const models::MaterialSet& material, const Setup& setup);

// The LS-DYNA keyword deck of the [KM07] section 7 plate impact (or of section 8's full-scale
// case, PlateImpactSetup::full_scale()): build_plate_impact()'s model node for node and element
// for element, so that calib validate's figures can be checked in LS-DYNA:
//   the material cards of calib/io (MAT_027 rubber, MAT_071 cables + SECTION_BEAM ELFORM 6 at
//   the reduced density that makes the ribbon's mass, MAT_024 with Table 2 for the plate);
//   *ELEMENT_SOLID (ELFORM 2), *ELEMENT_BEAM, *ELEMENT_SHELL (ELFORM 2 = Belytschko-Tsay, NIP
//   points through the thickness); the plate's boundary nodes clamped (*BOUNDARY_SPC_SET);
//   *INITIAL_VELOCITY of the ribbon; *CONTACT_AUTOMATIC_NODES_TO_SURFACE of the ribbon's
//   surface nodes on the plate part, FS = FD = friction, SLSFAC = 0.1 x penalty_scale;
//   TSSFAC, end time and LS-DYNA's default bulk viscosity as calib runs them; GLSTAT (sliding
//   energy with friction, SLNTEN 2), MATSUM, SLEOUT, RCFORC and ELOUT of the four gauge
//   elements (*DATABASE_HISTORY_SHELL, SG1..SG4). The deck's comments name what is not the
//   same by construction (shell hourglass card, drilling and rotary inertia; contact step
//   control and release depth).
std::string lsdyna_plate_impact_deck(const models::MaterialSet& material,
                                     const PlateImpactSetup& setup);

}  // namespace calib::specimens
