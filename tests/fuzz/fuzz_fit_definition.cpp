// libFuzzer target: the JSON readers of calib fit and of the material parameter files:
// calib/fit/definition.hpp load_definition (JSON syntax + parse_definition's schema checks),
// then calib/fit/calibrate.hpp prepare_stages with the built-in specimen registry (reads the
// experiments' CSVs, validates every specimen's settings; it never simulates), and
// calib/io/params.hpp read_material_params on the same text.
//
// Both readers take a file, so the input is written to a file in a private temporary folder
// and read through the same code path a user's file takes. The folder also holds two small
// curves, curve.csv (strain, stress) and force.csv (displacement, load), that a definition
// can name as "csv" so that prepare_stages gets past reading them.
//
// Checked: fuzz_contract.hpp (parse or throw InputError / std::invalid_argument).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "calib/fit/calibrate.hpp"
#include "calib/fit/definition.hpp"
#include "calib/fit/registry.hpp"
#include "calib/io/params.hpp"
#include "fuzz_contract.hpp"

namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& p, const char* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) calib::fuzz::finding("harness", "cannot write " + p.string());
}

// The temporary folder, made once per fuzzer process and removed at exit.
class Sandbox {
 public:
  Sandbox() {
    std::string tmpl = (fs::temp_directory_path() / "calib-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) calib::fuzz::finding("harness", "mkdtemp failed");
    dir_ = tmpl;
    const std::string curve = "strain,stress [MPa]\n0,0\n0.1,0.05\n0.2,0.11\n0.3,0.18\n";
    const std::string force = "displacement [mm],load [N]\n0,0\n1,2\n2,4.5\n3,7.5\n";
    write_file(dir_ / "curve.csv", curve.data(), curve.size());
    write_file(dir_ / "force.csv", force.data(), force.size());
  }
  ~Sandbox() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // libFuzzer's entry point takes no context, so the harness keeps its folder and registry in
  // function-local statics (built once, never mutated after; calib itself keeps none).
  static const Sandbox sandbox;
  static const calib::fit::SpecimenRegistry registry = calib::fit::default_registry();

  const fs::path file = sandbox.dir() / "fit.json";
  write_file(file, reinterpret_cast<const char*>(data), size);

  calib::fuzz::expect_input_contract("load_definition + prepare_stages", [&] {
    const calib::fit::FitDefinition def = calib::fit::load_definition(file);
    (void)calib::fit::prepare_stages(def, registry);
  });
  for (const bool require_rubber : {true, false})
    calib::fuzz::expect_input_contract("read_material_params", [&] {
      (void)calib::io::read_material_params(file.string(), require_rubber);
    });
  return 0;
}
