// How a subcommand plugs into the `calib` executable.
//
// Each subcommand registers its options on a CLI11 sub-app and returns the action to run once
// parsing succeeded. Conventions every subcommand keeps (docs/design.md, "Core interfaces"):
//   --json   the result is printed as exactly one JSON object on stdout, nothing else there;
//   --quiet  no human-readable progress on stderr;
//   exit codes: 0 ok, 1 did not converge / simulation failed, 2 bad input
//   (io::InputError and std::invalid_argument are bad input; main() maps them).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace calib::cli {

enum ExitCode : int { kOk = 0, kNotConverged = 1, kBadInput = 2 };

struct CommonFlags {
  bool json = false;
  bool quiet = false;
};

using Action = std::function<int(const CommonFlags&)>;

// Prints the one JSON object of a --json run.
inline void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

// --format of the writing subcommands (export, export-deck), one syntax for all: a comma list
// ("--format lsdyna,abaqus") or the option repeated, each entry one of `allowed` (otherwise
// CLI11 stops with a message naming --format and the entry: exit 2), one value per occurrence
// so that a positional argument after it is not taken for a format. Duplicates are dropped,
// first occurrence kept. Returns the option (its count() tells a given --format from the default).
inline CLI::Option* add_format_option(CLI::App& app, std::vector<std::string>& formats,
                                      std::vector<std::string> allowed,
                                      const std::string& description) {
  return app
      .add_option_function<std::vector<std::string>>(
          "--format",
          [&formats](const std::vector<std::string>& given) {
            formats.clear();
            for (const auto& f : given)
              if (std::find(formats.begin(), formats.end(), f) == formats.end())
                formats.push_back(f);
          },
          description + " (comma list or repeated)")
      ->delimiter(',')
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::IsMember(std::move(allowed)));
}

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
