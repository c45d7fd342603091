// cargoslip calibration: confidence region, identifiability and the valley warning
// (see identifiability.h).
#include "calibration/identifiability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cs::calib {

double chi2_95(std::size_t dof) {
  static const double q[] = {0, 3.841, 5.991, 7.815, 9.488, 11.070, 12.592};
  return dof < 7 ? q[dof] : dof + 1.645 * std::sqrt(2.0 * dof);  // normal approximation beyond 6
}

int supported_decimals(double h) {
  if (!(h > 0) || !std::isfinite(h)) return 1;
  int d = -static_cast<int>(std::floor(std::log10(h)));
  return std::max(0, std::min(d, 6));
}

double round_to(double x, int d) {
  double f = std::pow(10.0, d);
  return std::round(x * f) / f;
}

std::string not_identifiable_warning(const std::string& name, double lo, double hi, double range, double fraction) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s is not identifiable from these targets: its 95%% interval [%.3g, %.3g] spans %.0f%% of "
                "its bounds (threshold %.0f%%)",
                name.c_str(), lo, hi, 100.0 * (hi - lo) / range, 100.0 * fraction);
  return buf;
}

std::string direction_text(const Box& box, const std::vector<double>& d) {
  std::string dir;
  char buf[64];
  for (std::size_t j = 0; j < d.size(); ++j) {
    std::snprintf(buf, sizeof buf, "%s%+.2f %s", j ? " " : "", d[j], box.names[j].c_str());
    dir += buf;
  }
  return dir;
}

RegionReport analyse_region(const Box& box, const std::vector<double>& est, const Eigen::MatrixXd& cov,
                            double fraction, double ratio) {
  const std::size_t n = box.size();
  RegionReport r;
  r.estimate = est;
  r.chi2_quantile = chi2_95(n);
  bool ok = cov.rows() == static_cast<long>(n) && cov.allFinite();
  for (std::size_t j = 0; j < n; ++j) {
    double range = box.hi[j] - box.lo[j];
    double h = ok ? 1.96 * std::sqrt(std::max(0.0, cov(j, j))) : std::numeric_limits<double>::infinity();
    r.half_width95.push_back(h);
    double lo = std::max(box.lo[j], est[j] - h), hi = std::min(box.hi[j], est[j] + h);
    r.interval95.push_back({lo, hi});
    bool id = ok && (hi - lo) <= fraction * range && (est[j] - h) >= box.lo[j] - 1e-12 &&
              (est[j] + h) <= box.hi[j] + 1e-12;
    r.identifiable.push_back(id);
    r.decimals.push_back(supported_decimals(std::isfinite(h) ? h : range));
    if (!id) r.warnings.push_back(not_identifiable_warning(box.names[j], lo, hi, range, fraction));
  }
  if (!ok) {
    r.warnings.push_back("the covariance could not be computed: no confidence region");
    return r;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  r.eigenvalues = es.eigenvalues();
  r.eigenvectors = es.eigenvectors();
  double lmin = std::max(r.eigenvalues[0], 1e-300), lmax = r.eigenvalues[n - 1];
  r.axis_ratio = n > 1 ? std::sqrt(lmax / lmin) : 1.0;
  bool any_unid = false;
  for (bool b : r.identifiable) any_unid |= !b;
  if (n >= 2 && (r.axis_ratio >= ratio || any_unid)) {
    Valley v;
    Eigen::VectorXd d = r.eigenvectors.col(n - 1);
    // sign convention: first non-zero component positive
    for (std::size_t j = 0; j < n; ++j)
      if (std::abs(d[j]) > 1e-12) {
        if (d[j] < 0) d = -d;
        break;
      }
    double L = std::sqrt(lmax * r.chi2_quantile);  // half-length of the 95% ellipse's major axis
    double tlo = -L, thi = L;
    for (std::size_t j = 0; j < n; ++j) {  // clip the segment est + t d to the bounds
      if (std::abs(d[j]) < 1e-15) continue;
      double a = (box.lo[j] - est[j]) / d[j], b = (box.hi[j] - est[j]) / d[j];
      if (a > b) std::swap(a, b);
      tlo = std::max(tlo, a);
      thi = std::min(thi, b);
    }
    for (std::size_t j = 0; j < n; ++j) v.direction.push_back(d[j]);
    v.extent = std::max(0.0, thi - tlo);
    r.valley = v;
    const std::string dir = direction_text(box, v.direction);
    // Why it fires: the region's shape (axis ratio), or a parameter the targets leave undetermined
    // (then the region may be wide in every direction, and its longest axis is still the one to show).
    std::string unid;
    for (std::size_t j = 0; j < n; ++j)
      if (!r.identifiable[j]) unid += (unid.empty() ? "" : ", ") + box.names[j];
    char why[256];
    if (r.axis_ratio >= ratio)
      std::snprintf(why, sizeof why, "a long valley (axis ratio %.1f >= %.0f)", r.axis_ratio, ratio);
    else
      std::snprintf(why, sizeof why, "not elongated (axis ratio %.1f < %.0f) but too wide to identify %s",
                    r.axis_ratio, ratio, unid.c_str());
    char msg[512];
    std::snprintf(msg, sizeof msg,
                  "valley: the 95%% region is %s; its longest axis runs along (%s), %.3g long inside the bounds: "
                  "the targets constrain that combination poorly",
                  why, dir.c_str(), v.extent);
    r.warnings.push_back(msg);
  }
  return r;
}

bool in_region(const RegionReport& r, const Eigen::MatrixXd& cov, const std::vector<double>& q) {
  const std::size_t n = q.size();
  Eigen::VectorXd d(n);
  for (std::size_t j = 0; j < n; ++j) d[j] = q[j] - r.estimate[j];
  double m = d.dot(cov.ldlt().solve(d));
  return m <= r.chi2_quantile;
}

int likelihood_grid_points(std::size_t n) { return n == 1 ? 401 : n == 2 ? 121 : n == 3 ? 41 : 0; }

std::optional<LikelihoodRegion> likelihood_region(const Box& box,
                                                  const std::function<double(const std::vector<double>&)>& chi2,
                                                  const std::vector<double>& best, double inflation, int per_axis) {
  const std::size_t n = box.size();
  if (per_axis <= 0) per_axis = likelihood_grid_points(n);
  if (n == 0 || per_axis < 2) return std::nullopt;
  LikelihoodRegion L;
  L.per_axis = per_axis;
  for_each_grid_index(n, per_axis, [&](const std::vector<int>& idx) {  // first parameter fastest
    std::vector<double> q(n);
    for (std::size_t j = 0; j < n; ++j) q[j] = box.lo[j] + (box.hi[j] - box.lo[j]) * idx[j] / (per_axis - 1);
    L.chi2.push_back(chi2(q));
    L.points.push_back(q);
  });
  L.chi2_min = std::min(*std::min_element(L.chi2.begin(), L.chi2.end()), chi2(best));
  L.threshold = L.chi2_min + std::max(1.0, inflation) * chi2_95(n);
  std::vector<Eigen::Map<const Eigen::VectorXd>> in;  // the inside points, in grid order
  for (std::size_t i = 0; i < L.points.size(); ++i)
    if (L.inside(L.chi2[i])) in.emplace_back(L.points[i].data(), n);
  if (in.empty()) return std::nullopt;
  L.interval.assign(n, {INFINITY, -INFINITY});
  for (const auto& q : in)
    for (std::size_t j = 0; j < n; ++j) {
      const double half = 0.5 * (box.hi[j] - box.lo[j]) / (per_axis - 1);  // half a grid step
      L.interval[j].first = std::min(L.interval[j].first, std::max(box.lo[j], q[j] - half));
      L.interval[j].second = std::max(L.interval[j].second, std::min(box.hi[j], q[j] + half));
    }
  if (in.size() > 1) {  // principal axis of the inside points (in parameter units), the length along it
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    for (const auto& q : in) mean += q;
    mean /= static_cast<double>(in.size());
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
    for (const auto& q : in) cov += (q - mean) * (q - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    Eigen::VectorXd ax = es.eigenvectors().col(n - 1);
    if (ax[0] < 0) ax = -ax;
    double pmin = INFINITY, pmax = -INFINITY;
    for (const auto& q : in) pmin = std::min(pmin, q.dot(ax)), pmax = std::max(pmax, q.dot(ax));
    L.axis.assign(ax.data(), ax.data() + n);
    L.extent = pmax - pmin;
  }
  return L;
}

void widen_by_likelihood_region(RegionReport& r, const Box& box, const LikelihoodRegion& l, const std::string& what,
                                double fraction) {
  const std::size_t n = box.size();
  for (std::size_t j = 0; j < n; ++j) {
    auto& e = r.interval95[j];
    const auto& li = l.interval[j];
    const double we = e.second - e.first, wl = li.second - li.first;
    if (wl > 1.5 * we + 1e-12 || li.first < e.first - 0.25 * we || li.second > e.second + 0.25 * we) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "%s: the linearised 95%% interval [%.3g, %.3g] is narrower than the 95%% likelihood region of "
                    "%s, [%.3g, %.3g] (the response is curved or flat there): the reported interval is their union",
                    box.names[j].c_str(), e.first, e.second, what.c_str(), li.first, li.second);
      r.warnings.push_back(buf);
    }
    e = {std::min(e.first, li.first), std::max(e.second, li.second)};
    const double range = box.hi[j] - box.lo[j];
    const bool was = r.identifiable[j];
    r.identifiable[j] = was && (e.second - e.first) <= fraction * range + 1e-12;
    if (was && !r.identifiable[j])
      r.warnings.push_back(not_identifiable_warning(box.names[j], e.first, e.second, range, fraction));
    r.decimals[j] = std::min(r.decimals[j], supported_decimals(0.5 * (e.second - e.first)));
  }
  bool any_not = false;
  for (std::size_t j = 0; j < n; ++j) any_not = any_not || !r.identifiable[j];
  if (n >= 2 && any_not && !r.valley && !l.axis.empty()) {
    r.valley = Valley{l.axis, l.extent};
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", l.extent);
    r.warnings.push_back("valley: the 95% likelihood region is too wide to identify every parameter; its "
                         "longest axis runs along (" + direction_text(box, l.axis) + "), " + buf +
                         " long inside the bounds");
  }
}

}  // namespace cs::calib
