#include "calib/fit/report.hpp"

#include "calib/fit/plot.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/cards.hpp"
#include "calib/io/html.hpp"
#include "specimens/specimen.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <sstream>

namespace calib::fit {
namespace {

using nlohmann::json;

std::string g(double v, int prec = 5) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Last stage in which each parameter was free (its uncertainty comes from there).
struct Uncertainty {
  double se = NAN, lo = NAN, hi = NAN;
  std::string stage;
};
std::map<std::string, Uncertainty> uncertainties(const FitResult& r) {
  std::map<std::string, Uncertainty> u;
  for (const auto& s : r.stages)
    for (std::size_t i = 0; i < s.ident.names.size() && i < s.ident.std_error.size(); ++i)
      u[s.ident.names[i]] = {s.ident.std_error[i], s.ident.ci_low[i], s.ident.ci_high[i], s.name};
  return u;
}

}  // namespace

json params_json(const FitResult& r) {
  const auto u = uncertainties(r);
  json ps = json::object();
  for (const auto& p : r.parameters.rows()) {
    json row{{"value", p.value},
             {"lower", jnum(p.lower)},
             {"upper", jnum(p.upper)},
             {"unit", p.unit},
             {"scale", p.scale}};
    bool fitted = u.count(p.name) != 0;
    row["fitted"] = fitted;
    if (fitted) {
      const auto& x = u.at(p.name);
      row["std_error"] = jnum(x.se);
      row["ci95"] = json::array({jnum(x.lo), jnum(x.hi)});
      row["stage"] = x.stage;
    }
    ps[p.name] = row;
  }
  json j = result_json(r);
  j["parameters"] = ps;
  j["drucker"] = {{"stable", r.drucker.stable}, {"unstable", r.drucker.unstable}};
  return j;
}

std::string report_markdown(const FitResult& r, const FitDefinition& def) {
  const auto u = uncertainties(r);
  std::ostringstream md;
  md << "# Calibration report: " << r.name << "\n\n";
  if (!def.description.empty()) md << def.description << "\n\n";
  md << "Converged: " << (r.converged ? "yes" : "no") << ", " << r.iterations
     << " iterations, final cost " << g(r.cost, 6) << ", wall time " << g(r.wall_s, 4) << " s"
     << (r.resumed ? " (resumed from checkpoint)" : "") << ".  \n";
  md << "Rejected trial points (a simulation failed): " << r.failed_points << ".\n\n";
  // The intervals below come from the Jacobian at the last point. Only at a least-squares point
  // are they confidence intervals (the linearisation of [Bates & Watts 1988] ch. 2); a fit
  // stopped on its iteration limit inside a weakly determined valley (fits/table1_angle.json:
  // area -28 %, angle -15 %, intervals +-2.3 % / +-1.1 %) reports narrow ones around a wrong point.
  if (!r.converged)
    md << "**Not converged:** the intervals and standard errors below are linearised at the last "
          "point, not at a "
          "least-squares point, so they do not bound the error (raise the optimizer's "
          "max_iterations and run again).\n\n";
  md << "## Parameters (cf. [KM07] Table 1)\n\n| parameter | value | unit | 95 % interval | std. "
        "error | bounds | fitted in |\n|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.parameters.rows()) {
    md << "| " << p.name << " | " << g(p.value, 6) << " | " << p.unit << " | ";
    if (u.count(p.name)) {
      const auto& x = u.at(p.name);
      md << (std::isfinite(x.se) ? "[" + g(x.lo) + ", " + g(x.hi) + "]" : "not determined") << " | "
         << g(x.se, 3) << " | ";
    } else {
      md << "fixed | - | ";
    }
    md << "[" << g(p.lower) << ", " << g(p.upper) << "] | "
       << (u.count(p.name) ? u.at(p.name).stage : "-") << " |\n";
  }
  md << "\nDrucker stability of A1 = " << g(r.parameters.at("A1").value)
     << ", A2 = " << g(r.parameters.at("A2").value)
     << " (six Abaqus checks, nominal strain -0.9 .. 9, models/drucker.hpp): "
     << (r.drucker.stable ? "**stable**" : "**unstable**");
  for (const auto& s : r.drucker.unstable) md << "; " << s;
  md << (def.drucker_constrain ? " (fit constrained to A1, A2 >= 0)" : "") << ".\n\n";
  for (const auto& s : r.stages) {
    md << "## Stage " << s.name << "\n\nFree: ";
    for (const auto& f : s.free) md << f << " ";
    md << " \nCost " << g(s.initial_cost, 6) << " -> " << g(s.cost, 6) << " in " << s.iterations
       << " iterations (" << (s.converged ? "converged" : "not converged") << ": " << s.message
       << "); " << s.simulations << " simulations, " << s.failed_points
       << " rejected trial points, " << s.failed_fd_points << " failed finite-difference points";
    if (s.fd_shrinks > 0)
      md << ", " << s.fd_shrinks
         << " Jacobian columns taken with a shortened step (both neighbours failed)";
    if (s.jacobian_restarts > 0)
      md << ", " << s.jacobian_restarts
         << " restarts from the previous point (an accepted point had no Jacobian: every neighbour "
            "failed)";
    md << "; " << g(s.wall_s, 4) << " s.\n\n";
    if (!s.global_starts.empty()) {
      md << "Global start (" << s.global_method << "): " << s.global_starts.size()
         << " runs, costs";
      for (const auto& gs : s.global_starts) md << " " << g(gs.cost, 4);
      md << ".\n\n";
    }
    if (!s.quasi_static.empty()) {
      md << "**Quasi-static guard** (the fit definition's \"quasi_static\", fits/README.md):\n\n";
      for (const auto& q : s.quasi_static) md << "- " << q.text() << "\n";
      md << "\n";
    }
    md << "| experiment | points | rms residual | R^2 | residuals | rms weighted "
          "|\n|---|---|---|---|---|---|\n";
    for (const auto& f : s.fits)
      md << "| " << f.name << " | " << f.x.size() << " | " << g(f.rms, 4) << " | " << g(f.r2, 6)
         << " | " << f.weighting << " | " << g(f.weighted_rms, 4) << " |\n";
    const auto& id = s.ident;
    if (!id.names.empty()) {
      md << "\nSingular values of the Jacobian in ln-parameters (relative):";
      for (double v : id.relative_singular) md << " " << g(v, 3);
      md << "  \nResidual variance sigma^2 = " << g(id.sigma2, 4)
         << "\n\nCorrelation matrix:\n\n|   |";
      for (const auto& n : id.names) md << " " << n << " |";
      md << "\n|---|";
      for (std::size_t i = 0; i < id.names.size(); ++i) md << "---|";
      md << "\n";
      for (std::size_t a = 0; a < id.names.size(); ++a) {
        md << "| " << id.names[a] << " |";
        for (std::size_t b = 0; b < id.names.size(); ++b)
          md << " " << g(id.correlation(a, b), 3) << " |";
        md << "\n";
      }
      md << "\nIdentifiability: "
         << (id.flags.empty() ? "all free parameters determined by the data.\n" : "\n");
      for (const auto& f : id.flags) md << "- " << f << "\n";
    }
    md << "\n";
  }
  md << "Files: params.json, report.html (this report with the figures inline), "
        "fit_<experiment>.svg and .png, convergence.svg and .png, "
        "tyre.k (LS-DYNA), tyre_abaqus.inp (Abaqus/CalculiX).\n";
  return md.str();
}

std::string report_html(const FitResult& r, const FitDefinition& def,
                        const std::vector<WrittenPlot>& figures) {
  std::vector<io::HtmlFigure> figs;
  for (const auto& f : figures) figs.push_back(html_figure(f));
  return io::html_report("Calibration report: " + r.name, report_markdown(r, def), figs);
}

std::vector<std::filesystem::path> write_outputs(const FitResult& r, const FitDefinition& def,
                                                 const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::vector<WrittenPlot> figures;
  auto put = [&](const std::string& name, const std::string& text) {
    io::write_file_atomically(dir / name, text);
    files.push_back(dir / name);
  };
  auto plot = [&](const std::string& stem, const SvgPlot& p, const std::vector<SvgSeries>& series) {
    figures.push_back(write_plot_files(dir / stem, p, series));
    files.push_back(figures.back().svg), files.push_back(figures.back().png);
  };
  // The definition's fixed material constants too, so that `calib export --params params.json`
  // (calib/io/params.hpp) rebuilds the material of the fit, not the defaults.
  json pj = params_json(r);
  const models::MaterialSet fitted = r.parameters.apply(def.material);
  for (json* level : {&pj, &pj["parameters"]}) {
    if (!level->contains("rho0")) (*level)["rho0"] = fitted.rho0;
    if (!level->contains("form")) (*level)["form"] = models::to_string(fitted.form);
    // The Prony terms (models/prony.hpp), fitted or fixed: prony_terms and its active rows.
    if (fitted.prony_terms > 0) {
      (*level)["prony_terms"] = fitted.prony_terms;
      for (const auto& lp : models::prony_parameters(fitted.prony_terms))
        if (!level->contains(lp.name)) (*level)[lp.name] = fitted.*lp.field;
    }
  }
  put("params.json", pj.dump(2) + "\n");
  put("report.md", report_markdown(r, def));
  // Per experiment: the last stage that fitted it.
  std::map<std::string, const ExperimentFit*> last;
  for (const auto& s : r.stages)
    for (const auto& f : s.fits) last[f.name] = &f;
  for (const auto& [name, f] : last) {
    SvgPlot p{name + " (" + r.name + ")", f->x_name, f->y_name, false, 640, 420};
    plot("fit_" + name, p,
         {{"measured", f->x, f->measured, true}, {"fitted", f->x, f->fitted, false}});
  }
  std::vector<SvgSeries> conv;
  int offset = 0;
  for (const auto& s : r.stages) {
    SvgSeries c{s.name, {}, {}, false};
    for (const auto& h : s.history) c.x.push_back(offset + h.iteration), c.y.push_back(h.cost);
    offset += s.iterations;
    conv.push_back(c);
  }
  plot("convergence", {"convergence (" + r.name + ")", "iteration", "cost", true, 640, 420}, conv);
  // Cards: the reference cords of card_cords(), as `calib export --params params.json` writes them.
  const io::CardSet cs = tyre_cards(r.parameters.apply(def.material), r.name);
  put("tyre.k", io::lsdyna_keyword(cs));
  put("tyre_abaqus.inp", io::abaqus_inp(cs));
  put("report.html", report_html(r, def, figures));
  return files;
}

CardCords card_cords(const models::MaterialSet& m) {
  const specimens::Setup setup = specimens::Setup::paper(specimens::Test::tension_x);
  const specimens::Built b = specimens::build(m, setup);
  CardCords c;
  c.volume_fraction = b.volume_fraction;
  c.cables = b.cords ? b.cords->size() : 0;
  if (c.cables > 0) c.element_length = b.cord_length / double(c.cables);
  c.source = fmt::format(
      "the tension_x specimen ({} cables in {} layers, CA {:.6g} mm^2, V_rubber {:.6g} mm^3; "
      "[KM07] section 4)",
      c.cables, setup.cord_layers, m.cord_area, b.rubber_volume);
  return c;
}

io::CardSet tyre_cards(const models::MaterialSet& m, const std::string& title) {
  const CardCords c = card_cords(m);
  io::CardSet cs;
  cs.tyre = m;
  cs.rubber_density = cs.cord_density = m.reduced_density(c.volume_fraction);
  cs.volume_fraction = c.volume_fraction;
  cs.volume_fraction_source = c.source;
  if (c.cables > 0) {
    cs.cord_element_length = c.element_length;
    cs.cord_length_source = c.source;
  }
  cs.title = title;
  return cs;
}

}  // namespace calib::fit
