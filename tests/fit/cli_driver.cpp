// Stand-in `calib` with only `fit` and `scale-cords`, so the two subcommands are exercised before
// they are registered in calib/cli/main.cpp (the lead does that).
#include "calib/cli/command.hpp"
#include "calib/io/error.hpp"
namespace calib::cli { Action add_fit(CLI::App&); Action add_scale_cords(CLI::App&); }
int main(int argc, char** argv) {
  using namespace calib::cli;
  CLI::App app{"calib (fit test driver)"};
  app.require_subcommand(1);
  CommonFlags flags;
  std::vector<std::pair<CLI::App*, Action>> e;
  for (auto [n, f] : {std::pair{"fit", &add_fit}, std::pair{"scale-cords", &add_scale_cords}}) {
    auto* s = app.add_subcommand(n, n);
    s->add_flag("--json", flags.json); s->add_flag("--quiet,-q", flags.quiet);
    e.push_back({s, f(*s)});
  }
  CLI11_PARSE(app, argc, argv);
  for (auto& [s, a] : e) if (s->parsed()) {
    try { return a(flags); } catch (const std::exception& x) { std::cerr << "error: " << x.what() << "\n"; return 2; }
  }
  return 2;
}
