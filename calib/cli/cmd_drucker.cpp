// calib drucker: Drucker stability of two-term Mooney-Rivlin constants (docs/theory.md 2).
#include "calib/cli/command.hpp"
#include "calib/cli/drucker_output.hpp"
#include "models/mooney_rivlin.hpp"

#include <fmt/core.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace calib::cli {
namespace {

std::string check_key(const models::DruckerCheck& c) {
  return std::string(models::to_string(c.mode)) + (c.tension ? "_tension" : "_compression");
}

nlohmann::json strain_or_null(const std::optional<double>& s) {
  return s ? nlohmann::json(*s) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json drucker_to_json(const models::DruckerReport& r) {
  nlohmann::json j;
  j["stable"] = r.stable;
  for (const auto& c : r.checks) j[check_key(c)] = strain_or_null(c.first_unstable_strain);
  j["paper_criterion"] = {
      {"uniaxial_tension", strain_or_null(r.paper_criterion_first_unstable_strain_tension)},
      {"uniaxial_compression",
       strain_or_null(r.paper_criterion_first_unstable_strain_compression)}};
  j["strain_window"] = {-0.9, 9.0};
  return j;
}

void print_drucker_text(const models::DruckerReport& r) {
  fmt::print("  Drucker stability, nominal strain -0.9 .. 9 (Abaqus's six checks): {}\n",
             r.stable ? "STABLE in every mode" : "UNSTABLE");
  for (const auto& c : r.checks)
    fmt::print("    {:<26} {}\n", check_key(c),
               c.first_unstable_strain
                   ? fmt::format("unstable from nominal strain {:.4f}", *c.first_unstable_strain)
                   : std::string("stable"));
  auto paper = [](const std::optional<double>& s) {
    return s ? fmt::format("fails from strain {:.4f}", *s) : std::string("holds");
  };
  fmt::print("    [KM07] dP/dlambda > 0 (uniaxial): tension {}, compression {}\n",
             paper(r.paper_criterion_first_unstable_strain_tension),
             paper(r.paper_criterion_first_unstable_strain_compression));
}

namespace {
struct DruckerArgs {
  double a1 = 0.0, a2 = 0.0;
  std::optional<double> nu;
};
}  // namespace

Action add_drucker(CLI::App& app) {
  auto a = std::make_shared<DruckerArgs>();
  app.add_option("--A1", a->a1, "Mooney-Rivlin A1 = C10 (MPa)")->required();
  app.add_option("--A2", a->a2, "Mooney-Rivlin A2 = C01 (MPa)")->required();
  app.add_option("--nu", a->nu,
                 "Poisson ratio: adds the volumetric check (D1 > 0, Abaqus) to the verdict");
  app.footer(
      "Example:\n  calib drucker --A1 -0.3 --A2 6.9\n  calib drucker --A1 0.5 --A2 4.2 --nu 0.495 "
      "--json");
  return [a](const CommonFlags& flags) {
    if (a->nu && !(*a->nu > -1.0 && *a->nu < 0.5))
      throw std::invalid_argument("--nu must lie in (-1, 0.5)");
    const models::DruckerReport r = models::drucker_mooney_rivlin(a->a1, a->a2);
    nlohmann::json j = drucker_to_json(r);
    j["A1"] = a->a1;
    j["A2"] = a->a2;
    if (a->nu) {
      // Abaqus's volumetric check for U = (J-1)^2/D1 needs only D1 > 0 (docs/theory.md 2.1);
      // D1 = 3(1-2nu)/(mu0(1+nu)) is positive iff mu0 > 0 for nu < 1/2.
      const auto split = models::MooneyRivlinSplit<double>::from_nu(a->a1, a->a2, *a->nu);
      j["nu"] = *a->nu;
      j["D1"] = split.D1;
      j["volumetric_stable"] = split.D1 > 0.0;
      j["stable"] = r.stable && split.D1 > 0.0;
    }
    if (flags.json) {
      print_json(j);
    } else if (!flags.quiet) {
      fmt::print("drucker: A1 = {:.6g} MPa, A2 = {:.6g} MPa\n", a->a1, a->a2);
      print_drucker_text(r);
      if (a->nu)
        fmt::print("    volumetric (D1 = {:.6g} /MPa > 0): {}\n", j["D1"].get<double>(),
                   j["volumetric_stable"].get<bool>() ? "stable" : "UNSTABLE");
    }
    return kOk;
  };
}

}  // namespace calib::cli
