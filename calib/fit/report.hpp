// Fit outputs, all written atomically (calib/io/atomic_file.hpp) into one folder:
//   params.json      values, bounds, free flag, std errors and 95 % intervals per parameter,
//                    stage summaries, flags, Drucker verdict (machine-readable)
//   report.md        Table-1-style table with confidence intervals, residual and R^2 per
//                    experiment, correlations, singular values, identifiability findings,
//                    Drucker verdict, failed-step count, wall time
//   report.html      report.md's content with the figures inline, one self-contained file
//                    (calib/io/html.hpp)
//   fit_<exp>.svg/.png  measured vs fitted per experiment (last stage that used it)
//   convergence.svg/.png  cost per iteration, all stages
//   tyre.k, tyre_abaqus.inp  LS-DYNA / Abaqus-CalculiX cards (calib/io/cards.hpp), from
//                    tyre_cards(): the same cards as `calib export --params params.json`
#pragma once

#include "calib/fit/calibrate.hpp"
#include "calib/fit/plot.hpp"
#include "calib/io/cards.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace calib::fit {

// Returns the files written.
std::vector<std::filesystem::path> write_outputs(const FitResult& r, const FitDefinition& def,
                                                 const std::filesystem::path& dir);

std::string report_markdown(const FitResult& r, const FitDefinition& def);
// report_markdown's content as a self-contained HTML page with `figures` (write_plot_files) inline.
std::string report_html(const FitResult& r, const FitDefinition& def,
                        const std::vector<WrittenPlot>& figures);
nlohmann::json params_json(const FitResult& r);

// The cord bookkeeping a material's cards are written for (docs/theory.md 3.2, 3.5).
//
// Rubber and cords overlap in the model, so both get the reduced density rho0 / (1 + r),
// r = V_cords / V_rubber ([KM07] section 3), and each cable carries rho * VOL, VOL = CA * L0.
// Both r and L0 belong to the mesh the cards go into, which calib does not know; the cards are
// written for the mesh on which the cord constants (CA, E, angle, layers) are defined: the
// tension_x specimen (Setup::paper(Test::tension_x): 4 layers at 18.43 deg, [KM07] section 4,
// whose "volume fraction of the cords' component ... 0.567 ... determines a reduced material
// density"). With CA = 3 mm^2 that gives r = 0.56796 and a mean cable length L0 = 7.1712 mm
// (396 cables; `calib export --A1 0.5 --A2 4.2 --json` prints both); r scales with CA. Not the
// prism's r = 0.354 ([KM07] section 5: 0.737 rho0): that is a property of the equivalent prism (5
// layers over 18 mm), and a fit that took the r of whichever specimen ran last would change its
// cards with the order of its stages. On that mesh the cards' mass is rho (V_rubber + n CA L0) =
// rho0 V_rubber exactly; on another mesh RO = rho0 / (1 + r) and VOL = CA L0 of that mesh (`calib
// export --volume-fraction R --cord-length L0`).
struct CardCords {
  double volume_fraction = 0.0;  // r
  double element_length = 0.0;   // mean cable length L0, mm
  std::size_t cables = 0;
  std::string source;  // what the numbers are of, for the cards' comments
};
CardCords card_cords(const models::MaterialSet& m);

// The cards of `m` as `calib fit` writes them (tyre.k, tyre_abaqus.inp) and `calib export`
// does by default: densities rho0/(1 + r) and VOL from card_cords(m).
io::CardSet tyre_cards(const models::MaterialSet& m, const std::string& title);

}  // namespace calib::fit
