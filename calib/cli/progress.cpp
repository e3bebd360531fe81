#include "calib/cli/progress.hpp"

#include <fmt/core.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace calib::cli {
namespace {

// Redraw interval and the delay before the first draw (a run shorter than this shows no bar).
constexpr double kRedrawSeconds = 0.1, kFirstDrawSeconds = 1.0;

double seconds(ProgressBar::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

int terminal_columns(std::FILE* out) {
  winsize w{};
  if (::ioctl(::fileno(out), TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 80;
}

}  // namespace

std::optional<double> eta_seconds(double fraction, double elapsed_s) {
  if (!(fraction > 0) || !std::isfinite(elapsed_s)) return std::nullopt;
  const double f = std::min(fraction, 1.0);
  return elapsed_s * (1.0 - f) / f;
}

std::string format_progress(double fraction, double elapsed_s, std::string_view label,
                            bool eta_bound, int bar_width, int columns) {
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(f * bar_width + 1e-9));
  std::string s = "[" + std::string(filled, '#') + std::string(bar_width - filled, '.') + "]";
  s += fmt::format(" {:3.0f} %  {:.1f} s elapsed", std::floor(100 * f + 1e-9), elapsed_s);
  if (const auto eta = eta_seconds(f, elapsed_s))
    s += fmt::format(", ETA {}{:.1f} s", eta_bound ? "<= " : "", *eta);
  else
    s += ", ETA --";
  if (!label.empty()) {
    // Cut the label (not the numbers) to fit; leave the last column free so no terminal wraps.
    const int room = columns - 1 - static_cast<int>(s.size()) - 2;
    if (room > 0) s += "  " + std::string(label.substr(0, static_cast<std::size_t>(room)));
  }
  return s;
}

bool progress_wanted(const CommonFlags& flags) {
  return !flags.quiet && !flags.json && ::isatty(::fileno(stderr)) == 1;
}

ProgressBar::ProgressBar(bool enabled, std::string label, bool eta_bound, std::FILE* out)
    : enabled_(enabled),
      eta_bound_(eta_bound),
      label_(std::move(label)),
      out_(out),
      start_(Clock::now()),
      last_draw_(start_) {}

ProgressBar::ProgressBar(ProgressBar&& o) noexcept
    : enabled_(o.enabled_),
      drawn_(o.drawn_),
      eta_bound_(o.eta_bound_),
      label_(std::move(o.label_)),
      out_(o.out_),
      start_(o.start_),
      last_draw_(o.last_draw_),
      fraction_(o.fraction_),
      drawn_fraction_(o.drawn_fraction_) {
  o.enabled_ = o.drawn_ = false;
}

ProgressBar::~ProgressBar() {
  if (enabled_ && drawn_) std::fputc('\n', out_), std::fflush(out_);
}

void ProgressBar::draw(double fraction) {
  const auto now = Clock::now();
  const std::string line = format_progress(fraction, seconds(now - start_), label_, eta_bound_, 20,
                                           terminal_columns(out_));
  // "\r" back to the line start, the bar, then erase whatever a longer previous line left.
  std::fprintf(out_, "\r%s\033[K", line.c_str());
  std::fflush(out_);
  drawn_ = true;
  last_draw_ = now;
  drawn_fraction_ = fraction;
}

void ProgressBar::update(double fraction) {
  if (!enabled_) return;
  fraction_ = fraction;
  const auto now = Clock::now();
  // At most ~10 draws a second, except that a step of 1 % or more is shown at once (the fit
  // reports once per iteration, right after its iteration line redrew the bar).
  const bool throttled =
      drawn_ && seconds(now - last_draw_) < kRedrawSeconds && fraction - drawn_fraction_ < 0.01;
  if (seconds(now - start_) < kFirstDrawSeconds || throttled) return;
  draw(fraction);
}

void ProgressBar::abort() {
  if (enabled_ && drawn_) std::fputc('\n', out_), std::fflush(out_);
  enabled_ = false;
}

void ProgressBar::set_label(std::string label) { label_ = std::move(label); }

void ProgressBar::finish() {
  if (!enabled_) return;
  if (drawn_) {
    draw(1.0);
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  enabled_ = false;  // done: later updates and the destructor draw nothing
}

void ProgressBar::print_line(std::string_view line) {
  if (enabled_ && drawn_) std::fputs("\r\033[K", out_);
  std::fwrite(line.data(), 1, line.size(), out_);
  if (line.empty() || line.back() != '\n') std::fputc('\n', out_);
  if (enabled_ && drawn_) draw(fraction_);
  std::fflush(out_);
}

BarLineStream::~BarLineStream() {
  if (!line_.empty()) bar_.print_line(line_);
}

int BarLineStream::overflow(int c) {
  if (c == std::streambuf::traits_type::eof()) return std::streambuf::traits_type::not_eof(c);
  line_ += static_cast<char>(c);
  if (c == '\n') bar_.print_line(line_), line_.clear();
  return c;
}

}  // namespace calib::cli
