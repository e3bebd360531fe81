#include "calib/fit/identifiability.hpp"

#include "calib/fit/missing_value.hpp"
#include "calib/fit/number_text.hpp"
#include "calib/fit/student_t.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace calib::fit {
namespace {

// Relative singular values: at or below kUndetermined a direction the data do not fix, at or
// below kWeak one they fix poorly.
constexpr double kUndetermined = 1e-6;
constexpr double kWeak = 1e-3;

// The log scaling d r / d ln p = |p| d r / d p: the value's magnitude, 1 for a zero value.
Eigen::VectorXd log_scales(const std::vector<double>& values) {
  Eigen::VectorXd d(static_cast<Eigen::Index>(values.size()));
  for (Eigen::Index j = 0; j < d.size(); ++j)
    d(j) = std::abs(values[j]) > 1e-12 ? std::abs(values[j]) : 1.0;
  return d;
}

// The finding for right singular vector i (relative singular value rel <= kWeak): the
// ln-parameters it moves, and the product it leaves free.
std::string null_direction_flag(const Eigen::MatrixXd& V, Eigen::Index i, double rel,
                                const std::vector<std::string>& names) {
  const Eigen::Index n = V.rows();
  // Name the combination: moving ln p along v leaves the residuals unchanged, so the data fix
  // only products prod p_j^a_j with sum a_j v_j = 0. For two parameters v = (v1, v2):
  // p1 * p2^(-v1/v2); for (1, -1)/sqrt2 that is p1 * p2 (e.g. cord E * A).
  std::vector<Eigen::Index> involved;
  for (Eigen::Index j = 0; j < n; ++j)
    if (std::abs(V(j, i)) > 0.1) involved.push_back(j);
  std::string msg = std::string(rel <= kUndetermined ? "not determined" : "poorly determined") +
                    " by the data: direction (relative singular value " + fmt_num(rel) +
                    ") of ln-parameters";
  for (auto j : involved) msg += " " + names[j] + " " + fmt_num(V(j, i));
  if (involved.size() == 2) {
    const double a = -V(involved[0], i) / V(involved[1], i);
    msg += "; only " + names[involved[0]] + " * " + names[involved[1]] + "^" + fmt_num(a) +
           " is determined";
  }
  const bool EA = std::count_if(involved.begin(), involved.end(), [&](Eigen::Index j) {
                    return names[j] == "cord_E" || names[j] == "cord_area";
                  }) == 2;
  if (EA)
    msg +=
        ". Cord E and area enter quasi-static tests only as the axial stiffness E*A: fix one "
        "of them "
        "(the paper fixed E = 250 MPa, [KM07] section 4) and fit the other";
  return msg;
}

// Correlation from the untruncated pseudo-inverse shape (so an exactly degenerate pair shows
// |rho| = 1 rather than 0): (J^T J + eps I)^-1 with eps far below every kept value.
Eigen::MatrixXd correlation_of(const Eigen::MatrixXd& Jl, double smax) {
  const Eigen::Index n = Jl.cols();
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd JtJ = Jl.transpose() * Jl;
  const double eps = 1e-14 * (smax * smax + 1e-300);
  Eigen::MatrixXd C = (JtJ + eps * Eigen::MatrixXd::Identity(n, n)).inverse();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) correlation(a, b) = C(a, b) / std::sqrt(C(a, a) * C(b, b));
  return correlation;
}

// The finding for a pair (a, b) with |rho| > 0.95, with the remedy where calib knows one.
std::string correlation_flag(const Identifiability& id, Eigen::Index a, Eigen::Index b, double rho,
                             const std::vector<double>& values, double t) {
  const auto& names = id.names;
  std::string msg = "|correlation(" + names[a] + ", " + names[b] + ")| = " + fmt_num(rho) +
                    (rho > 0.99 ? " > 0.99: the data hardly separate them"
                                : " > 0.95: the data separate them only weakly");
  const double sa = id.std_error[static_cast<std::size_t>(a)],
               sb = id.std_error[static_cast<std::size_t>(b)];
  if (std::isfinite(sa) && std::isfinite(sb) && values[a] != 0.0 && values[b] != 0.0)
    msg += " (95 % intervals +-" + fmt_num(100 * t * sa / std::abs(values[a])) + " % and +-" +
           fmt_num(100 * t * sb / std::abs(values[b])) + " %)";
  const auto is = [&](const char* x, const char* y) {
    return (names[a] == x && names[b] == y) || (names[a] == y && names[b] == x);
  };
  if (is("cord_area", "cord_angle_deg") || is("cord_E", "cord_angle_deg"))
    msg +=
        ". A tension test along the tyre direction sees the cords only through their axial "
        "stiffness "
        "resolved on the load, E*A times a function of the angle, so a smaller angle trades "
        "for a smaller area; "
        "tension at another in-plane angle separates them: add a tension_x experiment cut at "
        "45 degrees "
        "(specimen setting \"specimen_angle_deg\": 45, embedded cords; "
        "fits/table1_angle_45.json)";
  return msg;
}

}  // namespace

Identifiability analyse_identifiability(const Eigen::MatrixXd& J,
                                        const std::vector<std::string>& names,
                                        const std::vector<double>& values, double cost) {
  Identifiability id;
  id.names = names;
  const Eigen::Index m = J.rows(), n = J.cols();
  // Log-scaled columns d r / d ln p = p d r / d p: the singular values then compare relative
  // changes of every parameter (use the value's magnitude; a zero value keeps unit scaling).
  const Eigen::VectorXd d = log_scales(values);
  Eigen::MatrixXd Jl = J;
  for (Eigen::Index j = 0; j < n; ++j) Jl.col(j) *= d(j);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jl, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double smax = s.size() ? s(0) : 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    id.singular_values.push_back(s(i));
    id.relative_singular.push_back(smax > 0 ? s(i) / smax : 0.0);
  }
  // Covariance sigma^2 (J^T J)^-1 in the log-scaled coordinates by SVD, truncated at the
  // not-determined directions, then mapped back: cov_p = D cov_l D, D = diag(|p|).
  id.sigma2 = m > n ? 2.0 * cost / static_cast<double>(m - n) : kNaN;
  Eigen::MatrixXd cov_l = Eigen::MatrixXd::Zero(n, n);
  std::vector<bool> undetermined(static_cast<std::size_t>(n), false);
  const Eigen::MatrixXd V = svd.matrixV();
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double rel = smax > 0 ? s(i) / smax : 0.0;
    if (rel > kUndetermined) {
      cov_l += V.col(i) * V.col(i).transpose() / (s(i) * s(i));
    } else {
      for (Eigen::Index j = 0; j < n; ++j)
        if (std::abs(V(j, i)) > 0.1) undetermined[j] = true;
    }
    if (rel <= kWeak) {
      id.determined = false;
      id.null_directions.emplace_back(V.col(i).data(), V.col(i).data() + n);
      id.flags.push_back(null_direction_flag(V, i, rel, names));
    }
  }
  id.condition = s.size() && s(s.size() - 1) > 0 ? smax / s(s.size() - 1)
                                                 : std::numeric_limits<double>::infinity();
  id.covariance = id.sigma2 * d.asDiagonal() * cov_l * d.asDiagonal();
  id.correlation = correlation_of(Jl, smax);
  const double t = student_t975(static_cast<int>(m - n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const double se = undetermined[j] ? kNaN : std::sqrt(std::max(id.covariance(j, j), 0.0));
    id.std_error.push_back(se);
    id.ci_low.push_back(values[j] - t * se);
    id.ci_high.push_back(values[j] + t * se);
    if (undetermined[j])
      for (Eigen::Index b = 0; b < n; ++b) id.covariance(j, b) = id.covariance(b, j) = kNaN;
  }
  // Pairs: |rho| > 0.99 the data hardly separate them; |rho| > 0.95 only weakly (a 5 % error of
  // one is then compensated by the other within the noise: the no-45-degree cord fit of
  // fits/table1_angle.json lands 13 % off in area at |rho(area, angle)| = 0.968). Either way the
  // pair is reported as not determined.
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const double rho = std::abs(id.correlation(a, b));
      if (!(rho > 0.95)) continue;
      id.determined = false;
      id.flags.push_back(correlation_flag(id, a, b, rho, values, t));
    }
  return id;
}

namespace {

// 95 % half-widths in % of the value and the condition number of the log-scaled rows Jl, with
// the residual variance of the whole stage (the rows left out do not change the noise).
LeftOut left_out(const std::string& label, const Eigen::MatrixXd& Jl, double sigma2, double t) {
  LeftOut lo{label, {}, std::numeric_limits<double>::infinity()};
  const Eigen::Index n = Jl.cols();
  lo.halfwidth_pct.assign(static_cast<std::size_t>(n), kNaN);
  if (Jl.rows() < n) return lo;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jl, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double smax = s.size() ? s(0) : 0.0;
  if (!(smax > 0.0)) return lo;
  if (s(n - 1) > 0.0) lo.condition = smax / s(n - 1);
  const Eigen::MatrixXd V = svd.matrixV();
  Eigen::MatrixXd cov_l = Eigen::MatrixXd::Zero(n, n);
  std::vector<bool> undetermined(static_cast<std::size_t>(n), false);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (s(i) / smax > kUndetermined) {
      cov_l += V.col(i) * V.col(i).transpose() / (s(i) * s(i));
    } else {
      for (Eigen::Index j = 0; j < n; ++j)
        if (std::abs(V(j, i)) > 0.1) undetermined[static_cast<std::size_t>(j)] = true;
    }
  }
  for (Eigen::Index j = 0; j < n; ++j)
    if (!undetermined[static_cast<std::size_t>(j)])
      lo.halfwidth_pct[static_cast<std::size_t>(j)] =
          100.0 * t * std::sqrt(std::max(sigma2 * cov_l(j, j), 0.0));
  return lo;
}

}  // namespace

ExperimentViews experiment_views(const Eigen::MatrixXd& J, const std::vector<ExperimentRows>& rows,
                                 const std::vector<double>& values, double sigma2, int dof) {
  ExperimentViews v;
  const Eigen::Index n = J.cols();
  const Eigen::VectorXd d = log_scales(values);
  Eigen::MatrixXd Jl = J;
  for (Eigen::Index j = 0; j < n; ++j) Jl.col(j) *= d(j);
  const double t = student_t975(dof);
  for (const auto& r : rows) {
    v.experiments.push_back(r.name);
    std::vector<double> col;
    for (Eigen::Index j = 0; j < n; ++j)
      col.push_back(r.count > 0 ? Jl.col(j).segment(r.first, r.count).norm() /
                                      std::sqrt(static_cast<double>(r.count))
                                : kNaN);
    v.sight.push_back(col);
  }
  // The rows of the experiments `keep` says to keep, stacked.
  const auto rows_kept = [&](const auto& keep) {
    long m = 0;
    for (std::size_t e = 0; e < rows.size(); ++e)
      if (keep(e)) m += rows[e].count;
    Eigen::MatrixXd out(m, n);
    long at = 0;
    for (std::size_t e = 0; e < rows.size(); ++e)
      if (keep(e)) {
        out.middleRows(at, rows[e].count) = Jl.middleRows(rows[e].first, rows[e].count);
        at += rows[e].count;
      }
    return out;
  };
  v.without.push_back(left_out("all", Jl, sigma2, t));
  if (rows.size() < 2) return v;
  for (std::size_t k = 0; k < rows.size(); ++k)
    v.without.push_back(left_out("without " + rows[k].name,
                                 rows_kept([&](std::size_t e) { return e != k; }), sigma2, t));
  const auto impacts =
      std::count_if(rows.begin(), rows.end(), [](const auto& r) { return r.impact; });
  if (impacts > 1 && impacts < static_cast<long>(rows.size()))
    v.without.push_back(left_out("without the impacts",
                                 rows_kept([&](std::size_t e) { return !rows[e].impact; }), sigma2,
                                 t));
  return v;
}

}  // namespace calib::fit
