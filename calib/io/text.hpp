// The text primitives of calib/io's readers: one idea of white space, upper-casing, and strict
// number parsing (the whole token or nothing), so that the CSV, card and report readers agree.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace calib::io {

// `s` without leading and trailing white space: ' ', '\t', '\n', '\v', '\f', '\r' (the C
// locale's isspace, whatever the process locale).
std::string_view trim(std::string_view s);
// ASCII upper case.
std::string upper(std::string_view s);
// The finite double that is all of `s` (an optional leading '+'); nullopt otherwise.
std::optional<double> to_double(std::string_view s);
// The integer that is all of `s` (an optional leading '+'); nullopt otherwise.
std::optional<long long> to_integer(std::string_view s);

}  // namespace calib::io
