// See calculix.hpp: the ccx runner and the job.dat reader. The runner uses fork/execve directly
// (no shell): paths need no quoting and the child only calls async-signal-safe functions
// between fork and exec.
#include "decks/calculix.hpp"

#include "calib/io/atomic_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <sstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace calib::specimens::calculix {
namespace {

namespace fs = std::filesystem;

std::string tail(const std::string& s, std::size_t lines) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  std::string out;
  for (std::size_t i = v.size() > lines ? v.size() - lines : 0; i < v.size(); ++i)
    out += v[i] + "\n";
  return out.empty() ? std::string("(empty log)\n") : out;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool executable(const fs::path& p) {
  return !p.empty() && ::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p);
}

fs::path resolve(const fs::path& exe) {
  if (exe.has_parent_path()) return executable(exe) ? exe : fs::path{};
  const char* path = std::getenv("PATH");
  std::string_view sv = path ? path : "/usr/local/bin:/usr/bin:/bin";
  while (!sv.empty()) {
    const auto colon = sv.find(':');
    const std::string_view dir = sv.substr(0, colon);
    if (!dir.empty()) {
      fs::path cand = fs::path(std::string(dir)) / exe;
      if (executable(cand)) return cand;
    }
    if (colon == std::string_view::npos) break;
    sv.remove_prefix(colon + 1);
  }
  return {};
}

// Owns a mkdtemp directory and removes it (recursively) unless kept.
class WorkDir {
 public:
  explicit WorkDir(const fs::path& keep) {
    if (!keep.empty()) {
      fs::create_directories(keep);
      path_ = keep;
      keep_ = true;
      return;
    }
    std::string tmpl = (fs::temp_directory_path() / "calib-ccx-XXXXXX").string();
    if (!::mkdtemp(tmpl.data()))
      throw RunError(std::string("calculix: mkdtemp failed: ") + std::strerror(errno));
    path_ = tmpl;
  }
  ~WorkDir() {
    if (!keep_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  bool keep_ = false;
};

double parse_double(std::string_view tok) {
  // ccx prints Fortran E format (e.g. 9.068603E+00); strtod via a terminated copy.
  std::string s(tok);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0')
    throw std::runtime_error("calculix dat: not a number: '" + s + "'");
  return v;
}

std::vector<std::string_view> split_ws(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t j = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > j) out.push_back(line.substr(j, i - j));
  }
  return out;
}
// Starts `exe -i job` in `dir` with stdout and stderr to `log` and OMP_NUM_THREADS = threads,
// in its own process group. Everything the child needs is prepared before fork().
pid_t start_ccx(const fs::path& exe, const fs::path& dir, const fs::path& log, int threads) {
  std::vector<std::string> env_store;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_store.emplace_back(*e);
  env_store.push_back("OMP_NUM_THREADS=" + std::to_string(std::max(1, threads)));
  std::vector<char*> envp;
  for (auto& s : env_store) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string exe_s = exe.string(), arg_i = "-i", arg_job = "job";
  char* argv[] = {exe_s.data(), arg_i.data(), arg_job.data(), nullptr};
  const std::string dir_s = dir.string(), log_s = log.string();

  const pid_t pid = ::fork();
  if (pid < 0) throw RunError(std::string("calculix: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: own process group (so a timeout kills ccx and anything it starts), cwd, log.
    // If the test process dies, ccx must not run on (Linux prctl, async-signal-safe syscall).
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::chdir(dir_s.c_str()) != 0) ::_exit(126);
    const int fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ::_exit(126);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::execve(exe_s.c_str(), argv, envp.data());
    ::_exit(127);
  }
  return pid;
}

struct Exit {
  int status = 0;
  bool timed_out = false;
};

// Waits for the child started at t0, killing its process group after timeout_seconds.
Exit wait_for(pid_t pid, std::chrono::steady_clock::time_point t0, double timeout_seconds) {
  Exit x;
  for (;;) {
    const pid_t r = ::waitpid(pid, &x.status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw RunError(std::string("calculix: waitpid failed: ") + std::strerror(errno));
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!x.timed_out && el > timeout_seconds) {
      ::kill(-pid, SIGKILL);  // the child's own process group only
      x.timed_out = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return x;
}

}  // namespace

DatResults parse_dat(std::string_view text) {
  DatResults out;
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos <= text.size();) {
    const auto nl = text.find('\n', pos);
    lines.push_back(
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  // Header lines look like " total force (fx,fy,fz) for set PULL and time  0.1000000E+00".
  auto header = [](std::string_view l, std::string_view kind, std::string& set, double& time) {
    const auto k = l.find(kind);
    if (k == std::string_view::npos) return false;
    const auto fs_ = l.find(" for set ", k);
    const auto at = l.find(" and time ", k);
    if (fs_ == std::string_view::npos || at == std::string_view::npos || at < fs_)
      throw std::runtime_error("calculix dat: malformed header: '" + std::string(l) + "'");
    const auto name = split_ws(l.substr(fs_ + 9, at - fs_ - 9));
    const auto t = split_ws(l.substr(at + 10));
    if (name.size() != 1 || t.size() != 1)
      throw std::runtime_error("calculix dat: malformed header: '" + std::string(l) + "'");
    set = std::string(name[0]);
    time = parse_double(t[0]);
    return true;
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string set;
    double time = 0.0;
    if (header(lines[i], "total force (fx,fy,fz)", set, time)) {
      std::size_t j = i + 1;
      while (j < lines.size() && split_ws(lines[j]).empty()) ++j;
      const auto tok = j < lines.size() ? split_ws(lines[j]) : std::vector<std::string_view>{};
      if (tok.size() != 3)
        throw std::runtime_error("calculix dat: expected 3 totals after '" + std::string(lines[i]) +
                                 "'");
      out.reactions[set].push_back(
          {time, {parse_double(tok[0]), parse_double(tok[1]), parse_double(tok[2])}});
      i = j;
    } else {
      const bool u = header(lines[i], "displacements (vx,vy,vz)", set, time);
      if (!u && !header(lines[i], "forces (fx,fy,fz)", set, time)) continue;
      auto& per_node = u ? out.displacements[set] : out.forces[set];
      std::size_t j = i + 1;
      while (j < lines.size() && split_ws(lines[j]).empty()) ++j;
      for (; j < lines.size(); ++j) {
        const auto tok = split_ws(lines[j]);
        if (tok.size() != 4) break;
        const int node = static_cast<int>(parse_double(tok[0]));
        per_node[node].push_back(
            {time, {parse_double(tok[1]), parse_double(tok[2]), parse_double(tok[3])}});
      }
      i = j - 1;
    }
  }
  return out;
}

const std::vector<VectorSample>& RunResult::reactions(const std::string& set) const {
  const auto it = totals.find(set);
  if (it == totals.end())
    throw RunError("calculix: no reaction totals for set '" + set + "' in job.dat");
  return it->second;
}

std::optional<std::filesystem::path> find_ccx() {
  if (const char* env = std::getenv("CALIB_CCX"); env && *env) {
    fs::path p = resolve(env);
    if (p.empty()) return std::nullopt;
    return p;
  }
  fs::path p = resolve("ccx");
  if (p.empty()) return std::nullopt;
  return p;
}

RunResult run(const Deck& deck, const RunOptions& opt) {
  const std::string text = deck_text(deck);
  const fs::path exe = resolve(opt.ccx);
  if (exe.empty())
    throw RunError(
        "calculix: executable '" + opt.ccx.string() +
        "' not found or not executable (Debian: apt-get install calculix-ccx; or set CALIB_CCX)");
  WorkDir dir(opt.keep_dir);
  io::write_file_atomically(dir.path() / "job.inp", text);
  const fs::path log_path = dir.path() / "job.log";

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = start_ccx(exe, dir.path(), log_path, opt.threads);
  const auto [status, timed_out] = wait_for(pid, t0, opt.timeout_seconds);
  RunResult res;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.log = read_all(log_path);
  auto fail = [&](const std::string& why) {
    throw RunError("calculix: " + why + " (dir " + dir.path().string() +
                   (opt.keep_dir.empty() ? ", removed" : "") + "); tail of the ccx log:\n" +
                   tail(res.log, 25));
  };
  if (timed_out) fail("ccx killed after " + std::to_string(opt.timeout_seconds) + " s");
  if (!WIFEXITED(status)) fail("ccx terminated by signal " + std::to_string(WTERMSIG(status)));
  if (WEXITSTATUS(status) == 127) fail("could not execute " + exe.string());
  // ccx 2.20 may exit 0 after "*ERROR ... CalculiX stops": check the log too. With
  // accept_incomplete such an error is reported as completed = false once the totals are read.
  std::string error;
  if (WEXITSTATUS(status) != 0)
    error = "ccx exited with status " + std::to_string(WEXITSTATUS(status));
  else if (res.log.find("*ERROR") != std::string::npos)
    error = "ccx reported *ERROR";
  if (!error.empty() && !opt.accept_incomplete) fail(error);
  const fs::path dat = dir.path() / "job.dat";
  if (!fs::exists(dat)) fail(error.empty() ? "no job.dat written" : error + ", no job.dat written");
  try {
    res.dat = parse_dat(read_all(dat));
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  for (const auto& s : deck.reaction_output) {
    const auto it = res.dat.reactions.find(s);
    if (it == res.dat.reactions.end() || it->second.empty())
      fail((error.empty() ? "" : error + ", ") + "no reaction totals for set " + s + " in job.dat");
    res.final_time = it->second.back().time;
  }
  try {
    res.totals = set_forces(deck, res.dat);
  } catch (const RunError& e) {
    fail(e.what());
  }
  const bool short_step =
      !deck.reaction_output.empty() && res.final_time < deck.increments.period * (1.0 - 1e-9);
  if (short_step || !error.empty()) {
    const std::string why = short_step ? "step stopped at time " + std::to_string(res.final_time) +
                                             " of " + std::to_string(deck.increments.period)
                                       : error;
    if (!opt.accept_incomplete) fail(why);
    res.completed = false;
  }
  return res;
}
}  // namespace calib::specimens::calculix
