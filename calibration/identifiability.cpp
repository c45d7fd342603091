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

namespace {

// Clips the segment est + t d, t in [tlo, thi], to the bounds.
void clip_line_to_box(const Box& box, const std::vector<double>& est, const double* d, double& tlo, double& thi) {
  for (std::size_t j = 0; j < box.size(); ++j) {
    if (std::abs(d[j]) < 1e-15) continue;
    double a = (box.lo[j] - est[j]) / d[j], b = (box.hi[j] - est[j]) / d[j];
    if (a > b) std::swap(a, b);
    tlo = std::max(tlo, a);
    thi = std::min(thi, b);
  }
}

// "valley: the 95% <what> is a long valley (axis ratio 14.8 >= 10); its longest axis runs along
// (+0.57 mu_s -0.82 mu_r), 1.4 long inside the bounds: ...", from r's axis ratio, identifiability
// and valley.
std::string valley_warning(const Box& box, const RegionReport& r, double ratio, const char* what) {
  const std::string dir = direction_text(box, r.valley->direction);
  // Why it fires: the region's shape (axis ratio), or a parameter the targets leave undetermined
  // (then the region may be wide in every direction, and its longest axis is still the one to show).
  std::string unid;
  for (std::size_t j = 0; j < box.size(); ++j)
    if (!r.identifiable[j]) unid += (unid.empty() ? "" : ", ") + box.names[j];
  char why[256];
  if (r.axis_ratio >= ratio)
    std::snprintf(why, sizeof why, "a long valley (axis ratio %.1f >= %.0f)", r.axis_ratio, ratio);
  else
    std::snprintf(why, sizeof why, "not elongated (axis ratio %.1f < %.0f) but too wide to identify %s",
                  r.axis_ratio, ratio, unid.c_str());
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "valley: the 95%% %s is %s; its longest axis runs along (%s), %.3g long inside the bounds: "
                "the targets constrain that combination poorly",
                what, why, dir.c_str(), r.valley->extent);
  return msg;
}

}  // namespace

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
    clip_line_to_box(box, est, d.data(), tlo, thi);  // the major axis inside the bounds
    for (std::size_t j = 0; j < n; ++j) v.direction.push_back(d[j]);
    v.extent = std::max(0.0, thi - tlo);
    r.valley = v;
    r.warnings.push_back(valley_warning(box, r, ratio, "region"));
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

bool LikelihoodRegion::inside_at(const std::vector<double>& q) const {
  // The grid runs from points.front() (the box's low corner) to points.back() (its high corner),
  // per_axis points per parameter, the first parameter fastest.
  if (points.empty() || per_axis < 2 || q.size() != points.front().size()) return false;
  const std::vector<double>& lo = points.front();
  const std::vector<double>& hi = points.back();
  std::size_t flat = 0, stride = 1;
  for (std::size_t j = 0; j < q.size(); ++j) {
    const double u = (q[j] - lo[j]) / (hi[j] - lo[j]);
    if (!(u >= -1e-9 && u <= 1.0 + 1e-9)) return false;  // (a point on the box's face counts as on it)
    const long k = std::clamp(std::lround(u * (per_axis - 1)), 0L, static_cast<long>(per_axis - 1));
    flat += static_cast<std::size_t>(k) * stride;
    stride *= static_cast<std::size_t>(per_axis);
  }
  return flat < chi2.size() && inside(chi2[flat]);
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
    // Each point stands for its grid cell: add a cell's own spread, step^2 / 12 per axis, so that a
    // region a few cells across does not read as a line (an infinite axis ratio).
    for (std::size_t j = 0; j < n; ++j) {
      const double step = (box.hi[j] - box.lo[j]) / (per_axis - 1);
      cov(j, j) += static_cast<double>(in.size()) * step * step / 12.0;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    Eigen::VectorXd ax = es.eigenvectors().col(n - 1);
    const double lmax = es.eigenvalues()[n - 1], lmin = es.eigenvalues()[0];
    L.axis_ratio = n < 2 ? 1.0 : lmin > 1e-15 * lmax ? std::sqrt(lmax / lmin) : INFINITY;
    if (ax[0] < 0) ax = -ax;
    double pmin = INFINITY, pmax = -INFINITY;
    for (const auto& q : in) pmin = std::min(pmin, q.dot(ax)), pmax = std::max(pmax, q.dot(ax));
    L.axis.assign(ax.data(), ax.data() + n);
    L.extent = pmax - pmin;
  }
  return L;
}

void report_likelihood_region(RegionReport& r, const Box& box, const LikelihoodRegion& l, const std::string& what,
                              double fraction, double ratio) {
  const std::size_t n = box.size();
  r.ellipse_interval95 = r.interval95;
  r.ellipse_axis_ratio = r.axis_ratio;
  r.ellipse_valley = r.valley;
  // The ellipse's own identifiability and valley warnings give way to the region's (below).
  std::vector<std::string> kept;
  for (auto& w : r.warnings) {
    bool ellipse_said = w.rfind("valley:", 0) == 0;
    for (std::size_t j = 0; j < n; ++j) ellipse_said = ellipse_said || w.rfind(box.names[j] + " is not identifiable", 0) == 0;
    if (!ellipse_said) kept.push_back(w);
  }
  r.warnings.swap(kept);
  const bool have_ellipse = static_cast<std::size_t>(r.eigenvalues.size()) == n;  // (no covariance: nothing to compare)
  for (std::size_t j = 0; j < n; ++j) {
    const auto e = r.interval95[j];
    const auto& li = l.interval[j];
    const double we = e.second - e.first, wl = li.second - li.first;
    char buf[512];
    const bool region_wider = wl > 1.5 * we + 1e-12 || li.first < e.first - 0.25 * we || li.second > e.second + 0.25 * we;
    const bool ellipse_wider = we > 1.5 * wl + 1e-12 || e.first < li.first - 0.25 * wl || e.second > li.second + 0.25 * wl;
    if (have_ellipse && region_wider) {
      std::snprintf(buf, sizeof buf,
                    "%s: the linearised 95%% interval [%.3g, %.3g] is narrower than the 95%% likelihood region of "
                    "%s, [%.3g, %.3g] (the response is curved or flat there): the reported interval is the "
                    "likelihood region's",
                    box.names[j].c_str(), e.first, e.second, what.c_str(), li.first, li.second);
      r.warnings.push_back(buf);
    } else if (have_ellipse && ellipse_wider) {
      std::snprintf(buf, sizeof buf,
                    "%s: the linearised 95%% interval [%.3g, %.3g] reaches beyond the 95%% likelihood region of "
                    "%s, [%.3g, %.3g] (one point's curvature extrapolated along a straight axis into parameters "
                    "the runs fit worse): the reported interval is the likelihood region's",
                    box.names[j].c_str(), e.first, e.second, what.c_str(), li.first, li.second);
      r.warnings.push_back(buf);
    }
    r.interval95[j] = li;
    const double range = box.hi[j] - box.lo[j];
    // Identifiable: narrow, and not cut by a bound (the region could go on beyond it).
    const bool narrow = wl <= fraction * range + 1e-12;
    const bool at_bound = li.first <= box.lo[j] + 1e-12 || li.second >= box.hi[j] - 1e-12;
    r.identifiable[j] = narrow && !at_bound;
    if (!narrow) {
      r.warnings.push_back(not_identifiable_warning(box.names[j], li.first, li.second, range, fraction));
    } else if (at_bound) {
      std::snprintf(buf, sizeof buf,
                    "%s is not identifiable from these targets: its 95%% interval [%.3g, %.3g] is narrow but ends "
                    "at the bound %.3g, where the region may go on: widen the bounds",
                    box.names[j].c_str(), li.first, li.second, li.first <= box.lo[j] + 1e-12 ? box.lo[j] : box.hi[j]);
      r.warnings.push_back(buf);
    }
    r.decimals[j] = supported_decimals(0.5 * wl);
  }
  r.axis_ratio = l.axis_ratio;
  r.valley.reset();
  bool any_not = false;
  for (std::size_t j = 0; j < n; ++j) any_not = any_not || !r.identifiable[j];
  if (n < 2 || l.axis.empty() || !(any_not || r.axis_ratio >= ratio)) return;
  if (r.ellipse_valley && r.ellipse_axis_ratio >= ratio) {
    // A valley at the recovered set (the ellipse's long axis) in a region whose own scatter may be
    // round: the valley curves (a banana). Its direction is the local one; its extent, the length of
    // the line through the recovered set along it that lies inside the region.
    const std::vector<double>& d = r.ellipse_valley->direction;
    double tlo = -INFINITY, thi = INFINITY;
    clip_line_to_box(box, r.estimate, d.data(), tlo, thi);
    double step = INFINITY;
    for (std::size_t j = 0; j < n; ++j) step = std::min(step, (box.hi[j] - box.lo[j]) / (l.per_axis - 1));
    const double ds = 0.25 * step;
    double inside = 0;
    std::vector<double> x(n);
    for (double t = tlo + 0.5 * ds; t < thi; t += ds) {
      for (std::size_t j = 0; j < n; ++j) x[j] = r.estimate[j] + t * d[j];
      if (l.inside_at(x)) inside += ds;
    }
    r.valley = Valley{d, inside};
    char msg[700];
    std::snprintf(msg, sizeof msg,
                  "valley: the 95%% likelihood region (%s) is a valley: at the recovered set its longest axis runs "
                  "along (%s) (local axis ratio %.1f >= %.0f; the region's own %.1f%s), %.3g of that line inside "
                  "the region: the targets constrain that combination poorly",
                  what.c_str(), direction_text(box, d).c_str(), r.ellipse_axis_ratio, ratio, r.axis_ratio,
                  r.axis_ratio < ratio ? ": the valley curves" : "", inside);
    r.warnings.push_back(msg);
    return;
  }
  r.valley = Valley{l.axis, l.extent};
  r.warnings.push_back(valley_warning(box, r, ratio, ("likelihood region (" + what + ")").c_str()));
}

}  // namespace cs::calib
