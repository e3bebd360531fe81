// The contract every calib input reader is fuzzed against: an input either parses, or the
// reader throws one of the exceptions that calib/cli/main.cpp maps to exit code 2 (bad input):
// io::InputError or std::invalid_argument (and their subclasses). Anything else is a finding:
// any other exception type (main would report it as an internal failure, exit 1, e.g. a
// std::out_of_range from a bad index or a nlohmann::json exception that escaped conversion),
// a crash, a hang, or a sanitizer report. A finding aborts, so libFuzzer saves the input.
#pragma once

#include <cxxabi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "calib/io/error.hpp"

namespace calib::fuzz {

// "nlohmann::json_abi_v3_11_2::detail::out_of_range" rather than a mangled name, so that the
// finding says which exception leaked.
inline std::string type_name(const std::type_info& t) {
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> d(
      abi::__cxa_demangle(t.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && d ? std::string(d.get()) : std::string(t.name());
}

[[noreturn]] inline void finding(const char* step, const std::string& what) {
  std::fprintf(stderr, "calib fuzz finding in %s: %s\n", step, what.c_str());
  std::abort();
}

// Runs `f` (one reader call on the fuzz input); returns true if it parsed, false if it
// rejected the input the documented way; aborts on anything else.
template <class F> bool expect_input_contract(const char* step, F&& f) {
  try {
    f();
    return true;
  } catch (const io::InputError&) {
    return false;  // main.cpp: exit 2
  } catch (const std::invalid_argument&) {
    return false;  // main.cpp: exit 2
  } catch (const std::exception& e) {
    finding(step, "undocumented exception " + type_name(typeid(e)) + ": " + e.what());
  } catch (...) {
    finding(step, "non-std exception");
  }
}

}  // namespace calib::fuzz
