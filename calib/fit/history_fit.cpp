#include "calib/fit/history_fit.hpp"

#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"
#include "models/viscoelastic_point.hpp"
#include "models/yeoh.hpp"

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace calib::fit {
namespace {

using models::MaterialSet;

// The values a law and its Prony series are built from, at scalar T (double or ceres::Jet).
template <class T> struct LawValues {
  T A1, A2, C20, C30, nu;
  models::PronySeries<T> prony;
};

template <class T> LawValues<T> law_values(const MaterialSet& m) {
  const auto p = models::prony_series(m);
  LawValues<T> v{T(m.A1), T(m.A2), T(m.C20), T(m.C30), T(m.nu), {}};
  v.prony.n = p.n;
  for (int i = 0; i < p.n; ++i) {
    v.prony.g[i] = T(p.g[i]);
    v.prony.tau[i] = T(p.tau[i]);
  }
  return v;
}

// Writes `value` into the field a parameter row sets (LawParameter::field).
template <class T> void set_field(LawValues<T>& v, double MaterialSet::*field, const T& value) {
  if (field == &MaterialSet::A1) v.A1 = value;
  if (field == &MaterialSet::A2) v.A2 = value;
  if (field == &MaterialSet::C20) v.C20 = value;
  if (field == &MaterialSet::C30) v.C30 = value;
  if (field == &MaterialSet::nu) v.nu = value;
  for (int i = 0; i < models::kMaxPronyTerms; ++i) {
    if (field == models::kPronyParameters[i].field) v.prony.g[i] = value;
    if (field == models::kPronyParameters[models::kMaxPronyTerms + i].field) v.prony.tau[i] = value;
  }
}

// Nominal stress over the curve's history. The laws are named here rather than dispatched
// through rubber_law(): that factory builds double laws from a MaterialSet, and the Jet
// constants come from the optimiser.
template <class T>
std::vector<T> predict(const HistoryCurve& c, models::RubberForm form, const LawValues<T>& v,
                       int substeps) {
  if (form == models::RubberForm::split) {
    const auto law = models::MooneyRivlinSplit<T>::from_nu(v.A1, v.A2, v.nu);
    return models::viscoelastic_incompressible(models::Mode::uniaxial, law, v.prony, c.time_ms,
                                               c.stretch, substeps);
  }
  if (form == models::rubber_form_of<models::Yeoh<double>>()) {
    const auto law = models::Yeoh<T>::from_nu(v.A1, v.C20, v.C30, v.nu);
    return models::viscoelastic_incompressible(models::Mode::uniaxial, law, v.prony, c.time_ms,
                                               c.stretch, substeps);
  }
  throw std::invalid_argument(std::string("material-point history fit: form \"") +
                              models::to_string(form) +
                              "\" has no isochoric/volumetric split (use \"split\" or \"yeoh\")");
}

// A free row: where its value goes and how z maps to it.
struct FreeRow {
  std::string name;
  double MaterialSet::*field = nullptr;
  bool log = false;  // z = ln(value); else z = value / scale
  double scale = 1.0;
};

std::vector<FreeRow> free_rows(const ParameterTable& table, models::RubberForm form) {
  std::vector<FreeRow> rows;
  std::vector<models::LawParameter> known = models::rubber_parameters(form);
  for (const auto& p : models::kPronyParameters) known.push_back(p);
  for (const auto& p : table.rows()) {
    if (!p.free) continue;
    const auto it = std::find_if(known.begin(), known.end(),
                                 [&](const models::LawParameter& k) { return p.name == k.name; });
    if (it == known.end() || p.name == "nu")
      throw std::invalid_argument(
          "parameter '" + p.name +
          "': a material-point history fit frees the law's constants and the Prony terms only "
          "(nu does not enter the incompressible point)");
    const bool log = p.name.rfind("prony_tau", 0) == 0;
    if (log && !(p.lower > 0.0))
      throw std::invalid_argument("parameter '" + p.name +
                                  "': the fit works on ln(tau); its lower bound must be > 0");
    rows.push_back({p.name, it->field, log, p.scale});
  }
  if (rows.empty()) throw std::invalid_argument("no free parameters to fit");
  return rows;
}

double to_z(const FreeRow& r, double value) { return r.log ? std::log(value) : value / r.scale; }
template <class T> T from_z(const FreeRow& r, const T& z) {
  using std::exp;
  return r.log ? exp(z) : z * T(r.scale);
}

// One curve's residuals; the parameter block is the free rows' z.
struct CurveResidual {
  const HistoryCurve* curve;
  const MaterialSet* base;
  const std::vector<FreeRow>* rows;
  int substeps;

  template <class T> bool operator()(T const* const* z, T* residual) const {
    LawValues<T> v = law_values<T>(*base);
    for (std::size_t j = 0; j < rows->size(); ++j)
      set_field(v, (*rows)[j].field, from_z((*rows)[j], z[0][j]));
    const std::vector<T> P = predict(*curve, base->form, v, substeps);
    const double s = curve->weight / curve->norm;
    for (std::size_t k = 0; k < curve->fitted_points(); ++k) {
      residual[k] = (P[k] - T(curve->stress[k])) * T(s);
      using std::isfinite;
      if (!isfinite(residual[k])) return false;
    }
    return true;
  }
};

// One progress line per iteration: iteration, cost, step norm, elapsed time.
class ProgressLine : public ceres::IterationCallback {
 public:
  explicit ProgressLine(std::ostream& os) : os_(os) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    os_ << "fit-curve: iteration " << s.iteration << "  cost " << s.cost << "  |step| "
        << s.step_norm << "  " << s.cumulative_time_in_seconds << " s" << std::endl;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::ostream& os_;
};

constexpr int kJetStride = 12;  // all free rows of a Yeoh + 4-term fit (3 + 8) in one pass

}  // namespace

std::vector<double> predict_history(const HistoryCurve& curve, const MaterialSet& m, int substeps) {
  return predict(curve, m.form, law_values<double>(m), substeps);
}

CurveStatistics curve_statistics(const HistoryCurve& c, const std::vector<double>& p) {
  CurveStatistics s;
  const std::size_t n = c.fitted_points();
  double mean = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += c.stress[k];
  mean /= static_cast<double>(n);
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = p[k] - c.stress[k];
    ss_res += e * e;
    ss_tot += (c.stress[k] - mean) * (c.stress[k] - mean);
    if (std::abs(e) > s.max_abs) s.max_abs = std::abs(e), s.max_at = k;
  }
  s.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  s.rms = std::sqrt(ss_res / static_cast<double>(n));
  return s;
}

HistoryFitResult fit_histories(const std::vector<HistoryCurve>& curves, const MaterialSet& base,
                               const ParameterTable& start, const HistoryFitOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (curves.empty()) throw std::invalid_argument("no curves to fit");
  if (const auto e = models::prony_error(start.apply(base)))
    throw std::invalid_argument("start values: " + *e);
  start.validate();
  const std::vector<FreeRow> rows = free_rows(start, base.form);
  const MaterialSet fixed = start.apply(base);

  std::vector<double> z;
  for (const auto& r : rows) z.push_back(to_z(r, start.at(r.name).value));
  ceres::Problem problem;
  for (const auto& c : curves) {
    if (c.time_ms.size() < 2 || c.stretch.size() != c.time_ms.size() ||
        c.stress.size() != c.time_ms.size())
      throw std::invalid_argument(c.label +
                                  ": time, stretch and stress differ in length or have "
                                  "fewer than 2 points");
    auto f = std::make_unique<CurveResidual>(CurveResidual{&c, &fixed, &rows, o.substeps});
    // Ceres 2.1 takes ownership through raw pointers: release() hands it over explicitly.
    auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<CurveResidual, kJetStride>>(
        f.release());
    cost->AddParameterBlock(static_cast<int>(z.size()));
    if (c.fitted_points() == 0) throw std::invalid_argument(c.label + ": no point to fit");
    cost->SetNumResiduals(static_cast<int>(c.fitted_points()));
    problem.AddResidualBlock(cost.release(), nullptr, z.data());
  }
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const Parameter& p = start.at(rows[j].name);
    const int k = static_cast<int>(j);
    if (p.lower > -1e299) problem.SetParameterLowerBound(z.data(), k, to_z(rows[j], p.lower));
    if (p.upper < 1e299) problem.SetParameterUpperBound(z.data(), k, to_z(rows[j], p.upper));
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.num_threads = o.threads;
  ProgressLine progress(o.progress ? *o.progress : std::cerr);
  if (o.progress) so.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  HistoryFitResult r;
  r.table = start;
  for (std::size_t j = 0; j < rows.size(); ++j)
    r.table.at(rows[j].name).value = from_z(rows[j], z[j]);
  r.material = r.table.apply(base);
  r.initial_cost = summary.initial_cost;
  r.cost = summary.final_cost;
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.message = summary.message;
  for (const auto& c : curves) {
    r.predicted.push_back(predict_history(c, r.material, o.substeps));
    r.stats.push_back(curve_statistics(c, r.predicted.back()));
    r.residuals += c.fitted_points();
    const std::vector<double> fine = predict_history(c, r.material, 4 * o.substeps);
    const double peak = *std::max_element(c.stress.begin(), c.stress.end());
    for (std::size_t k = 0; k < fine.size(); ++k)
      r.substep_change =
          std::max(r.substep_change, std::abs(fine[k] - r.predicted.back()[k]) / peak);
  }

  // The Jacobian at the solution, in physical units: dr/dp = dr/dz dz/dp with dz/dp = 1/scale,
  // or 1/value for the ln(tau) rows.
  double cost = 0.0;
  ceres::CRSMatrix crs;
  problem.Evaluate(ceres::Problem::EvaluateOptions{}, &cost, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  std::vector<std::string> names;
  std::vector<double> values;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const double v = r.table.at(rows[j].name).value;
    J.col(static_cast<Eigen::Index>(j)) /= rows[j].log ? v : rows[j].scale;
    names.push_back(rows[j].name);
    values.push_back(v);
    const Parameter& p = start.at(rows[j].name);
    // Within 1e-9 of the bound's z: the projected trust region puts it exactly there.
    const double zj = z[j];
    r.at_bound.push_back((p.lower > -1e299 && std::abs(zj - to_z(rows[j], p.lower)) < 1e-9) ||
                         (p.upper < 1e299 && std::abs(zj - to_z(rows[j], p.upper)) < 1e-9));
  }
  r.ident = analyse_identifiability(J, names, values, cost);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace calib::fit
