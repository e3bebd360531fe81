// How a subcommand plugs into the `calib` executable.
//
// Each subcommand registers its options on a CLI11 sub-app and returns the action to run once
// parsing succeeded. Conventions every subcommand keeps (DESIGN.md, issue 6/7):
//   --json   the result is printed as exactly one JSON object on stdout, nothing else there;
//   --quiet  no human-readable progress on stderr;
//   exit codes: 0 ok, 1 did not converge / simulation failed, 2 bad input
//   (io::InputError and std::invalid_argument are bad input; main() maps them).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <iostream>
#include <string>

namespace calib::cli {

enum ExitCode : int { kOk = 0, kNotConverged = 1, kBadInput = 2 };

struct CommonFlags {
  bool json = false;
  bool quiet = false;
};

using Action = std::function<int(const CommonFlags&)>;

// Prints the one JSON object of a --json run.
inline void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

Action add_fit_curve(CLI::App& app);
Action add_drucker(CLI::App& app);
Action add_export(CLI::App& app);
Action add_export_deck(CLI::App& app);
Action add_simulate(CLI::App& app);
Action add_make_synthetic(CLI::App& app);
Action add_fit(CLI::App& app);
Action add_scale_cords(CLI::App& app);
Action add_validate(CLI::App& app);

}  // namespace calib::cli
