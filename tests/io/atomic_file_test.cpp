// Atomic writer: parent directories, replacement, nothing left behind when the writer throws.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

#include "calib/io/atomic_file.hpp"
#include "tests/test_files.hpp"

namespace fs = std::filesystem;

namespace {

using calib::test::ScratchDir;

using calib::test::slurp;

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("atomic write creates parents and the file", "[atomic]") {
  ScratchDir d;
  const fs::path target = d.path / "fits" / "out" / "table1" / "tyre.k";
  calib::io::write_file_atomically(target, [](std::ostream& os) { os << "*KEYWORD\n*END\n"; });
  CHECK(slurp(target) == "*KEYWORD\n*END\n");
  CHECK(entries(target.parent_path()) == 1);  // no temporary left
  struct stat st {};
  REQUIRE(::stat(target.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0644);
}

TEST_CASE("atomic write leaves no file when the writer throws", "[atomic]") {
  ScratchDir d;
  const fs::path target = d.path / "sub" / "params.json";
  CHECK_THROWS_AS(calib::io::write_file_atomically(target,
                                                   [](std::ostream& os) {
                                                     os << "{\"A1\": ";
                                                     throw std::runtime_error("fit diverged");
                                                   }),
                  std::runtime_error);
  CHECK_FALSE(fs::exists(target));
  // The content is produced before the disk is touched, so not even the directory appears.
  CHECK_FALSE(fs::exists(target.parent_path()));
  CHECK(entries(d.path) == 0);
}

TEST_CASE("atomic write keeps the old content when replacing fails, replaces when it succeeds",
          "[atomic]") {
  ScratchDir d;
  const fs::path target = d.path / "report.md";
  calib::io::write_file_atomically(target, std::string_view("old\n"));
  ::chmod(target.c_str(), 0600);
  CHECK_THROWS(calib::io::write_file_atomically(
      target, [](std::ostream&) { throw std::logic_error("boom"); }));
  CHECK(slurp(target) == "old\n");
  calib::io::write_file_atomically(target, std::string_view("new\n"));
  CHECK(slurp(target) == "new\n");
  struct stat st {};
  REQUIRE(::stat(target.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);  // permissions of the replaced file kept
  CHECK(entries(d.path) == 1);
}

TEST_CASE("atomic write into a path whose parent is a file fails cleanly", "[atomic]") {
  ScratchDir d;
  calib::io::write_file_atomically(d.path / "afile", std::string_view("x"));
  CHECK_THROWS_AS(
      calib::io::write_file_atomically(d.path / "afile" / "child.txt", std::string_view("y")),
      fs::filesystem_error);
  CHECK(slurp(d.path / "afile") == "x");
}
