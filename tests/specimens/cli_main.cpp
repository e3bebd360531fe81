// A stand-alone driver for the two subcommands of this room (simulate, make-synthetic), so they
// are compiled and exercised here before the lead registers them in calib/cli/main.cpp.
#include "calib/cli/command.hpp"
#include "calib/io/error.hpp"

namespace calib::cli {
Action add_simulate(CLI::App& app);
Action add_make_synthetic(CLI::App& app);
}  // namespace calib::cli

int main(int argc, char** argv) {
  using namespace calib::cli;
  CLI::App app{"calib (specimens subcommands only)"};
  app.require_subcommand(1);
  CommonFlags flags;
  CLI::App* sim = app.add_subcommand("simulate", "run one virtual test");
  CLI::App* syn = app.add_subcommand("make-synthetic", "write experiments/tyre_synthetic");
  for (CLI::App* s : {sim, syn}) {
    s->add_flag("--json", flags.json);
    s->add_flag("--quiet,-q", flags.quiet);
  }
  Action a_sim = add_simulate(*sim), a_syn = add_make_synthetic(*syn);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kBadInput;
  }
  try {
    return sim->parsed() ? a_sim(flags) : a_syn(flags);
  } catch (const calib::io::InputError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  }
}
