// run_fit (calibrate.hpp): the stages of a fit in order, each as
//   begin_stage      its experiments and free parameters;
//   stage_start      the definition's start (with the stage's "set") or the checkpoint's point;
//   the guard        quasi-static verdicts at the start fix the stage's points
//                    (quasi_static_guard.hpp);
//   global_start     multistart / NLopt (global_start.hpp), unless resumed past it;
//   local_fit        Levenberg-Marquardt with progress lines and a checkpoint per iteration
//                    (local_fit.hpp, checkpoint.hpp);
//   end_stage        statistics and identifiability at the solution (stage_statistics.hpp), the
//                    guard at the solution, the stage's checkpoint.
// A stage the checkpoint has completed is restored instead (restore_completed_stage).
#include "calib/fit/calibrate.hpp"

#include "calib/fit/checkpoint.hpp"
#include "calib/fit/evaluator.hpp"
#include "calib/fit/global_start.hpp"
#include "calib/fit/local_fit.hpp"
#include "calib/fit/number_text.hpp"
#include "calib/fit/quasi_static_guard.hpp"
#include "calib/fit/stage_statistics.hpp"
#include "calib/fit/stopwatch.hpp"
#include "models/prony.hpp"
#include "models/rubber_drucker.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace calib::fit {
namespace {

using nlohmann::json;

// What run_fit carries from stage to stage.
struct FitRun {
  const FitDefinition& def;
  const RunOptions& opt;
  Clock::time_point t0;
  std::filesystem::path ckpath;
  json ck;                   // the checkpoint resumed from (null without --resume)
  double wall_before = 0.0;  // wall time of the run(s) before the resume
  int ck_stage = 0;          // the checkpoint's running stage
  ParameterTable table;      // the parameters as the stages leave them
  json completed = json::array();
  int total_iterations = 0;

  double wall_s() const { return wall_before + seconds_since(t0); }
  CheckpointHead head(std::size_t stage) const {
    return {def.source, stage, completed, total_iterations, wall_s()};
  }
};

// The stage's name, experiments and free parameters (the table's free flags set for it).
StageResult begin_stage(FitRun& run, const StageDef& sd,
                        const std::vector<PreparedExperiment>& prepared) {
  StageResult st;
  st.name = sd.name;
  for (const auto& e : prepared) st.experiments.push_back(e.name);
  if (sd.free)
    for (auto& p : run.table.rows())
      p.free = std::find(sd.free->begin(), sd.free->end(), p.name) != sd.free->end();
  else
    for (auto& p : run.table.rows()) p.free = run.def.parameters.at(p.name).free;
  st.free = run.table.free_names();
  st.global_method = sd.optimizer.global.method;
  return st;
}

// A stage the checkpoint has completed: its result as recorded, the statistics recomputed at its
// solution (its runs repeated once).
StageResult restore_completed_stage(FitRun& run, std::size_t k,
                                    const std::vector<PreparedExperiment>& prepared,
                                    StageResult st) {
  const StageDef& sd = run.def.stages[k];
  const json& c = run.ck.at("completed").at(k);
  run.table.set_values(c.at("values").get<std::vector<double>>());
  st.parameters = run.table;
  st.initial_cost = c.at("initial_cost").get<double>();
  st.cost = c.at("cost").get<double>();
  st.iterations = c.at("iterations").get<int>();
  st.converged = c.at("converged").get<bool>();
  st.message = c.at("message").get<std::string>();
  st.wall_s = c.at("wall_s").get<double>();
  st.history = history_from(c.at("history"));
  std::vector<PreparedExperiment> stage_ex = prepared;
  if (c.contains("quasi_static"))
    st.quasi_static = apply_guard(sd.name, stage_ex, guard_from(c.at("quasi_static")));
  Evaluator ev(stage_ex, run.table, run.def.material, sd.optimizer, run.opt.pool);
  finish_stage(st, ev, run.table.free_scaled());
  check_solution(st, stage_ex, judge_at(ev, run.table.free_scaled()));
  st.failed_points += c.at("failed_points").get<int>();
  st.jacobian_restarts = c.value("jacobian_restarts", 0);
  run.total_iterations += st.iterations;
  run.completed.push_back(c);
  return st;
}

// Where a stage's local phase starts: the definition's start with the stage's "set", or where
// the checkpoint's running stage stood.
struct StageStart {
  double radius = 0.0;
  int it_offset = 0;  // iterations done before the resume
  bool global_done = false;
  int prior_failed = 0;  // failed points before the resume
};

StageStart stage_start(FitRun& run, const StageDef& sd, bool restored_current, StageResult& st) {
  StageStart s;
  s.radius = sd.optimizer.initial_trust_region_radius;
  if (!restored_current) {
    for (const auto& [n, v] : sd.set) run.table.at(n).value = v;
    return s;
  }
  const json& c = run.ck.at("current");
  run.table.set_values(c.at("values").get<std::vector<double>>());
  s.radius = c.at("radius").get<double>();
  s.it_offset = c.at("iterations").get<int>();
  st.history = history_from(c.at("history"));
  st.initial_cost = c.at("initial_cost").get<double>();
  s.global_done = c.at("global_done").get<bool>();
  s.prior_failed = c.at("failed_points").get<int>();
  run.total_iterations = run.ck.at("total_iterations").get<int>();
  return s;
}

// One progress line of a local iteration: cost, step, the free values, elapsed time and an upper
// bound on the time left in the stage.
std::string iteration_line(const StageDef& sd, const StageResult& st, int it,
                           const ceres::IterationSummary& s, const std::vector<double>& v,
                           double elapsed_fit, double elapsed_local) {
  const int done = std::max(s.iteration, 1);
  const double eta = elapsed_local / done * std::max(sd.optimizer.max_iterations - it, 0);
  std::ostringstream os;
  os << "[" << sd.name << "] it " << it << "  cost " << fmt_num(s.cost) << "  step "
     << fmt_num(s.step_norm) << (s.step_is_successful ? "" : " (rejected)");
  for (std::size_t j = 0; j < v.size(); ++j) os << "  " << st.free[j] << " " << fmt_num(v[j]);
  os << "  elapsed " << fmt_num(elapsed_fit) << " s  remaining <= " << fmt_num(eta) << " s\n";
  return os.str();
}

// The checkpoint's "current" object of a running stage at zc.
json current_json(const Evaluator& ev, const std::vector<double>& zc, double radius, int its,
                  const StageResult& st, int failed_points, const GuardVerdicts& verdicts) {
  return {{"values", ev.table_at(zc).values()},
          {"radius", radius},
          {"iterations", its},
          {"history", history_json(st.history)},
          {"initial_cost", st.initial_cost},
          {"global_done", true},
          {"failed_points", failed_points},
          {"quasi_static", guard_json(verdicts)}};
}

// The stage's result from the local phase's outcome, the statistics and the guard at its
// solution, and the stage's checkpoint.
void end_stage(FitRun& run, std::size_t k, const LocalOutcome& lo, Evaluator& ev,
               const std::vector<PreparedExperiment>& stage_ex, const StageStart& start,
               const GuardVerdicts& start_verdicts, bool restored_current, Clock::time_point ts,
               StageResult& st) {
  const StageDef& sd = run.def.stages[k];
  if (lo.failed && !std::isfinite(lo.cost))
    throw std::runtime_error(
        "stage '" + sd.name +
        "': the fit could not evaluate its starting point: " + ev.last_failure());
  run.table = ev.table_at(lo.z);
  st.parameters = run.table;
  if (!restored_current) st.initial_cost = lo.initial_cost;
  st.cost = lo.cost;
  st.iterations = start.it_offset + lo.iterations;
  st.converged = lo.converged;
  st.message = lo.message;
  st.jacobian_restarts = lo.jacobian_restarts;
  finish_stage(st, ev, lo.z);
  check_solution(st, stage_ex, judge_at(ev, lo.z));
  st.failed_points += start.prior_failed;
  st.wall_s = seconds_since(ts);
  run.completed.push_back(completed_stage_json(st));
  run.completed.back()["quasi_static"] = guard_json(start_verdicts);
  if (run.opt.checkpoint)
    write_stage_done_checkpoint(run.ckpath, run.head(k + 1), k + 1 == run.def.stages.size());
}

// Runs stage k (not completed by the checkpoint) into st. False: stopped by
// RunOptions::stop_after_iterations, res holds the interrupted result.
bool run_stage(FitRun& run, std::size_t k, const std::vector<PreparedExperiment>& prepared,
               StageResult& st, FitResult& res) {
  const auto ts = Clock::now();
  const StageDef& sd = run.def.stages[k];
  const RunOptions& opt = run.opt;
  const bool restored_current =
      opt.resume && static_cast<int>(k) == run.ck_stage && run.ck.contains("current");
  StageStart start = stage_start(run, sd, restored_current, st);

  // Quasi-static guard (definition.hpp): every experiment judged once at the stage's start
  // (on resume: the verdicts the stage started with, from the checkpoint), which fixes the
  // stage's point set. The probe's runs are the first evaluation's when nothing is dropped.
  std::vector<PreparedExperiment> stage_ex = prepared;
  Evaluator probe(prepared, run.table, run.def.material, sd.optimizer, opt.pool);
  const GuardVerdicts start_verdicts =
      restored_current && run.ck.at("current").contains("quasi_static")
          ? guard_from(run.ck.at("current").at("quasi_static"))
          : judge_at(probe, run.table.free_scaled());
  st.quasi_static = apply_guard(sd.name, stage_ex, start_verdicts);
  Evaluator ev = st.quasi_static.empty()
                     ? std::move(probe)
                     : Evaluator(stage_ex, run.table, run.def.material, sd.optimizer, opt.pool);
  std::vector<double> z = run.table.free_scaled();

  if (!start.global_done && sd.optimizer.global.method != "none" && ev.nfree() > 0) {
    z = global_start(ev, sd, z, st, {opt.progress, run.t0});
    start.radius = sd.optimizer.initial_trust_region_radius;
  }

  // Local phase with progress and checkpoints.
  const auto tl = Clock::now();
  bool stop = false;
  const auto on_iter = [&](const ceres::IterationSummary& s, const std::vector<double>& zc) {
    const int it = start.it_offset + s.iteration;
    if (s.iteration == 0 && start.it_offset > 0)
      return true;  // the resumed start is the checkpoint's last record
    if (s.iteration == 0 && !restored_current) st.initial_cost = s.cost;
    st.history.push_back({it, s.cost, s.step_norm, seconds_since(ts), physical(ev, zc)});
    if (s.iteration > 0) ++run.total_iterations;
    if (opt.progress)
      *opt.progress << iteration_line(sd, st, it, s, physical(ev, zc), seconds_since(run.t0),
                                      seconds_since(tl))
                    << std::flush;
    if (opt.on_progress)
      opt.on_progress(
          (static_cast<double>(k) +
           std::min(1.0, static_cast<double>(it) / std::max(sd.optimizer.max_iterations, 1))) /
          static_cast<double>(run.def.stages.size()));
    if (opt.checkpoint)
      write_running_checkpoint(
          run.ckpath, run.head(k),
          current_json(ev, zc, s.trust_region_radius, it, st,
                       start.prior_failed + ev.failed_points(), start_verdicts));
    if (opt.stop_after_iterations >= 0 && s.iteration > 0 &&
        run.total_iterations >= opt.stop_after_iterations) {
      stop = true;
      return false;
    }
    return true;
  };
  const int remaining = std::max(sd.optimizer.max_iterations - start.it_offset, 0);
  const LocalOutcome lo = local_fit(ev, z, sd.optimizer, start.radius, remaining, on_iter);
  if (stop) {
    res.interrupted = true;
    res.parameters = ev.table_at(lo.z);
    res.iterations = run.total_iterations;
    res.wall_s = run.wall_s();
    return false;
  }
  end_stage(run, k, lo, ev, stage_ex, start, start_verdicts, restored_current, ts, st);
  return true;
}

}  // namespace

DruckerVerdict drucker_verdict(const models::MaterialSet& m) {
  DruckerVerdict v;
  const auto r = models::drucker_report(models::rubber_law(m));
  v.stable = r.stable;
  for (const auto& c : r.checks)
    if (c.first_unstable_strain)
      v.unstable.push_back(std::string(models::to_string(c.mode)) +
                           (c.tension ? " tension" : " compression") + " from nominal strain " +
                           fmt_num(*c.first_unstable_strain));
  return v;
}

FitResult run_fit(const FitDefinition& def, const SpecimenRegistry& reg, const RunOptions& opt) {
  return run_fit(def, prepare_stages(def, reg), opt);  // all validation first, no simulation
}

FitResult run_fit(const FitDefinition& def,
                  const std::vector<std::vector<PreparedExperiment>>& prepared,
                  const RunOptions& opt) {
  FitRun run{def, opt, Clock::now(), {}, {}, 0.0, 0, def.parameters};
  run.ckpath = opt.output_dir.value_or(def.output_dir) / "checkpoint.json";
  if (opt.resume) {
    run.ck = read_checkpoint(run.ckpath, def);
    run.wall_before = run.ck.value("wall_s", 0.0);
    run.ck_stage = run.ck.at("stage").get<int>();
  }
  FitResult res;
  res.name = def.name;
  res.resumed = opt.resume;
  for (std::size_t k = 0; k < def.stages.size(); ++k) {
    StageResult st = begin_stage(run, def.stages[k], prepared[k]);
    if (opt.resume && static_cast<int>(k) < run.ck_stage) {
      res.stages.push_back(restore_completed_stage(run, k, prepared[k], std::move(st)));
      continue;
    }
    if (!run_stage(run, k, prepared[k], st, res)) return res;
    res.stages.push_back(std::move(st));
  }
  res.parameters = run.table;
  res.iterations = run.total_iterations;
  res.cost = res.stages.back().cost;
  res.converged = std::all_of(res.stages.begin(), res.stages.end(),
                              [](const StageResult& s) { return s.converged; });
  for (const auto& s : res.stages) res.failed_points += s.failed_points;
  const models::MaterialSet fitted = run.table.apply(def.material);
  res.drucker = drucker_verdict(fitted);
  if (fitted.prony_terms > 0) {
    res.drucker_long_term = drucker_verdict(models::long_term_material(fitted));
    res.rate_split = impact_rate_split(fitted, {4.0, 6.0, 8.0, 10.0});
  }
  res.wall_s = run.wall_s();
  return res;
}

}  // namespace calib::fit
