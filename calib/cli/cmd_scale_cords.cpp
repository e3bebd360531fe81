// calib scale-cords --fine F --coarse C [--area A] [--E E]: [KM07] section 8, Eq. 6 cord scaling
// for a coarser mesh (calib/fit/cord_scaling.hpp): beta, scaled area and diameter, E unchanged.
#include "calib/cli/command.hpp"
#include "calib/fit/cord_scaling.hpp"

#include <fmt/core.h>

#include <memory>

namespace calib::cli {

namespace {
struct ScaleArgs {
  double fine = 0.0, coarse = 0.0, area = 3.0, E = 250.0;
};
}  // namespace

Action add_scale_cords(CLI::App& app) {
  auto a = std::make_shared<ScaleArgs>();
  app.add_option("--fine", a->fine, "(dy/fz) of the fine (calibrated) mesh, mm^2 ([KM07]: 9.365)")
      ->required();
  app.add_option("--coarse", a->coarse, "(dy/fz) of the coarse mesh, mm^2 ([KM07]: 28.572)")
      ->required();
  app.add_option("--area", a->area, "cord area on the fine mesh, mm^2 (default 3, Table 1)");
  app.add_option("--E", a->E, "cord Young modulus, MPa (default 250, unchanged by the scaling)");
  app.footer(
      "Example:\n  calib scale-cords --fine 9.365 --coarse 28.572            # [KM07] section 8: "
      "beta ~3.05, d ~3.4 mm\n"
      "  calib scale-cords --fine 9.365 --coarse 28.572 --area 3 --json");
  return [a](const CommonFlags& flags) {
    const fit::CordScaling s = fit::scale_cords(a->fine, a->coarse, a->area, a->E);
    if (flags.json) {
      print_json({{"beta", s.beta},
                  {"area_fine", s.area_fine},
                  {"area_coarse", s.area_coarse},
                  {"diameter_fine", s.diameter_fine},
                  {"diameter_coarse", s.diameter_coarse},
                  {"E", s.E},
                  {"EA_fine", s.stiffness_fine},
                  {"EA_coarse", s.stiffness_coarse}});
    } else if (!flags.quiet) {
      std::cout << fmt::format(
          "beta = {:.4f}\ncord area {:.4g} -> {:.4g} mm^2\ncord diameter {:.4g} -> {:.4g} mm\nE = "
          "{:.4g} MPa (unchanged)\n",
          s.beta, s.area_fine, s.area_coarse, s.diameter_fine, s.diameter_coarse, s.E);
    }
    return kOk;
  };
}

}  // namespace calib::cli
