// Files for tests: a scratch directory removed with its contents at scope exit, and a file's
// whole content. Header-only; every test executable may include it.
#pragma once

#include <stdlib.h>  // mkdtemp (POSIX)

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace calib::test {

// A fresh directory under the system's temporary directory, named <stem>_XXXXXX.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(std::string_view stem = "calib_test") {
    std::string t =
        (std::filesystem::temp_directory_path() / (std::string(stem) + "_XXXXXX")).string();
    path = ::mkdtemp(t.data());
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// The bytes of file p ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace calib::test
