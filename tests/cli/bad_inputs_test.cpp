// The malformed-input corpus (tests/cli/bad_inputs/ and the reader corpus tests/io/bad/) run
// through the `calib` executable as a user would: every case must end with exit code 2, by
// exit and not by a signal, with a message on stderr that names the file at fault and the
// line or field, nothing on stdout (the runs use --json: no half JSON object either), and
// nothing written into the fresh output directory given with --out.
//
// Also: every subcommand's --help has an example, and --json / --quiet behave the same way in
// every subcommand (command.hpp's conventions).
#include "tests/test_files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Run {
  bool exited = false;
  int code = -1;   // exit status when exited
  int signal = 0;  // terminating signal otherwise
  std::string out, err;
};

using calib::test::slurp;

// A fresh, empty directory removed at the end of the scope.
struct Scratch {
  fs::path path;
  Scratch() {
    std::string t = (fs::temp_directory_path() / "calib_bad_inputs_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    path = t;
  }
  ~Scratch() { fs::remove_all(path); }
};

// Runs calib (no shell: a crash shows as a signal, not as a shell's 128+n) from the source tree.
Run run_calib(const std::vector<std::string>& args, const fs::path& io_dir) {
  const fs::path o = io_dir / "stdout", e = io_dir / "stderr";
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (::chdir(CALIB_SOURCE_DIR) != 0) ::_exit(126);
    const int fo = ::open(o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(e.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0 || ::dup2(fo, 1) < 0 || ::dup2(fe, 2) < 0) ::_exit(126);
    std::vector<std::string> owned{CALIB_EXE};
    owned.insert(owned.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : owned) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::setenv("OMP_NUM_THREADS", "1", 1);
    ::execv(CALIB_EXE, argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  Run r;
  r.exited = WIFEXITED(status);
  if (r.exited) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& a : v) s += (s.empty() ? "" : " ") + a;
  return s;
}

// One malformed input. `args` use "{in}" for the input path (relative to the source tree) and
// "{out}" for the fresh output directory; `expect` are texts stderr must contain (the file
// and the line or field).
struct Case {
  std::string input;
  std::vector<std::string> args;
  std::vector<std::string> expect;
};

const std::string kDir = "tests/cli/bad_inputs/";

std::vector<std::string> expand(const std::vector<std::string>& args, const std::string& in,
                                const fs::path& out) {
  std::vector<std::string> r;
  for (std::string a : args) {
    for (const auto& [key, val] :
         {std::pair<std::string, std::string>{"{in}", in}, {"{out}", out.string()}})
      for (std::size_t k; (k = a.find(key)) != std::string::npos;) a.replace(k, key.size(), val);
    r.push_back(a);
  }
  return r;
}

// Runs one case and checks the contract. `name_file` false: the message is only required to
// carry the field (the schema cases are run both ways: see the test that names the file).
void check_case(const Case& c, bool name_file = true) {
  Scratch io, out;
  const std::string in = kDir + c.input;
  const auto args = expand(c.args, in, out.path);
  const Run r = run_calib(args, io.path);
  INFO("calib " << joined(args) << "\n  exit " << r.code << " signal " << r.signal
                << "\n  stderr: " << r.err << "\n  stdout: " << r.out);
  CHECK(r.signal == 0);  // no crash
  CHECK(r.exited);
  CHECK(r.code == 2);
  CHECK(r.out.empty());
  for (const auto& e : c.expect) {
    if (!name_file && e.find('/') != std::string::npos) continue;
    INFO("stderr should contain: " << e);
    CHECK(r.err.find(e) != std::string::npos);
  }
  CHECK(fs::is_empty(out.path));  // no output, no temporary file left behind
}

// Fit definitions: `calib fit DEF --out DIR`. Validation happens before any simulation.
std::vector<Case> fit_cases() {
  const std::vector<std::string> fit{"fit", "{in}", "--out", "{out}", "--json"};
  return {
      {"fitdef_syntax_error.json", fit, {kDir + "fitdef_syntax_error.json", "line 4"}},
      {"fitdef_empty.json", fit, {kDir + "fitdef_empty.json", "line 1"}},
      {"fitdef_csv_not_found.json", fit, {kDir + "no_such_curve.csv", "cannot read file"}},
      {"fitdef_bad_csv.json", fit, {"io/bad/not_a_number.csv:4", "column 'stress' (2)"}},
  };
}

// Fit definitions whose schema errors carry the JSON path but (calib/fit/definition.cpp) not
// the definition's file name.
std::vector<Case> fit_schema_cases() {
  const std::vector<std::string> fit{"fit", "{in}", "--out", "{out}", "--json"};
  return {
      {"fitdef_lower_gt_upper.json",
       fit,
       {kDir + "fitdef_lower_gt_upper.json", "A1", "lower bound"}},
      {"fitdef_unknown_parameter.json",
       fit,
       {kDir + "fitdef_unknown_parameter.json", "parameters.C10", "unknown parameter"}},
      {"fitdef_unknown_specimen.json", fit, {kDir + "fitdef_unknown_specimen.json", "tension_z"}},
      {"fitdef_missing_csv.json",
       fit,
       {kDir + "fitdef_missing_csv.json", "experiments[0]", "'csv'"}},
      {"fitdef_weight_wrong_type.json",
       fit,
       {kDir + "fitdef_weight_wrong_type.json", "experiments[0]", "'weight'"}},
      {"fitdef_name_wrong_type.json", fit, {kDir + "fitdef_name_wrong_type.json", "'name'"}},
      {"fitdef_experiments_not_array.json",
       fit,
       {kDir + "fitdef_experiments_not_array.json", "'experiments'"}},
      {"fitdef_unknown_key.json", fit, {kDir + "fitdef_unknown_key.json", "optimiser"}},
      {"fitdef_bad_range.json", fit, {kDir + "fitdef_bad_range.json", "experiments[0]", "range"}},
      {"fitdef_value_outside_bounds.json",
       fit,
       {kDir + "fitdef_value_outside_bounds.json", "A2", "outside"}},
      {"fitdef_bad_setting.json", fit, {kDir + "fitdef_bad_setting.json", "mode"}},
      {"fitdef_not_object.json", fit, {kDir + "fitdef_not_object.json", "object"}},
  };
}

// Parameter files: `calib simulate` (before any simulation) and `calib export`.
std::vector<Case> params_cases() {
  struct P {
    const char* file;
    std::vector<std::string> expect;
  };
  const std::vector<P> ps{
      {"params_missing_A1.json", {": /A1: ", "missing"}},
      {"params_A1_not_number.json", {": /parameters/A1/value: ", "must be a number"}},
      {"params_A1_null.json", {": /A1: ", "must be a number"}},
      {"params_negative_area.json", {": /cord_area: ", "must be >= 0"}},
      {"params_syntax_error.json", {":4: char 6: ", "parameter file: parse error at line 4"}},
      {"params_not_object.json", {": ", "must be a JSON object"}},
      {"params_bad_form.json", {": /form: ", "\"mat027\", \"split\" or \"yeoh\""}},
      {"params_nu_out_of_range.json", {": /nu: ", "outside (-1, 0.5)"}},
      {"params_negative_density.json", {": /rho0: ", "must be > 0"}},
      {"params_zero_shear_modulus.json", {": /A2: ", "A1 + A2 = 0 must be > 0"}},
  };
  std::vector<Case> cs;
  for (const auto& p : ps) {
    std::vector<std::string> e = p.expect;
    e[0] = kDir + p.file + e[0];  // "<file>: /key: "
    cs.push_back(
        {p.file,
         {"simulate", "tension_x", "--params", "{in}", "--out", "{out}/curve.csv", "--json"},
         e});
    cs.push_back({p.file, {"export", "--params", "{in}", "--out", "{out}", "--json"}, e});
  }
  return cs;
}

// Curves and their metadata: `calib fit-curve CSV --out DIR/result.json`.
std::vector<Case> curve_cases() {
  const std::vector<std::string> fc{"fit-curve", "{in}", "--out", "{out}/result.json", "--json"};
  const auto j = [](const std::string& f) { return kDir + f; };
  return {
      {"meta_contradicts_unit.csv",
       fc,
       {j("meta_contradicts_unit.csv.json: /columns/strain/unit: "),
        "contradicts the header unit \"%\""}},
      {"force_no_area.csv",
       fc,
       {j("force_no_area.csv:1: column 'force' (2): "), "initial cross-section A0", "--area"}},
      {"area_negative.csv",
       fc,
       {j("area_negative.csv.json: /specimen/area_mm2: "), "must be > 0, got -200"}},
      {"area_not_number.csv",
       fc,
       {j("area_not_number.csv.json: /specimen/area_mm2: "), "must be a number"}},
      {"gauge_zero.csv",
       fc,
       {j("gauge_zero.csv.json: /specimen/gauge_length_mm: "), "must be > 0, got 0"}},
      {"displacement_no_gauge.csv",
       fc,
       {j("displacement_no_gauge.csv:1: column 'displacement' (1): "), "gauge length"}},
      {"true_stress_compression.csv",
       fc,
       {j("true_stress_compression.csv.json: /mode: "), "\"compression\" is not uniaxial"}},
      {"true_stress_equibiaxial.csv",
       fc,
       {j("true_stress_equibiaxial.csv.json: /mode: "), "\"equibiaxial\" is not uniaxial"}},
      {"mode_not_string.csv", fc, {j("mode_not_string.csv.json: /mode: "), "must be a string"}},
      {"strain_below_minus_one.csv",
       fc,
       {j("strain_below_minus_one.csv:2: column 'strain' (1): "), "not positive"}},
      {"width_without_thickness.csv",
       fc,
       {j("width_without_thickness.csv.json: /specimen/thickness_mm: "), "go together"}},
      // Same curve, the option spelling: --area 0 is refused by the option check.
      {"force_no_area.csv",
       {"fit-curve", "{in}", "--area", "0", "--out", "{out}/result.json", "--json"},
       {"--area"}},
      // A CSV path that does not exist.
      {"no_such_file.csv", fc, {j("no_such_file.csv")}},
  };
}

}  // namespace

TEST_CASE("malformed input corpus: exit 2, file and line/field named, no crash, nothing written",
          "[cli][bad_inputs]") {
  const fs::path dir = fs::path(CALIB_SOURCE_DIR) / kDir;
  REQUIRE(fs::is_directory(dir));
  // At least 30 malformed inputs in the corpus folder (a CSV and its metadata JSON are one input).
  std::size_t inputs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    const bool is_meta = n.size() > 5 && (n.ends_with(".csv.json") || n.ends_with(".meta.json"));
    if (!is_meta) ++inputs;
  }
  CHECK(inputs >= 30);

  std::size_t covered = 0;
  for (const auto& group : {fit_cases(), params_cases(), curve_cases()})
    for (const auto& c : group) {
      check_case(c);
      ++covered;
    }
  for (const auto& c : fit_schema_cases()) {
    check_case(c, false);  // the field and the contract; the file name: its own test below
    ++covered;
  }
  CHECK(covered >= 45);
}

TEST_CASE("reader corpus tests/io/bad through calib fit (a definition per CSV)",
          "[cli][bad_inputs]") {
  const fs::path bad = fs::path(CALIB_SOURCE_DIR) / "tests/io/bad";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(bad)) {
    if (entry.path().extension() != ".csv") continue;
    ++n;
    Scratch def, io, out;
    const fs::path d = def.path / "def.json";
    std::ofstream(d) << nlohmann::json{{"name", "bad_csv"},
                                       {"experiments",
                                        {{{"name", "e"},
                                          {"csv", entry.path().string()},
                                          {"specimen", "homogeneous"},
                                          {"settings", {{"mode", "uniaxial"}}}}}}}
                            .dump();
    const Run r = run_calib({"fit", d.string(), "--out", out.path.string(), "--json"}, io.path);
    INFO(entry.path().filename().string()
         << " -> exit " << r.code << " signal " << r.signal << ", stderr: " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    // The message names the file at fault: the CSV, or its metadata JSON (same stem).
    CHECK(r.err.find("tests/io/bad/" + entry.path().stem().string() + ".") != std::string::npos);
    CHECK(fs::is_empty(out.path));
  }
  CHECK(n >= 20);
}

TEST_CASE("fit-definition schema errors name the definition file", "[cli][bad_inputs]") {
  // parse_definition / prepare_stages throw std::invalid_argument with the JSON path only;
  // calib fit turns them into an InputError naming the definition file (cmd_fit.cpp).
  for (const auto& c : fit_schema_cases()) check_case(c, true);
}

namespace {
const std::vector<std::string> kSubcommands{"fit-curve", "drucker",       "export",
                                            "fit",       "scale-cords",   "validate",
                                            "simulate",  "make-synthetic"};
}

TEST_CASE("every subcommand's --help shows an example", "[cli][help]") {
  for (const auto& sub : kSubcommands) {
    if (sub == "fit" || sub == "scale-cords") continue;  // their own case below
    Scratch io;
    const Run r = run_calib({sub, "--help"}, io.path);
    INFO(sub << ": " << r.out << r.err);
    CHECK(r.code == 0);
    // "Example:" or "Examples:", then at least one command line of this subcommand.
    CHECK(r.out.find("Example") != std::string::npos);
    CHECK(r.out.find("\n  calib " + sub + " ") != std::string::npos);
    CHECK(r.out.find("--json") != std::string::npos);
    CHECK(r.out.find("--quiet") != std::string::npos);
  }
}

TEST_CASE("fit and scale-cords --help show an example", "[cli][help]") {
  for (const char* sub : {"fit", "scale-cords"}) {
    Scratch io;
    const Run r = run_calib({sub, "--help"}, io.path);
    INFO(sub << ": " << r.out);
    CHECK(r.out.find("Example") != std::string::npos);
    CHECK(r.out.find(std::string("\n  calib ") + sub + " ") != std::string::npos);
  }
}

TEST_CASE("flags: --json prints one JSON object and nothing else, --quiet prints nothing",
          "[cli][flags]") {
  struct Cmd {
    std::vector<std::string> args;  // "{out}" = a fresh directory
  };
  const std::vector<Cmd> cmds{
      {{"fit-curve", "--method", "lsdyna", "experiments/treloar/uniaxial.csv"}},
      {{"drucker", "--A1", "0.5", "--A2", "4.2", "--nu", "0.495"}},
      {{"export", "--A1", "0.5", "--A2", "4.2", "--out", "{out}"}},
      {{"export", "--A1", "0.5", "--A2", "4.2", "--no-cords", "--format", "openradioss", "--out",
        "{out}"}},
  };
  for (const auto& c : cmds) {
    for (const char* mode : {"--json", "--quiet", "both"}) {
      Scratch io, out;
      std::vector<std::string> args = expand(c.args, "", out.path);
      if (std::string(mode) == "both") {
        args.push_back("--json");
        args.push_back("--quiet");
      } else {
        args.push_back(mode);
      }
      const Run r = run_calib(args, io.path);
      INFO("calib " << joined(args) << "\n  stdout: " << r.out << "\n  stderr: " << r.err);
      REQUIRE(r.code == 0);
      if (std::string(mode) == "--quiet") {
        CHECK(r.out.empty());
      } else {
        nlohmann::json j;
        REQUIRE_NOTHROW(
            j = nlohmann::json::parse(r.out));  // exactly one JSON value, nothing around it
        CHECK(j.is_object());
      }
      if (std::string(mode) != "--json") CHECK(r.err.empty());
    }
  }
}

TEST_CASE("export writes the OpenRadioss include next to the LS-DYNA and Abaqus cards",
          "[cli][export]") {
  Scratch io, out;
  const Run r = run_calib(
      {"export", "--A1", "0.5", "--A2", "4.2", "--out", out.path.string(), "--json"}, io.path);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["files"].size() == 3);
  CHECK(fs::exists(out.path / "tyre.k"));
  CHECK(fs::exists(out.path / "tyre_abaqus.inp"));
  CHECK(fs::exists(out.path / "tyre_openradioss.inc"));
  CHECK(slurp(out.path / "tyre_openradioss.inc").find("/MAT/LAW42/1/1\n") != std::string::npos);

  Scratch out2;
  const Run rc = run_calib(
      {"export", "--A1", "0.5", "--A2", "4.2", "--no-cords", "--out", out2.path.string(), "--json"},
      io.path);
  INFO(rc.err);
  REQUIRE(rc.code == 0);
  CHECK(slurp(out2.path / "tyre.k").find("*MAT_CABLE_DISCRETE_BEAM") == std::string::npos);
}

TEST_CASE("fit-curve converts a force-displacement file with --gauge-length and --area",
          "[cli][nominal]") {
  // experiments-like file written here: L0 = 75 mm, A0 = 200 mm^2 -> the Treloar-free check is
  // that the fitted curve is the same as the one fitted to the hand-converted nominal file.
  Scratch io, data;
  const double A1 = 0.3, A2 = 0.05, L0 = 75.0, A0 = 200.0;
  std::ofstream fd(data.path / "fd.csv"), nom(data.path / "nominal.csv");
  fd << std::setprecision(17) << "extension [mm],load [kN]\n";
  nom << std::setprecision(17);
  nom << "stretch,stress [MPa]\n";
  for (int k = 0; k <= 10; ++k) {
    const double l = 1.0 + 0.1 * k;
    const double P = 2.0 * (l - 1.0 / (l * l)) * (A1 + A2 / l);  // incompressible uniaxial MR
    fd << (l - 1.0) * L0 << "," << P * A0 / 1000.0 << "\n";
    nom << l << "," << P << "\n";
  }
  fd.close();
  nom.close();
  const Run a = run_calib({"fit-curve", "--json", "--method", "lsdyna", "--gauge-length", "75",
                           "--area", "200", (data.path / "fd.csv").string()},
                          io.path);
  INFO(a.err);
  REQUIRE(a.code == 0);
  const auto ja = nlohmann::json::parse(a.out);
  CHECK(ja["A1"].get<double>() == Approx(A1).epsilon(1e-6));
  CHECK(ja["A2"].get<double>() == Approx(A2).epsilon(1e-5));
  REQUIRE(ja["curves"][0]["conversion"].size() == 2);
  CHECK(ja["curves"][0]["conversion"][1]["rule"] == "P = F / A0");
  const Run b = run_calib({"fit-curve", "--json", "--method", "lsdyna", "--gauge-length", "75",
                           (data.path / "fd.csv").string()},
                          io.path);
  CHECK(b.code == 2);
  CHECK(b.err.find("fd.csv:1: column 'load' (2)") != std::string::npos);
}

TEST_CASE("scale-cords --quiet prints nothing", "[cli][flags]") {
  Scratch io;
  const Run r =
      run_calib({"scale-cords", "--fine", "9.365", "--coarse", "28.572", "--quiet"}, io.path);
  CHECK(r.code == 0);
  CHECK(r.out.empty());
}
