// See atomic_file.hpp. The content is produced in memory first so that a throwing writer never
// touches the disk at all; outputs here (cards, reports, params) are kilobytes to megabytes.
#include "calib/io/atomic_file.hpp"

#include <cerrno>
#include <fcntl.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

namespace calib::io {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what, const fs::path& p) {
  throw fs::filesystem_error(what, p, std::error_code(errno, std::generic_category()));
}

// Owns the temporary: closes the descriptor and unlinks the file unless released.
class TempFile {
 public:
  explicit TempFile(const fs::path& target) {
    // Hidden name in the same directory; built with append() (GCC 12 -Wrestrict false positive
    // on "lit" + string, PR105329).
    std::string name(".");
    name.append(target.filename().string()).append(".tmp.XXXXXX");
    std::string tmpl = (target.parent_path() / name).string();
    fd_ = ::mkstemp(tmpl.data());
    if (fd_ < 0) fail("cannot create temporary file next to", target);
    path_ = tmpl;
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  const fs::path& path() const { return path_; }
  void close() {
    if (::close(fd_) != 0) {
      fd_ = -1;
      fail("cannot close", path_);
    }
    fd_ = -1;
  }
  void release() { released_ = true; }

 private:
  int fd_ = -1;
  fs::path path_;
  bool released_ = false;
};

void write_all(int fd, std::string_view data, const fs::path& p) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", p);
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

void write_file_atomically(const fs::path& target, std::string_view content) {
  if (target.filename().empty())
    throw fs::filesystem_error("not a file name", target,
                               std::make_error_code(std::errc::invalid_argument));
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  fs::create_directories(parent);
  const fs::path full = parent / target.filename();

  TempFile tmp(full);
  write_all(tmp.fd(), content, tmp.path());
  // Keep the permissions of a file we replace; new files 0644 (mkstemp makes 0600).
  struct stat st {};
  const mode_t mode = ::stat(full.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
  if (::fchmod(tmp.fd(), mode) != 0) fail("cannot set permissions of", tmp.path());
  // fsync before rename: otherwise a crash can leave the new name pointing at empty data.
  if (::fsync(tmp.fd()) != 0) fail("cannot sync", tmp.path());
  tmp.close();
  if (::rename(tmp.path().c_str(), full.c_str()) != 0) fail("cannot rename temporary onto", full);
  tmp.release();
  // Make the rename itself durable; failure here does not undo a completed replacement.
  if (const int dfd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomically(const fs::path& target,
                           const std::function<void(std::ostream&)>& write) {
  std::ostringstream buf;
  write(buf);  // may throw: nothing has touched the disk yet
  if (!buf)
    throw std::runtime_error(
        "write_file_atomically: the writer left the stream in a failed state for " +
        target.string());
  write_file_atomically(target, std::string_view(buf.str()));
}

}  // namespace calib::io
