// Stand-alone driver for `calib validate` (calib/cli/cmd_validate.cpp) until the lead registers
// it in calib/cli/main.cpp (same flags and exit codes as main.cpp).
#include "calib/cli/command.hpp"
#include "calib/io/error.hpp"

#include <stdexcept>

namespace calib::cli {
Action add_validate(CLI::App& app);
}  // namespace calib::cli

int main(int argc, char** argv) {
  using namespace calib::cli;
  CLI::App app{"calib (validate subcommand only)"};
  app.require_subcommand(1);
  CommonFlags flags;
  CLI::App* val = app.add_subcommand("validate", "run a validation case of [KM07] and compare with the paper");
  val->add_flag("--json", flags.json);
  val->add_flag("--quiet,-q", flags.quiet);
  Action act = add_validate(*val);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kBadInput;
  }
  try {
    return act(flags);
  } catch (const calib::io::InputError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "failed: " << e.what() << "\n";
    return kNotConverged;
  }
}
