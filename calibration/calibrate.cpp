// cargoslip calibration: the driver (see calibrate.h): design, surrogate rounds or NLopt stages,
// the final confidence region and identifiability.
#include "calibration/calibrate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>
#include <set>
#include <sstream>

#include "common/error.h"

namespace cs::calib {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

struct Calibrator {
  const MeasuredAngles& m;
  Evaluator& ev;
  RunDatabase& db;
  const CalibrationOptions& o;
  Box box;
  Objective obj;
  Runner runner;
  std::string origin;
  std::vector<UsedRun> used;
  std::set<std::string> used_keys;
  std::vector<HistoryPoint> history;
  double best_chi2 = kInf;
  std::vector<double> best_x;

  Calibrator(const MeasuredAngles& m_, Evaluator& ev_, RunDatabase& db_, const CalibrationOptions& o_, Box b,
             Objective ob, std::string orig)
      : m(m_), ev(ev_), db(db_), o(o_), box(std::move(b)), obj(std::move(ob)),
        runner(ev_, db_, RunnerOptions{o_.jobs, o_.threads, o_.budget, orig, o_.verbose, o_.from_database}),
        origin(orig) {}

  std::vector<double> x_of(const std::map<std::string, double>& p) const {
    std::vector<double> x;
    for (auto& n : box.names) x.push_back(p.at(n));
    return x;
  }

  // Does a database record belong to this calibration's parameter space?
  bool compatible(const EvalRecord& r) const {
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

  void note(const RunOutcome& ro) {
    std::string k = record_key(ro.record.experiment_hash, ro.record.params, ro.record.seed);
    if (!used_keys.insert(k).second) return;
    PointSummary s = summarize({ro.record}, obj.quantities);
    double c = obj.chi2(s);
    used.push_back({ro, c});
  }

  // Runs the points (each with its seeds) and returns, per point, the summary (nullopt where the
  // budget ran out).
  std::vector<std::optional<PointSummary>> run_points(const std::vector<std::vector<double>>& xs,
                                                      const std::vector<std::vector<std::uint64_t>>& seeds,
                                                      int iteration) {
    std::vector<EvalRequest> reqs;
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < xs.size(); ++i)
      for (auto s : seeds[i]) {
        reqs.push_back({make_params(box, xs[i], o.fixed), s});
        owner.push_back(i);
      }
    auto out = runner.run(reqs, iteration);
    std::vector<std::vector<EvalRecord>> per(xs.size());
    std::vector<bool> complete(xs.size(), true);
    for (std::size_t r = 0; r < out.size(); ++r) {
      if (!out[r]) {
        complete[owner[r]] = false;
        continue;
      }
      note(*out[r]);
      per[owner[r]].push_back(out[r]->record);
    }
    std::vector<std::optional<PointSummary>> res(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!complete[i]) continue;
      PointSummary s = summarize(per[i], obj.quantities);
      double c = obj.chi2(s);
      if (c < best_chi2) {
        best_chi2 = c;
        best_x = xs[i];
      }
      res[i] = s;
    }
    return res;
  }

  // The runs a fit at this iteration may use, in canonical order: with K runs at a time the
  // database holds them in the order they finished, and a fit must not depend on that.
  std::vector<EvalRecord> usable_records(int iteration) const {
    std::vector<EvalRecord> out;
    for (auto& r : db.records(ev.experiment_hash()))
      if (compatible(r) && (r.origin != origin || r.iteration < iteration)) out.push_back(r);
    sort_canonically(out);
    return out;
  }

  void refresh_scatter(int iteration = 1 << 29) {  // from the runs up to this iteration
    auto recs = usable_records(iteration + 1);
    Scatter s = pooled_scatter(recs, obj.quantities);
    obj.scatter = s;
  }

  bool scatter_known() const {
    for (auto& q : obj.quantities)
      if (obj.scatter.dof_of(q) < 2) return false;
    return true;
  }

  // Surrogate fit around `center` (bandwidth h in unit coordinates; <= 0: global), solve, region.
  struct Analysis {
    std::vector<ResponseSurface> surf;
    InverseSolution sol;
    RegionReport region;
    std::vector<double> pred, pred_sigma;
    std::map<std::string, long> fit_origins;  // successful runs the surrogate was fitted to, per origin
    std::vector<double> sigma;                 // the inverse problem's sigma per target
    bool ok = false;
  };
  Analysis analyse(const std::vector<double>& center, double h, int iteration) {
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

  // The seeds of a point's replicates: the search's first `count` seeds, the same at every point
  // (a point met again, or one the grid or another calibration ran, is a database hit).
  std::vector<std::uint64_t> seeds_for(int count) const {
    std::vector<std::uint64_t> s;
    for (int k = 0; k < count; ++k) s.push_back(o.seed + static_cast<std::uint64_t>(k));
    return s;
  }

  // For the surrogate: the next seed not yet run at this point (a repeat becomes a replicate),
  // counting only the runs visible at this iteration, so a resumed calibration replays exactly.
  std::uint64_t next_seed(const std::vector<double>& x, int iteration) const {
    auto p = make_params(box, x, o.fixed);
    std::set<std::uint64_t> taken;
    for (auto& r : usable_records(iteration))
      if (r.params == p) taken.insert(r.seed);
    std::uint64_t s = o.seed;
    while (taken.count(s)) ++s;
    return s;
  }

  void push_history(const std::string& stage, const std::vector<double>& est, const std::vector<double>& hw) {
    history.push_back({static_cast<long>(used.size()), best_chi2, est, hw, stage});
  }

  std::vector<std::vector<double>> initial_design() const {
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

  void ensure_scatter(const std::vector<double>& x0, int iteration) {
    // decided on the other origins' runs only, so that a resumed calibration decides the same
    std::vector<EvalRecord> others;
    for (auto& r : db.records(ev.experiment_hash()))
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

  // DEM runs at the recovered set x with `count` seeds the search did not use there (the first
  // free ones from o.seed up, the verification runs of an earlier attempt of this calibration not
  // counting as used, so that a resumed one asks for the same runs and finds them). Recorded under
  // kVerifyIteration, which no search iteration reaches: a replayed search never sees them.
  static constexpr int kVerifyIteration = std::numeric_limits<int>::max();
  // surf: the final analysis' response surfaces, one per quantity (their residual sd enters one
  // run's sd as it does the objective's sigma).
  Verification verify(const std::vector<double>& x_recovered, int count, const std::vector<ResponseSurface>& surf) {
    Verification v;
    // On the search's 0.005 lattice (far below any interval a DEM calibration supports): an
    // optimum that moves in its last digits, as a refit's round-off moves it, still asks for
    // the same runs.
    std::vector<double> x = x_recovered;
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = snap(x[j], box.lo[j], box.hi[j]);
    v.params = make_params(box, x, o.fixed);
    std::set<std::uint64_t> taken;
    for (auto& r : db.records(ev.experiment_hash()))
      if (r.params == v.params && !(r.origin == origin && r.iteration == kVerifyIteration)) taken.insert(r.seed);
    for (std::uint64_t s = o.seed; static_cast<int>(v.seeds.size()) < count; ++s)
      if (!taken.count(s)) v.seeds.push_back(s);
    std::vector<EvalRequest> reqs;
    for (auto s : v.seeds) reqs.push_back({v.params, s});
    auto out = runner.run(reqs, kVerifyIteration);
    std::vector<EvalRecord> recs;
    for (auto& ro : out) {
      if (!ro) continue;  // (the budget holds them: cannot happen)
      note(*ro);
      if (ro->record.result.status == EvalResult::Status::ok) recs.push_back(ro->record);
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

  Analysis run_surrogate() {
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

  nlopt::algorithm global_alg() const {
    if (o.global == "directl") return nlopt::GN_DIRECT_L;
    if (o.global == "crs2") return nlopt::GN_CRS2_LM;
    if (o.global == "isres") return nlopt::GN_ISRES;
    throw InputError("global = " + o.global + ": unknown (directl, crs2, isres, none)");
  }
  nlopt::algorithm local_alg() const {
    if (o.local == "bobyqa") return nlopt::LN_BOBYQA;
    if (o.local == "cobyla") return nlopt::LN_COBYLA;
    if (o.local == "neldermead") return nlopt::LN_NELDERMEAD;
    throw InputError("local = " + o.local + ": unknown (bobyqa, cobyla, neldermead, none)");
  }

  Analysis run_nlopt() {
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
      nlopt::opt g(global_alg(), static_cast<unsigned>(n));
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
      nlopt::opt l(local_alg(), static_cast<unsigned>(n));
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
};

}  // namespace

std::pair<double, double> default_bounds(const std::string& name) {
  if (name == "mu_s" || name == "mu_r" || name == "wall_friction") return {0.05, 1.2};
  if (name == "restitution") return {0.05, 0.95};
  return {0.0, 1.0};
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::map<std::string, std::pair<double, double>> parse_bounds(const std::string& spec) {
  std::map<std::string, std::pair<double, double>> b;
  for (auto& item : split_list(spec)) {
    auto eq = item.find('='), col = item.find(':');
    require(eq != std::string::npos && col != std::string::npos && col > eq, "bounds", item,
            "expected name=min:max");
    std::string name = item.substr(0, eq);
    double lo, hi;
    try {
      lo = std::stod(item.substr(eq + 1, col - eq - 1));
      hi = std::stod(item.substr(col + 1));
    } catch (...) {
      throw InputError("bounds = " + item + ": min and max must be numbers");
    }
    require(lo < hi, "bounds " + name, item.substr(eq + 1), "min must be smaller than max");
    require(lo >= 0, "bounds " + name, item.substr(eq + 1), "parameters are non-negative");
    b[name] = {lo, hi};
  }
  return b;
}

void check_verify_budget(long budget, int verify) {
  require(verify >= 0, "verify", verify, "must be >= 0");
  require(budget < 0 || budget > verify, "budget", budget,
          "must exceed --verify = " + std::to_string(verify) + " (the verification runs come out of the budget)");
}

CalibrationResult calibrate(const MeasuredAngles& m, Evaluator& ev, RunDatabase& db, const CalibrationOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  auto names = ev.parameter_names();
  auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  require(!o.free.empty(), "free", "(none)", "at least one free parameter");
  Box box;
  for (auto& n : o.free) {
    std::string list;
    for (auto& k : names) list += (list.empty() ? "" : ", ") + k;
    require(known(n), "free", n, "unknown parameter (this experiment accepts " + list + ")");
    require(std::find(box.names.begin(), box.names.end(), n) == box.names.end(), "free", n, "named twice");
    auto b = default_bounds(n);
    if (o.bounds.count(n)) b = o.bounds.at(n);
    require(b.first < b.second, "bounds " + n, b.first, "min must be smaller than max");
    box.names.push_back(n);
    box.lo.push_back(b.first);
    box.hi.push_back(b.second);
  }
  for (auto& [n, b] : o.bounds) {
    require(known(n), "bounds", n, "unknown parameter");
    require(std::find(o.free.begin(), o.free.end(), n) != o.free.end(), "bounds", n, "not a free parameter");
  }
  for (auto& [n, v] : o.fixed) {
    require(known(n), "fixed", n, "unknown parameter");
    require(std::find(o.free.begin(), o.free.end(), n) == o.free.end(), "fixed", n, "is also free");
  }
  require(o.method == "surrogate" || o.method == "nlopt", "method", o.method, "expected surrogate or nlopt");
  require(o.jobs >= 1, "jobs", o.jobs, "must be >= 1");
  require(o.replicates >= 0, "replicates", o.replicates, "must be >= 0");
  Objective obj = make_objective(m, o.targets, {});
  // origin: identifies this calibration (same targets, method, space) so a resumed one replays
  std::ostringstream id;
  id.precision(17);
  id << o.method << o.global << o.local << o.seed << o.replicates;
  for (std::size_t j = 0; j < box.size(); ++j) id << box.names[j] << box.lo[j] << box.hi[j];
  for (auto& [k, v] : o.fixed) id << k << v;
  for (std::size_t k = 0; k < obj.quantities.size(); ++k)
    id << obj.quantities[k] << obj.targets[k].value << obj.targets[k].uncertainty;
  std::string origin = "calibrate:" + content_hash(id.str());

  // The verification runs come out of the budget: the search has what they leave.
  check_verify_budget(o.budget, o.verify);
  CalibrationOptions search = o;
  if (o.budget >= 0) search.budget = o.budget - o.verify;  // (negative: unlimited)
  Calibrator c(m, ev, db, search, box, obj, origin);
  auto a = o.method == "nlopt" ? c.run_nlopt() : c.run_surrogate();
  if (a.sol.p.empty())
    throw std::runtime_error(o.from_database
                                 ? "calibration --from-database: the database holds too few of this calibration's runs "
                                   "to fit a surrogate (" + std::to_string(c.runner.missing()) + " asked for are not there)"
                                 : "calibration: too few successful runs to fit a surrogate");
  const long missing_in_search = c.runner.missing();
  std::optional<Verification> verification;
  if (o.verify > 0) {
    c.runner.set_budget(o.budget);
    verification = c.verify(a.sol.p, o.verify, a.surf);
  }
  const long missing_in_verification = c.runner.missing() - missing_in_search;
  if (o.from_database && verification && missing_in_verification >= o.verify) verification.reset();  // none there yet

  CalibrationResult r;
  r.box = box;
  r.objective = c.obj;
  r.surrogate = a.sol;
  r.covariance = a.sol.covariance;
  // The recovered set is the surrogate's least-squares optimum for both methods: the best
  // single observed run (NLopt's answer) chases replicate noise; it is reported beside it.
  r.recovered = a.sol.p;
  r.region = analyse_region(box, r.recovered, a.sol.covariance, o.identifiable_fraction, o.valley_ratio);
  // The ellipse reads the final (local) surrogate's curvature at one point; where the response is
  // curved or flat over the bounds (a plateau, a bound) it can be far narrower than what the runs
  // support, or reach along a straight axis into parameters the runs fit badly (a banana-shaped
  // valley). So where it can be found, the reported region is the 95% likelihood region of one
  // global surrogate over every run of the search, chi2(p) <= chi2_min + inflation * chi2_{n,0.95}
  // on a grid over the bounds; the ellipse stays beside it as the local diagnostic (ellipse95).
  struct GlobalSurface {  // the likelihood region's chi2: the global surfaces, the targets and their sigma
    InverseProblem prob;
    std::vector<int> degrees;
    long runs = 0;
    double chi2(const std::vector<double>& p) const { return surrogate_chi2(prob, p); }
  };
  std::optional<GlobalSurface> gs;
  Calibrator::Analysis global;
  if (likelihood_grid_points(box.size()) > 0 && o.method != "nlopt") {
    global = c.analyse(a.sol.p, -1.0, Calibrator::kVerifyIteration);
    if (!global.sol.p.empty() && global.surf.size() == c.obj.quantities.size() && global.sigma.size() == global.surf.size()) {
      GlobalSurface g;
      g.prob.box = box;
      for (auto& sf : global.surf) g.prob.surfaces.push_back(&sf), g.degrees.push_back(sf.degree());
      g.prob.sigma = global.sigma;
      for (auto& t : c.obj.targets) g.prob.measured.push_back(t.value);
      for (auto& [org, count] : global.fit_origins) g.runs += count;
      r.likelihood = likelihood_region(box, [&g](const std::vector<double>& q) { return g.chi2(q); }, global.sol.p,
                                       global.sol.inflation);
      if (r.likelihood) gs = std::move(g);
    }
  }
  const auto& lr = r.likelihood;
  if (lr)
    report_likelihood_region(r.region, box, *lr, "a global surrogate over all " + std::to_string(gs->runs) + " runs",
                             o.identifiable_fraction, o.valley_ratio);
  const long missing = missing_in_search + missing_in_verification;
  if (o.from_database && missing > 0) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "interim: --from-database ran nothing, and %ld runs this calibration asks for (%ld of its search, "
                  "%ld of its verification) are not in the database yet: this is where it stands, not its answer",
                  missing, missing_in_search, missing_in_verification);
    r.region.warnings.push_back(buf);
  }
  r.simulated_at_best = a.pred;
  r.simulated_se = a.pred_sigma;
  for (auto& sf : a.surf) r.surrogate_residual_sd.push_back(sf.rms());
  r.runs = c.used;
  r.history = c.history;
  r.base_material = ev.base_material();
  r.fit_origins = a.fit_origins;
  r.verification = verification;
  r.new_evaluations = c.runner.new_evaluations();
  r.cache_hits = c.runner.cache_hits();
  for (auto& u : r.runs)
    if (!std::isfinite(u.chi2)) r.failed_runs++;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  using nlohmann::json;
  json j;
  if (m.truth) {
    json t;
    for (auto& [k, v] : m.truth->params) t[k] = v;
    if (m.truth->seed) t["seed"] = *m.truth->seed;
    j["truth"] = t;
  } else {
    j["truth"] = nullptr;
  }
  json rec, iv, idf, rec_full;
  for (std::size_t k = 0; k < box.size(); ++k) {
    int d = r.region.decimals[k];
    rec[box.names[k]] = round_to(r.recovered[k], d);
    rec_full[box.names[k]] = r.recovered[k];
    iv[box.names[k]] = {round_to(r.region.interval95[k].first, d + 1), round_to(r.region.interval95[k].second, d + 1)};
    idf[box.names[k]] = static_cast<bool>(r.region.identifiable[k]);
  }
  j["recovered"] = rec;
  j["recovered_unrounded"] = rec_full;
  j["interval95"] = iv;
  j["identifiable"] = idf;
  if (r.region.valley)
    j["valley"] = {{"direction", r.region.valley->direction}, {"extent", r.region.valley->extent}};
  else
    j["valley"] = nullptr;
  j["evaluations"] = static_cast<long>(r.runs.size());
  // The surrogate is fitted to every compatible run in the database, the grid's and other
  // calibrations' included: the DEM runs behind the answer are these, not only the evaluations.
  {
    long total = 0, own = 0;
    json other = json::object();
    for (auto& [org, count] : r.fit_origins) {
      total += count;
      if (org == origin) own += count;
      else other[org.empty() ? "(none)" : org] = count;
    }
    j["runs_in_fit"] = {{"total", total}, {"this_calibration", own}, {"other_origins", other}};
  }
  j["new_evaluations"] = r.new_evaluations;
  j["cache_hits"] = r.cache_hits;
  j["failed_evaluations"] = r.failed_runs;
  j["method"] = o.method == "nlopt" ? "nlopt:" + o.global + "+" + o.local : "surrogate";
  j["experiment"] = o.experiment.empty() ? m.experiment_path.generic_string() : o.experiment;
  j["experiment_hash"] = ev.experiment_hash();
  j["free"] = box.names;
  json bj;
  for (std::size_t k = 0; k < box.size(); ++k) bj[box.names[k]] = {box.lo[k], box.hi[k]};
  j["bounds"] = bj;
  j["fixed"] = o.fixed;
  j["targets"] = r.objective.quantities;
  j["chi2_surrogate"] = a.sol.chi2;
  j["dof"] = a.sol.dof;
  j["covariance_inflation"] = a.sol.inflation;
  j["best_observed_chi2"] = c.best_chi2;
  {
    json bo;
    for (std::size_t k = 0; k < box.size() && k < c.best_x.size(); ++k) bo[box.names[k]] = c.best_x[k];
    j["best_observed"] = bo;
  }
  std::vector<std::vector<double>> cov;
  for (long i = 0; i < r.covariance.rows(); ++i) {
    std::vector<double> row;
    for (long k = 0; k < r.covariance.cols(); ++k) row.push_back(r.covariance(i, k));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  j["axis_ratio"] = r.region.axis_ratio;
  j["thresholds"] = {{"identifiable_interval_fraction_of_bounds", o.identifiable_fraction},
                     {"valley_axis_ratio", o.valley_ratio}};
  json fit = json::array();
  for (std::size_t k = 0; k < r.objective.quantities.size(); ++k)
    fit.push_back({{"quantity", r.objective.quantities[k]},
                   {"measured", r.objective.targets[k].value},
                   {"measured_uncertainty", r.objective.targets[k].uncertainty},
                   {"simulated", k < r.simulated_at_best.size() ? r.simulated_at_best[k] : NAN},
                   {"simulated_uncertainty", k < r.simulated_se.size() ? r.simulated_se[k] : NAN},
                   {"replicate_scatter", r.objective.scatter.of(r.objective.quantities[k])},
                   {"replicate_scatter_dof", r.objective.scatter.dof_of(r.objective.quantities[k])},
                   {"surrogate_residual_sd", k < r.surrogate_residual_sd.size() ? json(r.surrogate_residual_sd[k]) : json(nullptr)}});
  j["fit"] = fit;
  if (r.verification) {
    const Verification& v = *r.verification;
    json qs = json::array();
    auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    for (auto& q : v.quantities)
      qs.push_back({{"quantity", q.quantity}, {"target", q.target}, {"target_uncertainty", q.target_uncertainty},
                    {"runs", q.runs}, {"mean", finite_or_null(q.mean)}, {"sd", finite_or_null(q.sd)},
                    {"replicate_scatter", q.replicate_scatter}, {"replicate_scatter_dof", q.replicate_scatter_dof},
                    {"surrogate_residual_sd", finite_or_null(q.surrogate_residual_sd)},
                    {"surrogate_residual_dof", q.surrogate_residual_dof}, {"run_sd", q.run_sd}, {"run_sd_dof", q.run_sd_dof},
                    {"effective_dof", finite_or_null(q.effective_dof)}, {"z_critical", q.z_critical},
                    {"deviation", finite_or_null(q.deviation)},
                    {"within_scatter", q.within_scatter}, {"z", finite_or_null(q.z)}, {"consistent", q.consistent}});
    j["verification"] = {{"params", v.params},   {"seeds", v.seeds},
                         {"failed", v.failed},   {"quantities", qs},
                         {"all_within_scatter", v.all_within_scatter}, {"all_consistent", v.all_consistent}};
  } else {
    j["verification"] = nullptr;
  }
  j["warnings"] = r.region.warnings;
  if (o.from_database) {  // (only then: a calibration that ran keeps its calibration.json as it was)
    j["from_database"] = {{"missing_runs", missing}, {"missing_search_runs", missing_in_search},
                          {"missing_verification_runs", missing_in_verification}};
    j["interim"] = missing > 0;
  }
  if (lr) {
    json li;
    for (std::size_t jj = 0; jj < box.size(); ++jj) li[box.names[jj]] = {lr->interval[jj].first, lr->interval[jj].second};
    j["likelihood_region95"] = {{"interval95", li}, {"chi2_min", lr->chi2_min}, {"threshold", lr->threshold},
                                {"runs", gs->runs}, {"degrees", gs->degrees}, {"box_fraction", lr->box_fraction()},
                                {"rule", "global surrogate over every run of the search; chi2 <= chi2_min + "
                                         "max(1, chi2/dof) * chi2_{n,0.95} on a grid over the bounds"}};
    // the linearised ellipse beside the reported (likelihood) region: the local diagnostic
    json ei;
    for (std::size_t jj = 0; jj < box.size(); ++jj)
      ei[box.names[jj]] = {r.region.ellipse_interval95[jj].first, r.region.ellipse_interval95[jj].second};
    json ev = nullptr;
    if (r.region.ellipse_valley)
      ev = {{"direction", r.region.ellipse_valley->direction}, {"extent", r.region.ellipse_valley->extent}};
    j["ellipse95"] = {{"interval95", ei}, {"axis_ratio", r.region.ellipse_axis_ratio}, {"valley", ev},
                      {"rule", "linearised: recovered +- 1.96 sqrt(C_jj), C from the local surrogate's curvature "
                               "at the recovered set; not the reported region where likelihood_region95 is given"}};
  } else {
    j["likelihood_region95"] = nullptr;
  }
  if (m.truth) {
    std::vector<double> q;
    bool all = true;
    for (auto& n : box.names) {
      if (!m.truth->params.count(n)) all = false;
      else q.push_back(m.truth->params.at(n));
    }
    if (all && a.sol.covariance_ok) {
      const bool in_ellipse = in_region(r.region, r.covariance, q);
      const bool in_likelihood = lr && lr->inside(gs->chi2(q));
      r.truth_in_region = lr ? in_likelihood : in_ellipse;  // in the reported region
      j["truth_in_region95"] = r.truth_in_region;
      j["truth_in_ellipse95"] = in_ellipse;
      if (lr) j["truth_in_likelihood_region95"] = in_likelihood;
    }
  }
  j["wall_seconds"] = r.wall_seconds;
  r.json = j;
  return r;
}

}  // namespace cs::calib
