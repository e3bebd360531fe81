// The parameter sets that travel between the rooms: the tyre material of [KM07] (Mooney-Rivlin
// matrix + tension-only cords) and the J2 metal of the plate. Plain values, no behaviour beyond
// derived quantities; the laws themselves live in rubber_law.hpp (the list of rubber laws),
// cable.hpp, j2_plasticity.hpp. Units: calib::units (MPa, mm^2, g/mm^3).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace calib::models {

// Which rubber law the matrix uses: an index into models::RubberLaws (models/rubber_law.hpp,
// the one registration of the laws), which also gives each law its name ("mat027", "split",
// "yeoh"), its parameters and its factory. The two Mooney-Rivlin forms have named constants
// (docs/theory.md 1.2 vs 1.5, open point 10.1): MAT_027 for LS-DYNA parity, the split form
// for Abaqus/CalculiX; rubber_law.hpp checks that they are the list's first two entries.
struct RubberForm {
  std::size_t index = 0;
  friend constexpr bool operator==(RubberForm, RubberForm) = default;
  static const RubberForm mat027, split;
};
inline constexpr RubberForm RubberForm::mat027{0};
inline constexpr RubberForm RubberForm::split{1};

struct MaterialSet {
  // Rubber matrix ([KM07] Table 1).
  double A1 = 0.5;    // MPa  (= LS-DYNA A = C10; also the Yeoh C10)
  double A2 = 4.2;    // MPa  (= LS-DYNA B = C01)
  double nu = 0.495;  // small-strain Poisson ratio of the rubber
  RubberForm form = RubberForm::mat027;
  double C20 = 0.0;       // MPa, Yeoh (I1bar-3)^2 constant (models/yeoh.hpp)
  double C30 = 0.0;       // MPa, Yeoh (I1bar-3)^3 constant
  double rho0 = 1.02e-3;  // g/mm^3, actual tyre density 1020 kg/m^3 ([KM07] section 3)
  // Prony series on the isochoric stress (models/prony.hpp): the first prony_terms pairs
  // (g_i, tau_i) are active; 0 = rate-independent. Split laws only (split, yeoh).
  int prony_terms = 0;
  double prony_g1 = 0.0, prony_g2 = 0.0, prony_g3 = 0.0, prony_g4 = 0.0;  // -
  double prony_tau1_ms = 1.0, prony_tau2_ms = 10.0, prony_tau3_ms = 100.0,
         prony_tau4_ms = 1000.0;  // ms

  // Cords ([KM07] Table 1): linear elastic in tension, nothing in compression.
  double cord_E = 250.0;          // MPa
  double cord_area = 3.0;         // mm^2 (diameter sqrt(4A/pi) = 1.954 mm)
  double cord_nu = 0.3;           // metadata only: MAT_071 has no Poisson ratio
  double cord_angle_deg = 18.43;  // to the x axis; atan(1/3) on the paper's meshes
  int cord_layers = 4;            // tensile specimens; 8 in the ribbon

  // Reduced density of both parts, rho = rho0 / (1 + r), r = V_fibres / V_rubber ([KM07] section
  // 3).
  double reduced_density(double volume_fraction_r) const {
    return rho0 / (1.0 + volume_fraction_r);
  }
};

// One fitted constant of a rubber law as the fit's parameter table sees it
// (calib/fit/parameters.hpp): its name in fit definitions and parameter files, the MaterialSet
// field it sets, its default row (value, physical bounds, typical magnitude for scaling, unit) and
// whether a parameter file must give it. Each law lists its own (kParameters in mooney_rivlin.hpp,
// yeoh.hpp).
struct LawParameter {
  const char* name;
  double MaterialSet::*field;
  double value, lower, upper, scale;
  const char* unit;
  bool required;
};

// Tabulated isotropic hardening: yield stress vs effective plastic strain (LS-DYNA MAT_024
// LCSS / EPS-ES pairs). Beyond the last point LS-DYNA extrapolates the last segment.
struct HardeningTable {
  std::vector<double> plastic_strain;  // -, starts at 0
  std::vector<double> stress;          // MPa, stress[0] = initial yield
};

struct J2Material {
  double E = 72.0e3;    // MPa ([KM07] section 7.2)
  double nu = 0.33;     // assumed: not in the paper (docs/theory.md 10.7)
  double rho = 2.7e-3;  // g/mm^3, assumed 2700 kg/m^3: not in the paper
  HardeningTable hardening;
};

// [KM07] Table 2: true stress - plastic strain of the 2024 aluminium alloy plate.
inline HardeningTable table2_aluminium() {
  return {{0.0, 0.002405, 0.00426, 0.00752, 0.01781, 0.06635, 0.08906},
          {276.0, 315.4, 332.8, 351.1, 380.7, 462.2, 495.0}};
}

inline J2Material paper_plate_material() {
  return J2Material{72.0e3, 0.33, 2.7e-3, table2_aluminium()};
}

}  // namespace calib::models
