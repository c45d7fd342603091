// cargoslip calibration: the search (see search.h): the runs of a design, of surrogate rounds or
// of NLopt stages, the surrogate analysis of the runs, and the verification at the answer.
#include "calibration/search.h"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <sstream>

#include "common/error.h"

namespace cs::calib {
namespace {

std::map<std::string, double> make_params(const Box& box, const std::vector<double>& x,
                                          const std::map<std::string, double>& fixed) {
  std::map<std::string, double> p = fixed;
  for (std::size_t j = 0; j < box.size(); ++j) p[box.names[j]] = x[j];
  return p;
}

double snap(double v, double lo, double hi) {  // a lattice of 0.005 makes repeats cache hits
  double s = std::round(v / 0.005) * 0.005;
  s = std::round(s * 1e6) / 1e6;
  return std::clamp(s, lo, hi);
}

nlopt::algorithm global_alg(const CalibrationOptions& o) {
  if (o.global == "directl") return nlopt::GN_DIRECT_L;
  if (o.global == "crs2") return nlopt::GN_CRS2_LM;
  if (o.global == "isres") return nlopt::GN_ISRES;
  throw InputError("global = " + o.global + ": unknown (directl, crs2, isres, none)");
}

nlopt::algorithm local_alg(const CalibrationOptions& o) {
  if (o.local == "bobyqa") return nlopt::LN_BOBYQA;
  if (o.local == "cobyla") return nlopt::LN_COBYLA;
  if (o.local == "neldermead") return nlopt::LN_NELDERMEAD;
  throw InputError("local = " + o.local + ": unknown (bobyqa, cobyla, neldermead, none)");
}

}  // namespace

std::string calibration_origin(const CalibrationOptions& o, const Box& box, const Objective& obj) {
  std::ostringstream id;
  id.precision(17);
  id << o.method << o.global << o.local << o.seed << o.replicates;
  for (std::size_t j = 0; j < box.size(); ++j) id << box.names[j] << box.lo[j] << box.hi[j];
  for (auto& [k, v] : o.fixed) id << k << v;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k)
    id << obj.quantities[k] << obj.targets[k].value << obj.targets[k].uncertainty;
  return "calibrate:" + content_hash(id.str());
}

Calibrator::Calibrator(const MeasuredAngles& m_, Evaluator& ev_, RunDatabase& db_, const CalibrationOptions& o_,
                       Box b, Objective ob, std::string orig)
    : m(m_), ev(ev_), evs{&ev_}, labels{""}, db(db_), o(o_), box(std::move(b)), obj(std::move(ob)),
      runner(ev_, db_, RunnerOptions{o_.jobs, o_.threads, o_.budget, orig, o_.verbose, o_.from_database}),
      origin(orig) {}

Calibrator::Calibrator(const MeasuredAngles& m_, std::vector<Evaluator*> evs_, std::vector<std::string> labels_,
                       RunDatabase& db_, const CalibrationOptions& o_, Box b, Objective ob, std::string orig)
    : m(m_), ev(*evs_.at(0)), evs(evs_), labels(std::move(labels_)), db(db_), o(o_), box(std::move(b)),
      obj(std::move(ob)),
      runner(evs_, db_, RunnerOptions{o_.jobs, o_.threads, o_.budget, orig, o_.verbose, o_.from_database}),
      origin(orig) {
  if (labels.size() != evs.size()) throw std::logic_error("Calibrator: one label per evaluator");
}

EvalRecord Calibrator::labelled(const EvalRecord& r, std::size_t slot) const {
  if (slot >= labels.size() || labels[slot].empty()) return r;
  EvalRecord out = r;
  out.result.values.clear();
  out.result.not_measurable.clear();
  for (auto& [k, v] : r.result.values) out.result.values[labels[slot] + "/" + k] = v;
  for (auto& [k, v] : r.result.not_measurable) out.result.not_measurable[labels[slot] + "/" + k] = v;
  return out;
}

std::size_t Calibrator::slot_of(const EvalRecord& r) const {
  for (std::size_t s = 0; s < evs.size(); ++s)
    if (evs[s]->experiment_hash() == r.experiment_hash) return s;
  return static_cast<std::size_t>(-1);
}

std::vector<EvalRecord> Calibrator::all_records() const {
  if (evs.size() == 1) return db.records(ev.experiment_hash());
  std::vector<EvalRecord> out;
  for (std::size_t s = 0; s < evs.size(); ++s)
    for (auto& r : db.records(evs[s]->experiment_hash())) out.push_back(labelled(r, s));
  return out;
}

std::vector<std::size_t> Calibrator::active_slots() const {
  std::vector<std::size_t> s;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k)
    if (std::find(s.begin(), s.end(), obj.experiment_of(k)) == s.end()) s.push_back(obj.experiment_of(k));
  std::sort(s.begin(), s.end());
  if (s.empty()) s.push_back(0);
  return s;
}

PointSummary Calibrator::summarize_point(const std::vector<EvalRecord>& runs) const {
  if (evs.size() == 1) return summarize(runs, obj.quantities);
  PointSummary p;
  bool first = true;
  for (std::size_t s : active_slots()) {
    std::vector<std::string> qs;
    for (std::size_t k = 0; k < obj.quantities.size(); ++k)
      if (obj.experiment_of(k) == s) qs.push_back(obj.quantities[k]);
    std::vector<EvalRecord> mine;
    for (auto& r : runs)
      if (slot_of(r) == s) mine.push_back(r);
    PointSummary ps = summarize(mine, qs);
    if (first) {
      p.params = ps.params;
      p.runs = ps.runs;
      p.seeds = ps.seeds;
      first = false;
    } else {
      p.runs = std::min(p.runs, ps.runs);
    }
    if (ps.failed && !p.failed) {
      p.failed = true;
      p.reason = (labels[s].empty() ? "" : labels[s] + ": ") + ps.reason;
    }
    for (auto& [q, v] : ps.mean) p.mean[q] = v;
  }
  return p;
}

double Calibrator::run_chi2(const EvalRecord& run) const {
  if (evs.size() == 1) return obj.chi2(summarize({run}, obj.quantities));
  const std::size_t s = slot_of(run);
  std::vector<std::string> qs;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k)
    if (obj.experiment_of(k) == s) qs.push_back(obj.quantities[k]);
  const PointSummary p = summarize({run}, qs);
  if (p.failed) return std::numeric_limits<double>::infinity();
  double c = 0;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k) {
    if (obj.experiment_of(k) != s) continue;
    auto it = p.mean.find(obj.quantities[k]);
    if (it == p.mean.end()) return std::numeric_limits<double>::infinity();
    double sg = obj.sigma(k);
    if (sg <= 0) sg = 1e-9;
    const double r = (it->second - obj.targets[k].value) / sg;
    c += r * r;
  }
  return c;
}

std::vector<double> Calibrator::x_of(const std::map<std::string, double>& p) const {
  std::vector<double> x;
  for (auto& n : box.names) x.push_back(p.at(n));
  return x;
}

bool Calibrator::compatible(const EvalRecord& r) const {
  if (r.params.size() != box.size() + o.fixed.size()) return false;
  for (auto& [k, v] : o.fixed) {
    auto it = r.params.find(k);
    if (it == r.params.end() || it->second != v) return false;
  }
  for (std::size_t j = 0; j < box.size(); ++j) {
    auto it = r.params.find(box.names[j]);
    if (it == r.params.end() || it->second < box.lo[j] - 1e-12 || it->second > box.hi[j] + 1e-12) return false;
  }
  return true;
}

void Calibrator::note(const RunOutcome& ro) {
  std::string k = record_key(ro.record.experiment_hash, ro.record.params, ro.record.seed);
  if (!used_keys.insert(k).second) return;
  double c = run_chi2(labelled(ro.record, slot_of(ro.record)));
  used.push_back({ro, c});
}

std::vector<std::optional<PointSummary>> Calibrator::run_points(const std::vector<std::vector<double>>& xs,
                                                                const std::vector<std::vector<std::uint64_t>>& seeds,
                                                                int iteration) {
  std::vector<RunJob> reqs;
  std::vector<std::size_t> owner;
  const std::vector<std::size_t> slots = active_slots();
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (auto s : seeds[i])
      for (std::size_t slot : slots) {
        reqs.push_back({slot, {make_params(box, xs[i], o.fixed), s}});
        owner.push_back(i);
      }
  auto out = runner.run_jobs(reqs, iteration);
  std::vector<std::vector<EvalRecord>> per(xs.size());
  std::vector<bool> complete(xs.size(), true);
  for (std::size_t r = 0; r < out.size(); ++r) {
    if (!out[r]) {
      complete[owner[r]] = false;
      continue;
    }
    note(*out[r]);
    per[owner[r]].push_back(labelled(out[r]->record, reqs[r].slot));
  }
  std::vector<std::optional<PointSummary>> res(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!complete[i]) continue;
    PointSummary s = summarize_point(per[i]);
    double c = obj.chi2(s);
    if (c < best_chi2) {
      best_chi2 = c;
      best_x = xs[i];
    }
    res[i] = s;
  }
  return res;
}

std::vector<EvalRecord> Calibrator::usable_records(int iteration) const {
  std::vector<EvalRecord> out;
  for (auto& r : all_records())
    if (compatible(r) && (r.origin != origin || r.iteration < iteration)) out.push_back(r);
  sort_canonically(out);
  return out;
}

void Calibrator::refresh_scatter(int iteration) {  // from the runs up to this iteration
  auto recs = usable_records(iteration + 1);
  Scatter s = pooled_scatter(recs, obj.quantities);
  obj.scatter = s;
}

bool Calibrator::scatter_known() const {
  for (auto& q : obj.quantities)
    if (obj.scatter.dof_of(q) < 2) return false;
  return true;
}

Calibrator::Analysis Calibrator::analyse(const std::vector<double>& center, double h, int iteration) {
  Analysis a;
  auto recs = usable_records(iteration);
  const std::size_t n = box.size();
  for (auto& r : recs)
    if (r.result.status == EvalResult::Status::ok) a.fit_origins[r.origin]++;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k) {
    std::vector<std::vector<double>> X;
    std::vector<double> y, w;
    for (auto& r : recs) {
      if (r.result.status != EvalResult::Status::ok) continue;
      auto it = r.result.values.find(obj.quantities[k]);
      if (it == r.result.values.end() || r.result.not_measurable.count(obj.quantities[k])) continue;
      X.push_back(x_of(r.params));
      y.push_back(it->second);
    }
    if (X.size() < n + 1) return a;
    double hh = h;
    int degree = 1;
    for (int tries = 0; tries < 20; ++tries) {
      w.assign(X.size(), 1.0);
      if (hh > 0)
        for (std::size_t i = 0; i < X.size(); ++i) {
          double d2 = 0;
          for (std::size_t j = 0; j < n; ++j) {
            double du = box.to_unit(j, X[i][j]) - box.to_unit(j, center[j]);
            d2 += du * du;
          }
          w[i] = std::exp(-0.5 * d2 / (hh * hh));
        }
      double sw = 0, sw2 = 0;
      for (double v : w) sw += v, sw2 += v * v;
      double ess = sw * sw / sw2;
      degree = ess >= 2.0 * ResponseSurface::terms_for(n, 3) ? 3
               : ess >= 1.5 * ResponseSurface::terms_for(n, 2) ? 2
                                                                : 1;
      if (degree >= 2 || hh <= 0) break;
      hh *= 1.3;
    }
    a.surf.push_back(ResponseSurface::fit(box, X, y, w, degree));
  }
  InverseProblem prob;
  prob.box = box;
  for (auto& s : a.surf) prob.surfaces.push_back(&s);
  prob.measured.clear();
  for (auto& t : obj.targets) prob.measured.push_back(t.value);
  // sigma_k^2 = sigma_meas^2 + max(replicate scatter, surrogate misfit)^2 + se(p)^2, iterated
  std::vector<double> p = center;
  for (int pass = 0; pass < 2; ++pass) {
    prob.sigma.clear();
    for (std::size_t k = 0; k < obj.quantities.size(); ++k) {
      double sm = obj.targets[k].uncertainty, ss = std::max(obj.scatter.of(obj.quantities[k]), a.surf[k].rms());
      double se = a.surf[k].standard_error(p);
      prob.sigma.push_back(std::max(1e-9, std::sqrt(sm * sm + ss * ss + se * se)));
    }
    // starts: the centre and the best points of a coarse scan of the surrogate
    std::vector<std::vector<double>> starts = {center};
    std::vector<std::pair<double, std::vector<double>>> scan;
    const int per_axis = n <= 2 ? 21 : n == 3 ? 9 : 5;
    for_each_grid_index(n, per_axis, [&](const std::vector<int>& idx) {
      std::vector<double> q(n);
      for (std::size_t j = 0; j < n; ++j) q[j] = box.from_unit(j, -1.0 + 2.0 * idx[j] / (per_axis - 1));
      scan.push_back({surrogate_chi2(prob, q), q});
    });
    std::sort(scan.begin(), scan.end(), [](auto& x, auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < std::min<std::size_t>(3, scan.size()); ++i) starts.push_back(scan[i].second);
    a.sol = solve_inverse(prob, starts);
    p = a.sol.p;
  }
  a.sigma = prob.sigma;
  a.region = analyse_region(box, a.sol.p, a.sol.covariance, o.identifiable_fraction, o.valley_ratio);
  for (std::size_t k = 0; k < a.surf.size(); ++k) {
    a.pred.push_back(a.surf[k].value(a.sol.p));
    double se = a.surf[k].standard_error(a.sol.p), ss = obj.scatter.of(obj.quantities[k]);
    a.pred_sigma.push_back(std::sqrt(se * se + ss * ss));
  }
  a.ok = a.sol.covariance_ok;
  return a;
}

std::vector<std::uint64_t> Calibrator::seeds_for(int count) const {
  std::vector<std::uint64_t> s;
  for (int k = 0; k < count; ++k) s.push_back(o.seed + static_cast<std::uint64_t>(k));
  return s;
}

std::uint64_t Calibrator::next_seed(const std::vector<double>& x, int iteration) const {
  auto p = make_params(box, x, o.fixed);
  std::set<std::uint64_t> taken;
  for (auto& r : usable_records(iteration))
    if (r.params == p) taken.insert(r.seed);
  std::uint64_t s = o.seed;
  while (taken.count(s)) ++s;
  return s;
}

void Calibrator::push_history(const std::string& stage, const std::vector<double>& est, const std::vector<double>& hw) {
  history.push_back({static_cast<long>(used.size()), best_chi2, est, hw, stage});
}

std::vector<std::vector<double>> Calibrator::initial_design() const {
  const std::size_t n = box.size();
  std::vector<std::vector<double>> d;
  std::vector<double> levels = {-0.8, 0.0, 0.8};
  if (n <= 3) {
    for_each_grid_index(n, 3, [&](const std::vector<int>& idx) {
      std::vector<double> x(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = snap(box.from_unit(j, levels[idx[j]]), box.lo[j], box.hi[j]);
      d.push_back(x);
    });
    // centre first (the scatter replicates go there)
    std::stable_partition(d.begin(), d.end(), [&](auto& x) {
      for (std::size_t j = 0; j < n; ++j)
        if (std::abs(box.to_unit(j, x[j])) > 0.05) return false;
      return true;
    });
  } else {  // centre, axial points, and the 2^n corners at +-0.6
    d.push_back(std::vector<double>(n));
    for (std::size_t j = 0; j < n; ++j) d[0][j] = snap(box.from_unit(j, 0), box.lo[j], box.hi[j]);
    for (std::size_t j = 0; j < n; ++j)
      for (double u : {-0.8, 0.8}) {
        auto x = d[0];
        x[j] = snap(box.from_unit(j, u), box.lo[j], box.hi[j]);
        d.push_back(x);
      }
    for (std::size_t c = 0; c < (1u << n); ++c) {
      std::vector<double> x(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = snap(box.from_unit(j, (c >> j) & 1 ? 0.6 : -0.6), box.lo[j], box.hi[j]);
      d.push_back(x);
    }
  }
  return d;
}

void Calibrator::ensure_scatter(const std::vector<double>& x0, int iteration) {
  // decided on the other origins' runs only, so that a resumed calibration decides the same
  std::vector<EvalRecord> others;
  for (auto& r : all_records())
    if (compatible(r) && r.origin != origin) others.push_back(r);
  obj.scatter = pooled_scatter(others, obj.quantities);
  if (scatter_known() || o.scatter_seeds < 2) {
    refresh_scatter(iteration);
    return;
  }
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < o.scatter_seeds; ++i) seeds.push_back(o.seed + i);
  run_points({x0}, {seeds}, iteration);
  refresh_scatter(iteration);
}

Verification Calibrator::verify(const std::vector<double>& x_recovered, int count,
                                const std::vector<ResponseSurface>& surf) {
  Verification v;
  // On the search's 0.005 lattice (far below any interval a DEM calibration supports): an
  // optimum that moves in its last digits, as a refit's round-off moves it, still asks for
  // the same runs.
  std::vector<double> x = x_recovered;
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = snap(x[j], box.lo[j], box.hi[j]);
  v.params = make_params(box, x, o.fixed);
  std::set<std::uint64_t> taken;
  for (auto& r : all_records())
    if (r.params == v.params && !(r.origin == origin && r.iteration == kVerifyIteration)) taken.insert(r.seed);
  for (std::uint64_t s = o.seed; static_cast<int>(v.seeds.size()) < count; ++s)
    if (!taken.count(s)) v.seeds.push_back(s);
  std::vector<RunJob> reqs;
  for (auto s : v.seeds)
    for (std::size_t slot : active_slots()) reqs.push_back({slot, {v.params, s}});
  auto out = runner.run_jobs(reqs, kVerifyIteration);
  std::vector<EvalRecord> recs;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto& ro = out[i];
    if (!ro) continue;  // (the budget holds them: cannot happen)
    note(*ro);
    if (ro->record.result.status == EvalResult::Status::ok) recs.push_back(labelled(ro->record, reqs[i].slot));
    else v.failed++;
  }
  const Scatter own = pooled_scatter(recs, obj.quantities);  // the verification runs' own sd (one point)
  // The threshold of "within the replicate scatter": the search's replicate groups pooled with
  // the verification runs, one more group at one point (a handful of degrees of freedom each
  // is all a DEM campaign affords; pooling them all makes the sd the best estimate there is).
  std::vector<EvalRecord> pooled = usable_records(kVerifyIteration);
  pooled.insert(pooled.end(), recs.begin(), recs.end());
  const Scatter all = pooled_scatter(pooled, obj.quantities);
  v.all_within_scatter = v.all_consistent = !obj.quantities.empty();
  for (std::size_t k = 0; k < obj.quantities.size(); ++k) {
    VerifiedQuantity q;
    q.quantity = obj.quantities[k];
    q.target = obj.targets[k].value;
    q.target_uncertainty = obj.targets[k].uncertainty;
    q.replicate_scatter = all.dof_of(q.quantity) > 0 ? all.of(q.quantity) : obj.scatter.of(q.quantity);
    q.replicate_scatter_dof = all.dof_of(q.quantity);
    q.run_sd = q.replicate_scatter;
    q.run_sd_dof = q.replicate_scatter_dof;
    if (k < surf.size()) {
      q.surrogate_residual_sd = surf[k].rms();
      q.surrogate_residual_dof = surf[k].residual_dof();
      if (q.surrogate_residual_sd > q.run_sd) {  // as the objective's sigma: the larger
        q.run_sd = q.surrogate_residual_sd;
        q.run_sd_dof = q.surrogate_residual_dof;
      }
    }
    std::vector<double> xs;
    for (auto& r : recs) {
      auto it = r.result.values.find(q.quantity);
      if (it != r.result.values.end() && !r.result.not_measurable.count(q.quantity)) xs.push_back(it->second);
    }
    q.runs = static_cast<int>(xs.size());
    if (q.runs > 0) {
      double s = 0;
      for (double y : xs) s += y;
      q.mean = s / q.runs;
      if (own.dof_of(q.quantity) > 0) q.sd = own.of(q.quantity);
      q.deviation = q.mean - q.target;
      q.within_scatter = std::abs(q.deviation) <= q.run_sd;
      const double s2n = q.run_sd * q.run_sd / q.runs;
      const double var = q.target_uncertainty * q.target_uncertainty + s2n;
      if (var > 0) {
        q.z = q.deviation / std::sqrt(var);
        // Welch-Satterthwaite: only the scatter's part of the variance is estimated
        q.effective_dof = s2n > 0 && q.run_sd_dof > 0 ? var * var / (s2n * s2n / q.run_sd_dof) : INFINITY;
        q.z_critical = student_t_975(q.effective_dof);
        q.consistent = std::abs(q.z) <= q.z_critical;
      }
    }
    v.all_within_scatter = v.all_within_scatter && q.within_scatter;
    v.all_consistent = v.all_consistent && q.consistent;
    v.quantities.push_back(q);
  }
  return v;
}

Calibrator::Analysis Calibrator::run_surrogate() {
  const std::size_t n = box.size();
  auto design = initial_design();
  ensure_scatter(design[0], 0);  // (the scatter seeds of the centre are design runs too)
  int R = std::max(1, o.replicates);
  run_points(design, std::vector<std::vector<std::uint64_t>>(design.size(), seeds_for(R)), 0);
  refresh_scatter(0);
  push_history("design", best_x, {});
  Analysis a;
  std::vector<double> center = best_x.empty() ? design[0] : best_x;
  std::vector<double> prev;
  int settled = 0;
  for (int it = 1; it <= 50; ++it) {
    double h = it == 1 ? -1.0 : std::max(0.35, 1.2 * std::pow(0.75, it - 2));
    a = analyse(center, h, it);
    if (a.sol.p.empty()) break;
    push_history("surrogate", a.sol.p, a.region.half_width95);
    if (!prev.empty()) {
      bool still = true;
      for (std::size_t j = 0; j < n; ++j)
        if (std::abs(a.sol.p[j] - prev[j]) > 0.25 * std::max(a.region.half_width95[j], 0.01)) still = false;
      settled = still ? settled + 1 : 0;
    }
    if (settled >= 2 && it >= 4) break;
    if (!runner.budget_left()) break;
    prev = a.sol.p;
    center = a.sol.p;
    // proposals: the optimum, and +-a along each axis of the region
    std::vector<std::vector<double>> props;
    auto add = [&](std::vector<double> x) {
      for (std::size_t j = 0; j < n; ++j) x[j] = snap(x[j], box.lo[j], box.hi[j]);
      for (auto& q : props)
        if (q == x) return;
      props.push_back(x);
    };
    add(a.sol.p);
    if (a.ok) {
      for (int e = static_cast<int>(n) - 1; e >= 0; --e) {
        double L = std::sqrt(std::max(0.0, a.region.eigenvalues[e]) * a.region.chi2_quantile);
        double range = 0;
        for (std::size_t j = 0; j < n; ++j) range = std::max(range, box.hi[j] - box.lo[j]);
        L = std::clamp(0.6 * L, 0.02 * range, 0.25 * range);
        for (double sgn : {-1.0, 1.0}) {
          std::vector<double> x = a.sol.p;
          for (std::size_t j = 0; j < n; ++j) x[j] += sgn * L * a.region.eigenvectors(j, e);
          add(x);
        }
      }
    }
    std::vector<std::vector<std::uint64_t>> ps;
    for (auto& x : props) {
      if (R > 1) ps.push_back(seeds_for(R));
      else ps.push_back({next_seed(x, it)});
    }
    run_points(props, ps, it);
    refresh_scatter(it);
  }
  return a;
}

Calibrator::Analysis Calibrator::run_nlopt() {
  const std::size_t n = box.size();
  std::vector<double> x0(n);
  for (std::size_t j = 0; j < n; ++j) x0[j] = snap(box.from_unit(j, 0), box.lo[j], box.hi[j]);
  ensure_scatter(x0, 0);
  int R = std::max(1, o.replicates);
  int stage = 1;
  struct Ctx {
    Calibrator* c;
    int R;
    int* stage;
    std::string name;
  };
  auto f = [](unsigned nn, const double* x, double*, void* data) -> double {
    auto* ctx = static_cast<Ctx*>(data);
    std::vector<double> xv(x, x + nn);
    auto res = ctx->c->run_points({xv}, {ctx->c->seeds_for(ctx->R)}, *ctx->stage);
    if (!res[0]) throw nlopt::forced_stop();  // the budget is spent
    double c = ctx->c->obj.chi2(*res[0]);
    ctx->c->push_history(ctx->name, ctx->c->best_x, {});
    return std::isfinite(c) ? c : 1e6;  // a failed point: a large value (reported in the runs)
  };
  long total = o.budget < 0 ? 200 : o.budget;
  long before = runner.spent();
  std::vector<double> x = x0;
  std::vector<double> lo = box.lo, hi = box.hi;
  if (o.global != "none") {
    Ctx ctx{this, R, &stage, "global:" + o.global};
    nlopt::opt g(global_alg(o), static_cast<unsigned>(n));
    g.set_lower_bounds(lo);
    g.set_upper_bounds(hi);
    g.set_min_objective(f, &ctx);
    g.set_maxeval(100000);
    if (o.local != "none") runner.set_budget(before + static_cast<long>(0.6 * (total - before)));
    nlopt::srand(o.seed);
    if (o.global == "isres" || o.global == "crs2") g.set_population(0);
    double fv;
    try {
      g.optimize(x, fv);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    }
    if (!best_x.empty()) x = best_x;
    runner.set_budget(o.budget);
  }
  stage = 2;
  if (o.local != "none" && runner.budget_left()) {
    Ctx ctx{this, R, &stage, "local:" + o.local};
    nlopt::opt l(local_alg(o), static_cast<unsigned>(n));
    l.set_lower_bounds(lo);
    l.set_upper_bounds(hi);
    l.set_min_objective(f, &ctx);
    l.set_maxeval(100000);
    l.set_xtol_abs(1e-4);
    l.set_ftol_abs(1e-6);
    std::vector<double> step(n);
    for (std::size_t j = 0; j < n; ++j) step[j] = 0.1 * (hi[j] - lo[j]);
    l.set_initial_step(step);
    double fv;
    try {
      l.optimize(x, fv);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    }
  }
  refresh_scatter();
  Analysis a = analyse(best_x, 0.6, 1 << 30);
  return a;
}

}  // namespace cs::calib
