#include "calib/fit/history_report.hpp"

#include "calib/fit/plot.hpp"
#include "calib/io/atomic_file.hpp"
#include "models/rubber_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace calib::fit {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kKPa = 1e3;  // MPa -> kPa for the report (VHB stresses are tens of kPa)

// Phase of point k: before the peak stretch (loading, ramp) or after it (unloading, hold).
std::string phase(const HistoryCurve& c, const HistorySource& s, std::size_t k) {
  if (k >= c.fitted_points()) return "slack";
  const bool after = c.time_ms[k] > s.peak_time_ms;
  if (c.kind == "relaxation") return after ? "hold" : "ramp";
  return after ? "unloading" : "loading";
}

double peak_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

std::string g4(double v) { return fmt::format("{:.4g}", v); }

HistoryFinding largest_misfit(const HistoryDefinition& d, const HistoryFitResult& r) {
  std::size_t worst = 0;
  for (std::size_t i = 1; i < d.curves.size(); ++i)
    if (r.stats[i].max_abs > r.stats[worst].max_abs) worst = i;
  const HistoryCurve& c = d.curves[worst];
  const std::size_t k = r.stats[worst].max_at;
  const double peak = peak_of(c.stress);
  return {
      "largest misfit",
      fmt::format("{} ({}), t = {:.4g} s, stretch {:.4g}: measured {:.4g} kPa, model {:.4g} "
                  "kPa, misfit {:+.4g} kPa = {:+.3g} % of the curve's peak {:.4g} kPa "
                  "(source line {})",
                  c.label, phase(c, d.sources[worst], k), c.time_ms[k] / 1e3, c.stretch[k],
                  c.stress[k] * kKPa, r.predicted[worst][k] * kKPa,
                  (r.predicted[worst][k] - c.stress[k]) * kKPa,
                  100.0 * (r.predicted[worst][k] - c.stress[k]) / peak, peak * kKPa, c.lines[k])};
}

// Mean signed misfit of each phase, in % of each curve's peak measured stress (a mean within
// 1 % of the peak is called no systematic offset).
std::vector<HistoryFinding> phase_bias(const HistoryDefinition& d, const HistoryFitResult& r) {
  std::map<std::string, std::pair<double, std::size_t>> sum;
  std::map<std::string, double> worst;
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    const double peak = peak_of(c.stress);
    for (std::size_t k = 0; k < c.fitted_points(); ++k) {
      const std::string p = phase(c, d.sources[i], k);
      const double e = 100.0 * (r.predicted[i][k] - c.stress[k]) / peak;
      sum[p].first += e;
      sum[p].second += 1;
      if (std::abs(e) > std::abs(worst[p])) worst[p] = e;
    }
  }
  std::vector<HistoryFinding> out;
  for (const auto& [p, s] : sum) {
    const double mean = s.first / static_cast<double>(s.second);
    out.push_back({p, fmt::format("{} points: mean misfit (model - measured) {:+.3g} % of the "
                                  "curve's peak, largest {:+.3g} % ({})",
                                  s.second, mean, worst[p],
                                  std::abs(mean) < 1.0 ? "no systematic offset"
                                  : mean < 0           ? "the model runs below the data"
                                                       : "the model runs above the data")});
  }
  return out;
}

// Where unloading brings the stretch back: the model's compression against the slack film.
HistoryFinding slack(const HistoryDefinition& d, const HistoryFitResult& r) {
  double most = 0.0, measured = 0.0, stretch = 1.0, first = 0.0;
  std::string label;
  std::size_t negative = 0, total = 0, unfitted = 0;
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    if (c.kind != "loading_unloading") continue;
    unfitted += c.stress.size() - c.fitted_points();
    if (c.fitted_points() < c.stress.size()) first = std::max(first, c.stretch[c.fitted_points()]);
    for (std::size_t k = 0; k < c.stress.size(); ++k) {
      const std::string p = phase(c, d.sources[i], k);
      if (p != "unloading" && p != "slack") continue;
      ++total;
      if (r.predicted[i][k] < 0.0) ++negative;
      if (r.predicted[i][k] < most)
        most = r.predicted[i][k], measured = c.stress[k], stretch = c.stretch[k], label = c.label;
    }
  }
  const std::string excluded =
      unfitted == 0 ? std::string("every unloading point is fitted")
                    : fmt::format(
                          "{} unloading points from the first one below {:.3g} of the "
                          "curve's peak stress on (stretch {:.3g} and below) are not "
                          "fitted",
                          unfitted, d.slack_below, first);
  if (label.empty())
    return {"slack", "the model stays in tension over every unloading branch; " + excluded};
  return {"slack",
          fmt::format("the model predicts compression on {} of {} unloading points, down to "
                      "{:.4g} kPa ({}, stretch {:.4g}, measured {:.4g} kPa): a thin film "
                      "buckles rather than carry compression, so near the end of unloading the "
                      "measured force stays at about zero while the viscoelastic point, "
                      "held to the grip stretch, is pushed below its relaxed length; {}",
                      negative, total, most * kKPa, label, stretch, measured * kKPa, excluded)};
}

// The relaxed fraction P(end) / P(peak) of every hold, measured against model.
HistoryFinding long_time(const HistoryDefinition& d, const HistoryFitResult& r) {
  std::string rows;
  double worst = 0.0;
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    if (c.kind != "relaxation") continue;
    const double pm = peak_of(c.stress), pp = peak_of(r.predicted[i]);
    const double fm = c.stress.back() / pm, fp = r.predicted[i].back() / pp;
    const double e = 100.0 * (r.predicted[i].back() - c.stress.back()) / c.stress.back();
    if (std::abs(e) > std::abs(worst)) worst = e;
    rows += fmt::format("{}stretch {:.3g}: {:.3f} measured, {:.3f} model (end stress {:+.3g} %)",
                        rows.empty() ? "" : "; ", d.sources[i].peak_stretch, fm, fp, e);
  }
  if (rows.empty()) return {"long-time relaxation", "no relaxation curves"};
  return {"long-time relaxation",
          "relaxed fraction P(end of hold) / P(peak): " + rows +
              fmt::format(". Largest end-of-hold misfit {:+.3g} %. One set of g_i scales the "
                          "isochoric stress at every stretch alike (quasi-linear), so a relaxed "
                          "fraction that changes with stretch cannot be followed",
                          worst)};
}

// Curves of one group whose peak stretches agree within 1 %: the scatter of the data against
// the model's misfit at the peak.
HistoryFinding replicates(const HistoryDefinition& d, const HistoryFitResult& r) {
  std::string rows;
  for (std::size_t i = 0; i < d.curves.size(); ++i)
    for (std::size_t j = i + 1; j < d.curves.size(); ++j) {
      const auto &a = d.curves[i], &b = d.curves[j];
      if (a.group != b.group || a.kind != b.kind) continue;
      const double la = d.sources[i].peak_stretch, lb = d.sources[j].peak_stretch;
      if (std::abs(la - lb) > 0.01 * la) continue;
      const double pa = peak_of(a.stress), pb = peak_of(b.stress);
      const double scatter = 100.0 * std::abs(pa - pb) / (0.5 * (pa + pb));
      const double ma = 100.0 * (peak_of(r.predicted[i]) - pa) / pa,
                   mb = 100.0 * (peak_of(r.predicted[j]) - pb) / pb;
      rows += fmt::format(
          "{}{} / {} (stretch {:.3g}): peaks {:.4g} / {:.4g} kPa, scatter {:.3g} "
          "%, model peak misfit {:+.3g} / {:+.3g} %",
          rows.empty() ? "" : "; ", a.label, b.label, la, pa * kKPa, pb * kKPa, scatter, ma, mb);
    }
  if (rows.empty()) return {"replicates", "no repeated tests"};
  return {"replicates", rows};
}

// Plots: the loops of each loading-unloading group, the relaxation ramps and holds.
std::vector<fs::path> write_plots(const fs::path& dir, const HistoryDefinition& d,
                                  const HistoryFitResult& r) {
  std::vector<fs::path> files;
  std::vector<std::string> groups;
  for (const auto& c : d.curves)
    if (c.kind == "loading_unloading" &&
        std::find(groups.begin(), groups.end(), c.group) == groups.end())
      groups.push_back(c.group);
  auto add = [&](const std::string& stem, const SvgPlot& p, const std::vector<SvgSeries>& s) {
    const WrittenPlot w = write_plot_files(dir / stem, p, s);
    files.push_back(w.svg);
    files.push_back(w.png);
  };
  // "0.01 /s" -> "0d01_s": the decimal point as the data's file names write it.
  auto slug = [](const std::string& s) {
    std::string out;
    for (char ch : s) {
      if (std::isalnum(static_cast<unsigned char>(ch)))
        out += ch;
      else if (ch == '.')
        out += 'd';
      else if (!out.empty() && out.back() != '_')
        out += '_';
    }
    return out;
  };
  for (const auto& g : groups) {
    std::vector<SvgSeries> s;
    int colour = 0;
    for (std::size_t i = 0; i < d.curves.size(); ++i) {
      const HistoryCurve& c = d.curves[i];
      if (c.kind != "loading_unloading" || c.group != g) continue;
      std::vector<double> pm, pp;
      for (std::size_t k = 0; k < c.stress.size(); ++k)
        pm.push_back(c.stress[k] * kKPa), pp.push_back(r.predicted[i][k] * kKPa);
      s.push_back({fs::path(c.label).filename().string(), c.stretch, pm, true, colour});
      s.push_back({"", c.stretch, pp, false, colour++});
    }
    add("loops_" + slug(g),
        {.title = "loading-unloading " + g + " (markers measured, lines model)",
         .xlabel = "stretch",
         .ylabel = "nominal stress [kPa]"},
        s);
  }
  std::vector<SvgSeries> ramp, hold;
  int colour = 0;
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    if (c.kind != "relaxation") continue;
    const double tp = d.sources[i].peak_time_ms;
    SvgSeries rm{fmt::format("stretch {:.3g}", d.sources[i].peak_stretch), {}, {}, true, colour};
    SvgSeries rp{"", {}, {}, false, colour};
    SvgSeries hm = rm, hp = rp;
    for (std::size_t k = 0; k < c.stress.size(); ++k) {
      const double t = c.time_ms[k] / 1e3;
      if (c.time_ms[k] <= tp + 5e3) {  // the ramp and the first 5 s of the hold
        rm.x.push_back(t), rm.y.push_back(c.stress[k] * kKPa);
        rp.x.push_back(t), rp.y.push_back(r.predicted[i][k] * kKPa);
      }
      if (c.time_ms[k] > tp) {
        const double lt = std::log10((c.time_ms[k] - tp) / 1e3);
        hm.x.push_back(lt), hm.y.push_back(c.stress[k] * kKPa);
        hp.x.push_back(lt), hp.y.push_back(r.predicted[i][k] * kKPa);
      }
    }
    ramp.insert(ramp.end(), {rm, rp});
    hold.insert(hold.end(), {hm, hp});
    ++colour;
  }
  if (!ramp.empty()) {
    add("relaxation_ramp",
        {.title = "relaxation: ramp and first 5 s of the hold (markers measured, lines model)",
         .xlabel = "time [s]",
         .ylabel = "nominal stress [kPa]"},
        ramp);
    add("relaxation_hold",
        {.title = "relaxation: hold (markers measured, lines model)",
         .xlabel = "log10 (time since the peak stretch [s])",
         .ylabel = "nominal stress [kPa]"},
        hold);
  }
  return files;
}

// The fit per group (a rate, the relaxations): curves, lowest and mean R^2, pooled rms.
std::string group_table(const HistoryDefinition& d, const HistoryFitResult& r) {
  struct Sum {
    std::size_t curves = 0, points = 0;
    double r2_min = 1.0, r2_sum = 0.0, ss = 0.0;
  };
  std::vector<std::pair<std::string, Sum>> groups;
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == d.curves[i].group; });
    if (it == groups.end()) it = groups.insert(groups.end(), {d.curves[i].group, Sum{}});
    Sum& g = it->second;
    const std::size_t n = d.curves[i].fitted_points();
    g.curves += 1, g.points += n;
    g.r2_min = std::min(g.r2_min, r.stats[i].r2), g.r2_sum += r.stats[i].r2;
    g.ss += r.stats[i].rms * r.stats[i].rms * static_cast<double>(n);
  }
  std::string md =
      "\n| group | curves | fitted points | lowest R^2 | mean R^2 | rms [kPa] |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& [name, g] : groups)
    md += fmt::format("| {} | {} | {} | {:.4f} | {:.4f} | {:.3g} |\n", name, g.curves, g.points,
                      g.r2_min, g.r2_sum / static_cast<double>(g.curves),
                      std::sqrt(g.ss / static_cast<double>(g.points)) * kKPa);
  return md;
}

std::string interval_text(const HistoryFitResult& r, std::size_t j) {
  const double lo = r.ident.ci_low[j], hi = r.ident.ci_high[j];
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "not determined";
  return fmt::format("[{:.5g}, {:.5g}]", lo, hi);
}

std::string report_markdown(const HistoryDefinition& d, const HistoryFitResult& r,
                            const std::string& command, const std::vector<fs::path>& plots) {
  std::string md = fmt::format("# Material-point history fit: {}\n\n", d.name);
  if (!d.description.empty()) md += d.description + "\n\n";
  std::size_t rows = 0, points = 0;
  for (std::size_t i = 0; i < d.curves.size(); ++i)
    rows += d.sources[i].rows, points += d.curves[i].stress.size();
  md += fmt::format(
      "Command: `{}`\n\nLaw: form \"{}\" with {} Prony terms on the isochoric stress "
      "(models/prony.hpp, "
      "docs/theory.md 1.9), the incompressible uniaxial material point "
      "(models/viscoelastic_point.hpp, {} substep(s) per interval) driven by the measured time "
      "and stretch of every curve. {} curves, {} points fitted of {} rows read. Load-cell "
      "offset: {}. Residuals: (model - measured){}.\n\n",
      command, models::to_string(d.material.form), d.material.prony_terms, d.optimizer.substeps,
      d.curves.size(), points, rows,
      d.force_offset == "first_row"
          ? "the first row's stress (displacement 0, before the test) subtracted from every row"
          : "none subtracted",
      d.normalize ? " / the curve's peak measured stress" : " in MPa");
  if (d.slack_below > 0.0)
    md += fmt::format(
        "Slack: the unloading points of a cycle from the first one whose measured "
        "stress is below {:.3g} of the cycle's peak on are predicted but not "
        "fitted (the film is slack there, not in uniaxial tension).\n\n",
        d.slack_below);
  md += fmt::format(
      "## Solver\n\nCeres {} after {} iterations ({}), cost {:.6g} -> {:.6g}, {} "
      "residuals, {:.1f} s.\n\n",
      r.termination, r.iterations, r.message, r.initial_cost, r.cost, r.residuals, r.seconds);
  md += fmt::format(
      "Time discretisation: splitting every interval 4 times more changes no "
      "predicted stress by more than {:.2g} % of its curve's peak.\n\n",
      100.0 * r.substep_change);
  md +=
      "## Parameters\n\n| parameter | start | fitted | 95 % interval | unit | |\n"
      "|---|---|---|---|---|---|\n";
  const auto free = r.table.free_names();
  for (const auto& p : r.table.rows()) {
    const auto it = std::find(free.begin(), free.end(), p.name);
    if (it == free.end() && p.name.rfind("cord", 0) == 0) continue;
    if (p.name == "density_factor" || p.name == "nu") continue;
    const std::size_t j = static_cast<std::size_t>(it - free.begin());
    const bool is_free = it != free.end();
    md += fmt::format("| {} | {} | {:.6g} | {} | {} | {} |\n", p.name,
                      g4(d.parameters.at(p.name).value), p.value,
                      is_free ? interval_text(r, j) : "fixed", p.unit,
                      is_free && r.at_bound[j] ? "at a bound" : "");
  }
  md +=
      "\nIntervals: Student t from the Jacobian at the solution (calib/fit/identifiability.hpp), "
      "assuming independent residuals of one variance. The residuals here are mostly model "
      "error, correlated along each curve, so these intervals say how well the data fix the "
      "parameters of this law, not how far the material's constants are known.\n";
  for (const auto& f : r.ident.flags) md += "\n- " + f;
  md +=
      "\n\n## Curves\n\n| curve | kind | rows | points (fitted) | peak stretch | offset [kPa] | "
      "peak "
      "measured / model [kPa] | R^2 | rms [kPa] | largest misfit [kPa] (t [s], phase) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    const CurveStatistics& s = r.stats[i];
    md += fmt::format(
        "| {} | {} | {} | {} ({}) | {:.4g} | {:+.3g} | {:.4g} / {:.4g} | {:.4f} | "
        "{:.3g} | {:+.3g} ({:.4g}, {}) |\n",
        c.label, c.group, d.sources[i].rows, c.stress.size(), c.fitted_points(),
        d.sources[i].peak_stretch, d.sources[i].offset_MPa * kKPa, peak_of(c.stress) * kKPa,
        peak_of(r.predicted[i]) * kKPa, s.r2, s.rms * kKPa,
        (r.predicted[i][s.max_at] - c.stress[s.max_at]) * kKPa, c.time_ms[s.max_at] / 1e3,
        phase(c, d.sources[i], s.max_at));
  }
  md += group_table(d, r);
  md += "\n## Where the law cannot follow the data\n\n";
  for (const auto& f : history_findings(d, r)) md += "- **" + f.topic + "**: " + f.text + "\n";
  md += "\n## Figures\n\n";
  for (const auto& p : plots)
    if (p.extension() == ".svg")
      md += fmt::format("![{}]({})\n\n", p.stem().string(), p.filename().string());
  return md;
}

}  // namespace

std::vector<HistoryFinding> history_findings(const HistoryDefinition& d,
                                             const HistoryFitResult& r) {
  std::vector<HistoryFinding> out{largest_misfit(d, r)};
  for (auto& f : phase_bias(d, r)) out.push_back(std::move(f));
  out.push_back(slack(d, r));
  out.push_back(long_time(d, r));
  out.push_back(replicates(d, r));
  return out;
}

json history_result_json(const HistoryDefinition& d, const HistoryFitResult& r,
                         const std::string& command) {
  json j;
  j["name"] = d.name;
  j["command"] = command;
  j["form"] = models::to_string(d.material.form);
  j["prony_terms"] = d.material.prony_terms;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["solver_message"] = r.message;
  j["iterations"] = r.iterations;
  j["initial_cost"] = r.initial_cost;
  j["cost"] = r.cost;
  j["residuals"] = r.residuals;
  j["seconds"] = r.seconds;
  j["substep_change"] = r.substep_change;
  json params = json::object();
  const auto free = r.table.free_names();
  for (std::size_t k = 0; k < free.size(); ++k) {
    const Parameter& p = r.table.at(free[k]);
    params[p.name] = {{"start", d.parameters.at(p.name).value},
                      {"value", p.value},
                      {"unit", p.unit},
                      {"std_error", r.ident.std_error[k]},
                      {"ci95", {r.ident.ci_low[k], r.ident.ci_high[k]}},
                      {"at_bound", static_cast<bool>(r.at_bound[k])}};
  }
  j["parameters"] = params;
  j["identifiability_flags"] = r.ident.flags;
  json curves = json::array();
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const HistoryCurve& c = d.curves[i];
    const CurveStatistics& s = r.stats[i];
    curves.push_back({{"curve", c.label},
                      {"csv", d.sources[i].csv},
                      {"kind", c.kind},
                      {"group", c.group},
                      {"rows", d.sources[i].rows},
                      {"points", c.stress.size()},
                      {"fitted_points", c.fitted_points()},
                      {"peak_stretch", d.sources[i].peak_stretch},
                      {"offset_MPa", d.sources[i].offset_MPa},
                      {"r2", s.r2},
                      {"rms_MPa", s.rms},
                      {"max_misfit_MPa", r.predicted[i][s.max_at] - c.stress[s.max_at]},
                      {"max_misfit_time_s", c.time_ms[s.max_at] / 1e3},
                      {"max_misfit_line", c.lines[s.max_at]}});
  }
  j["curves"] = curves;
  json findings = json::array();
  for (const auto& f : history_findings(d, r))
    findings.push_back({{"topic", f.topic}, {"text", f.text}});
  j["findings"] = findings;
  return j;
}

std::vector<fs::path> write_history_report(const fs::path& dir, const HistoryDefinition& d,
                                           const HistoryFitResult& r, const std::string& command) {
  fs::create_directories(dir);
  std::vector<fs::path> files = write_plots(dir, d, r);
  io::write_file_atomically(dir / "report.md", report_markdown(d, r, command, files));
  io::write_file_atomically(dir / "result.json", history_result_json(d, r, command).dump(2) + "\n");
  files.insert(files.begin(), {dir / "report.md", dir / "result.json"});
  return files;
}

}  // namespace calib::fit
