// A progress bar with an ETA on stderr for the long subcommands (calib simulate, calib fit,
// calib validate), fed by the fraction-done callbacks of the runs (specimens::SimulateOptions,
// PlateImpactRunOptions, fit::RunOptions):
//
//   [########............] 43 %  12.3 s elapsed, ETA 16.1 s  simulate tension_y
//
// Drawn only when stderr is a terminal and neither --quiet nor --json is given (progress_wanted),
// so CI logs and pipes never see a carriage return; redrawn in place with "\r" at most ~10 times
// a second, not before the run has taken 1 s (a quick run shows nothing), and finished with a
// newline. The ETA is the linear extrapolation elapsed * (1 - f) / f.
//
// Example:
//   ProgressBar bar(progress_wanted(flags), "simulate tension_y");
//   opt.progress = [&bar](double f) { bar.update(f); };
//   ... run ...
//   bar.finish();
#pragma once

#include "calib/cli/command.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

namespace calib::cli {

// Seconds still to go after `elapsed_s` at `fraction` done (linear); empty while nothing is done.
std::optional<double> eta_seconds(double fraction, double elapsed_s);

// The bar's text without "\r": fraction clamped to [0, 1], `bar_width` cells, the label cut so
// the line fits `columns` characters (a wrapped line cannot be redrawn in place). `eta_bound`
// prints "ETA <=" (the fit: a fraction of the iteration budget, it usually converges earlier).
std::string format_progress(double fraction, double elapsed_s, std::string_view label,
                            bool eta_bound = false, int bar_width = 20, int columns = 100);

// stderr is a terminal, and not --quiet / --json.
bool progress_wanted(const CommonFlags& flags);

class ProgressBar {
 public:
  using Clock = std::chrono::steady_clock;
  ProgressBar(bool enabled, std::string label, bool eta_bound = false, std::FILE* out = stderr);
  ProgressBar(ProgressBar&& o) noexcept;
  ProgressBar& operator=(ProgressBar&&) = delete;
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar();  // ends a drawn, unfinished bar's line (e.g. on an exception) so text after it
                   // starts clean

  void update(double fraction);       // throttled: draws when ~0.1 s passed since the last draw
  void set_label(std::string label);  // takes effect at the next draw
  void finish();                      // draws 100 % and the newline (if the bar was ever drawn)
  void abort();                       // the run failed: ends the line where the bar stands
  // Writes a whole line of other text (e.g. the fit's per-iteration line) above the bar: erases
  // the bar, writes the line, redraws the bar under it.
  void print_line(std::string_view line);
  bool enabled() const { return enabled_; }

 private:
  void draw(double fraction);
  bool enabled_ = false, drawn_ = false, eta_bound_ = false;
  std::string label_;
  std::FILE* out_ = nullptr;
  Clock::time_point start_, last_draw_;
  double fraction_ = 0.0, drawn_fraction_ = 0.0;
};

// An ostream whose complete lines go through ProgressBar::print_line (for the fit's
// std::ostream* progress while the bar is on screen).
class BarLineStream : private std::streambuf, public std::ostream {
 public:
  explicit BarLineStream(ProgressBar& bar) : std::ostream(this), bar_(bar) {}
  ~BarLineStream() override;

 private:
  int overflow(int c) override;
  ProgressBar& bar_;
  std::string line_;
};

}  // namespace calib::cli
