// cargoslip calibration: confidence region, identifiability and the valley warning
// (see identifiability.h).
#include "calibration/identifiability.h"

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

}  // namespace cs::calib
