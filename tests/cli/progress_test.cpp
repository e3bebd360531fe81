// calib/cli/progress.hpp: the bar's text and the ETA arithmetic, against values worked out by
// hand; and the bar itself writing to a file (not a terminal) the way it would to stderr.
#include "calib/cli/progress.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <thread>

using namespace calib::cli;

TEST_CASE("eta_seconds: linear extrapolation of the elapsed time", "[cli][progress]") {
  // 43 % done after 12.3 s: the whole run takes 12.3 / 0.43 = 28.605 s, 16.305 s to go.
  CHECK(*eta_seconds(0.43, 12.3) == Approx(16.3047).epsilon(1e-4));
  CHECK(*eta_seconds(0.5, 10.0) == Approx(10.0));
  CHECK(*eta_seconds(1.0, 7.0) == Approx(0.0));
  CHECK(*eta_seconds(1.3, 7.0) ==
        Approx(0.0));                  // past the end (an impact stopped late): nothing left
  CHECK_FALSE(eta_seconds(0.0, 5.0));  // nothing done yet: no estimate, not infinity
  CHECK_FALSE(eta_seconds(-0.1, 5.0));
  CHECK_FALSE(eta_seconds(std::nan(""), 5.0));
}

TEST_CASE("format_progress: bar cells, percent, elapsed, ETA, label", "[cli][progress]") {
  CHECK(format_progress(0.43, 12.3, "simulate tension_y") ==
        "[########............]  43 %  12.3 s elapsed, ETA 16.3 s  simulate tension_y");
  CHECK(format_progress(0.0, 0.4, "x") == "[....................]   0 %  0.4 s elapsed, ETA --  x");
  CHECK(format_progress(1.0, 20.0, "") ==
        "[####################] 100 %  20.0 s elapsed, ETA 0.0 s");
  // 0.999 is not done: 99 %, 19 cells (floor, so the bar is never full before the end).
  CHECK(format_progress(0.999, 9.99, "") ==
        "[###################.]  99 %  10.0 s elapsed, ETA 0.0 s");
  CHECK(format_progress(2.0, 1.0, "") ==
        "[####################] 100 %  1.0 s elapsed, ETA 0.0 s");  // clamped
  CHECK(format_progress(0.25, 30.0, "fit", true) ==
        "[#####...............]  25 %  30.0 s elapsed, ETA <= 90.0 s  fit");
  CHECK(format_progress(0.5, 1.0, "", false, 10) == "[#####.....]  50 %  1.0 s elapsed, ETA 1.0 s");
}

TEST_CASE("format_progress: a long label is cut to the terminal width, the numbers are not",
          "[cli][progress]") {
  const std::string label(200, 'L');
  const std::string s = format_progress(0.5, 1.0, label, false, 20, 80);
  CHECK(s.size() == 79);  // last column left free: no wrap
  CHECK(s.rfind("[##########..........]  50 %  1.0 s elapsed, ETA 1.0 s  LLL", 0) == 0);
  // Too narrow for any label: the label goes, the bar stays.
  CHECK(format_progress(0.5, 1.0, label, false, 20, 40) ==
        "[##########..........]  50 %  1.0 s elapsed, ETA 1.0 s");
}

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}
}  // namespace

TEST_CASE(
    "ProgressBar: nothing when disabled or for a run under a second, carriage-return redraws and "
    "one newline otherwise",
    "[cli][progress]") {
  {
    std::unique_ptr<std::FILE, FileCloser> f(std::tmpfile());
    ProgressBar off(false, "x", false, f.get());
    off.update(0.5);
    off.print_line("text");  // other text still goes through (the fit's iteration lines)
    off.finish();
    CHECK(contents(f.get()) == "text\n");
  }
  {
    std::unique_ptr<std::FILE, FileCloser> f(std::tmpfile());
    ProgressBar quick(true, "x", false, f.get());
    quick.update(0.5);
    quick.finish();
    CHECK(contents(f.get()).empty());  // finished before the first draw at 1 s
  }
  std::unique_ptr<std::FILE, FileCloser> f(std::tmpfile());
  ProgressBar bar(true, "run", false, f.get());
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  bar.update(0.5);
  bar.update(0.501);  // within 0.1 s and under 1 %: throttled, not drawn
  bar.print_line("iteration 1");
  bar.finish();
  const std::string s = contents(f.get());
  // Drawn at 50 %, erased for the line, redrawn at 50 %, then 100 % and the newline; the 50.1 %
  // update was throttled (three draws, not four). Times vary with the load: not compared.
  CHECK(s.rfind("\r[##########..........]  50 %  ", 0) == 0);
  CHECK(s.find(" s elapsed, ETA ") != std::string::npos);
  CHECK(s.find("  run\033[K") != std::string::npos);
  CHECK(s.find("\r\033[Kiteration 1\n\r[##########..........]  50 %") != std::string::npos);
  CHECK(s.find("\r[####################] 100 %") != std::string::npos);
  std::size_t draws = 0;
  for (auto p = s.find("\r["); p != std::string::npos; p = s.find("\r[", p + 1)) ++draws;
  CHECK(draws == 3);
  CHECK(s.back() == '\n');
  std::size_t newlines = 0;
  for (char c : s) newlines += c == '\n';
  CHECK(newlines == 2);  // the printed line's and the bar's own
}
