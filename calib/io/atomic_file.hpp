// Writing an output file so that readers never see a half-written one: the content goes to a
// temporary file in the same directory (same filesystem, so rename(2) is atomic), is flushed
// and fsync'ed, and is renamed over the target only when everything succeeded. If the writer
// callback throws, or any write fails, the temporary is removed and the target is untouched
// (an existing target keeps its old content). Parent directories are created as needed.
//
// Example
//   calib::io::write_file_atomically("fits/out/table1/tyre.k",
//                                     [&](std::ostream& os) { os <<
//                                     calib::io::lsdyna_keyword(cards); });
//
// Failures of the filesystem raise std::filesystem::filesystem_error naming the path (not
// InputError: these are not the user's input). POSIX only (mkstemp, fsync, rename).
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace calib::io {

// Calls `write(os)` into a buffer, then atomically replaces `target` with the result. New files
// get mode 0644 (minus nothing: cards and reports are meant to be shared); an existing target
// keeps its permission bits.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write);

// Convenience for content already in memory.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

}  // namespace calib::io
