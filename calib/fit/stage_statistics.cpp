#include "calib/fit/stage_statistics.hpp"

#include "calib/fit/missing_value.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace calib::fit {
namespace {

// Experiment ex against its simulated curve y (nullptr: the run failed, statistics NaN).
ExperimentFit experiment_fit(const PreparedExperiment& ex, const std::vector<double>* y) {
  ExperimentFit f{ex.name, ex.x_name, ex.y_name, ex.x_file, ex.y, {}, 0, 0, 0, ex.weighting, 0};
  if (!y) {
    f.rms = f.r2 = f.cost = f.weighted_rms = kNaN;
    return f;
  }
  f.fitted = *y;
  double ss = 0, st_ = 0, mean = 0, wss = 0;
  for (double v : ex.y) mean += v / ex.y.size();
  for (std::size_t i = 0; i < ex.y.size(); ++i) {
    const double d = f.fitted[i] - ex.y[i];
    ss += d * d;
    wss += ex.w[i] * ex.w[i] * d * d;
    st_ += (ex.y[i] - mean) * (ex.y[i] - mean);
  }
  f.rms = std::sqrt(ss / ex.y.size());
  f.r2 = st_ > 0 ? 1.0 - ss / st_ : kNaN;
  f.cost = 0.5 * wss;
  f.weighted_rms = std::sqrt(wss / ex.y.size());
  return f;
}

// The impacts, whose rows the experiment views can leave out together.
bool is_impact_specimen(const std::string& specimen) {
  return specimen == "drop_hammer" || specimen == "gas_gun";
}

// Identifiability and the experiment views from the Jacobian at z, taken back to physical
// units (columns / scale).
void identifiability_at(StageResult& st, Evaluator& ev, const std::vector<double>& z) {
  Eigen::MatrixXd J;
  if (ev.stacked(z, nullptr, &J)) {
    for (int j = 0; j < ev.nfree(); ++j) J.col(j) /= ev.scale()[j];
    st.ident = analyse_identifiability(J, st.free, physical(ev, z), st.cost);
    std::vector<ExperimentRows> rows;
    long first = 0;
    for (std::size_t e = 0; e < ev.experiments(); ++e) {
      const auto& ex = ev.experiment(e);
      const long count = static_cast<long>(ex.y.size());
      rows.push_back({ex.name, first, count, is_impact_specimen(ex.specimen)});
      first += count;
    }
    st.views = experiment_views(J, rows, physical(ev, z), st.ident.sigma2,
                                static_cast<int>(J.rows() - J.cols()));
    return;
  }
  st.ident.determined = false;
  st.ident.flags.push_back(
      "Jacobian at the solution could not be computed (simulation failed at a "
      "finite-difference point)");
}

}  // namespace

void finish_stage(StageResult& st, Evaluator& ev, const std::vector<double>& z) {
  st.fits.clear();
  for (std::size_t e = 0; e < ev.experiments(); ++e)
    st.fits.push_back(experiment_fit(ev.experiment(e), ev.simulated(e, z)));
  if (ev.nfree() > 0) identifiability_at(st, ev, z);
  st.failed_points = ev.failed_points();
  st.failed_fd_points = ev.failed_fd();
  st.fd_shrinks = ev.fd_shrinks();
  st.simulations = ev.simulations();
  st.fe_steps = ev.fe_steps();
  st.volume_fraction = ev.volume_fraction();
}

}  // namespace calib::fit
