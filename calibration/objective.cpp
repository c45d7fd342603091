// cargoslip calibration: weighted residuals and pooled replicate scatter (see objective.h).
#include "calibration/objective.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace cs::calib {

Scatter pooled_scatter(const std::vector<EvalRecord>& given, const std::vector<std::string>& quantities) {
  std::vector<EvalRecord> recs = given;  // (summed in an order that does not depend on the database's)
  sort_canonically(recs);
  std::map<std::string, std::vector<const EvalRecord*>> groups;
  for (auto& r : recs)
    if (r.result.status == EvalResult::Status::ok) groups[record_key(r.experiment_hash, r.params, 0)].push_back(&r);
  Scatter s;
  for (auto& q : quantities) {
    double ss = 0;
    int dof = 0;
    for (auto& [k, g] : groups) {
      std::vector<double> x;
      for (auto* r : g) {
        auto it = r->result.values.find(q);
        if (it != r->result.values.end() && std::isfinite(it->second)) x.push_back(it->second);
      }
      if (x.size() < 2) continue;
      double m = 0;
      for (double v : x) m += v;
      m /= x.size();
      for (double v : x) ss += (v - m) * (v - m);
      dof += static_cast<int>(x.size()) - 1;
    }
    s.dof[q] = dof;
    s.sd[q] = dof > 0 ? std::sqrt(ss / dof) : 0.0;
  }
  return s;
}

double student_t_975(double nu) {
  constexpr double z = 1.959963984540054;
  if (!(nu > 0)) return std::numeric_limits<double>::infinity();
  if (std::isinf(nu)) return z;
  static const double t[31] = {0,      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646,
                               2.3060, 2.2622,  2.2281, 2.2010, 2.1788, 2.1604, 2.1448, 2.1314,
                               2.1199, 2.1098,  2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687,
                               2.0639, 2.0595,  2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (nu < 1) return t[1] / nu;  // (rising steeply below one dof; an upper bound is all that is needed)
  if (nu <= 30) {
    const int lo = static_cast<int>(std::floor(nu));
    if (lo >= 30) return t[30];
    const double a = (1 / nu - 1.0 / (lo + 1)) / (1.0 / lo - 1.0 / (lo + 1));  // linear in 1/nu
    return a * t[lo] + (1 - a) * t[lo + 1];
  }
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * nu) + (5 * z5 + 16 * z3 + 3 * z) / (96 * nu * nu) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * nu * nu * nu);
}

PointSummary summarize(const std::vector<EvalRecord>& runs, const std::vector<std::string>& quantities) {
  PointSummary p;
  if (runs.empty()) {
    p.failed = true;
    p.reason = "no runs";
    return p;
  }
  p.params = runs.front().params;
  for (auto& r : runs) {
    p.seeds.push_back(r.seed);
    if (r.result.status != EvalResult::Status::ok) {
      p.failed = true;
      p.reason = "run failed: " + r.result.message;
      continue;
    }
    for (auto& q : quantities) {
      auto nm = r.result.not_measurable.find(q);
      auto it = r.result.values.find(q);
      if (nm != r.result.not_measurable.end()) {
        p.failed = true;
        p.reason = q + ": not measurable: " + nm->second;
      } else if (it == r.result.values.end() || !std::isfinite(it->second)) {
        p.failed = true;
        p.reason = q + ": not reported by the run";
      } else {
        p.mean[q] += it->second;
      }
    }
    p.runs++;
  }
  if (!p.failed)
    for (auto& [q, v] : p.mean) v /= p.runs;
  return p;
}

double Objective::sigma(std::size_t k) const {
  double sm = targets[k].uncertainty, ss = scatter.of(quantities[k]);
  return std::sqrt(sm * sm + ss * ss);
}

std::optional<std::vector<double>> Objective::residuals(const PointSummary& p) const {
  if (p.failed) return std::nullopt;
  std::vector<double> r;
  for (std::size_t k = 0; k < quantities.size(); ++k) {
    auto it = p.mean.find(quantities[k]);
    if (it == p.mean.end()) return std::nullopt;
    double s = sigma(k);
    if (s <= 0) s = 1e-9;  // an exact target and a noise-free model: keep it finite
    r.push_back((it->second - targets[k].value) / s);
  }
  return r;
}

double Objective::chi2(const PointSummary& p) const {
  auto r = residuals(p);
  if (!r) return std::numeric_limits<double>::infinity();
  double c = 0;
  for (double x : *r) c += x * x;
  return c;
}

Objective make_objective(const MeasuredAngles& m, const std::vector<std::string>& targets, Scatter scatter) {
  Objective o;
  o.scatter = std::move(scatter);
  std::vector<std::string> names = targets;
  // (a rig's quantities unless the file is known to be of another kind, the tilting box's)
  const auto& kq = m.kind.empty() || m.kind == "rig" ? known_quantities() : quantities_of_kind(m.kind);
  if (names.empty())
    for (auto& q : kq)
      if (m.targets.count(q)) names.push_back(q);
  for (auto& n : names) {
    if (kq == known_quantities())
      require(std::find(kq.begin(), kq.end(), n) != kq.end(), "targets", n,
              "unknown quantity (alpha1, alpha2, beta1, beta2, middle_mass_kg, discharge_time_s, settled_left_deg, "
              "settled_right_deg)");
    else
      require(std::find(kq.begin(), kq.end(), n) != kq.end(), "targets", n,
              "unknown quantity of a " + m.kind + " experiment");
    require(m.targets.count(n) > 0, "targets", n, "not given in the measured file");
    require(std::find(o.quantities.begin(), o.quantities.end(), n) == o.quantities.end(), "targets", n,
            "named twice");
    o.quantities.push_back(n);
    o.targets.push_back(m.targets.at(n));
  }
  require(!o.quantities.empty(), "targets", "(none)", "at least one target is needed");
  return o;
}

}  // namespace cs::calib
