// cargoslip calibration: the driver (see calibrate.h): the options checked, the search, the
// verification at its answer, the reported region, and the result with its calibration.json.
#include "calibration/calibrate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cs::calib {

CalibrationResult calibrate(const MeasuredAngles& m, Evaluator& ev, RunDatabase& db, const CalibrationOptions& o) {
  return calibrate(join_measured({m}), {&ev}, db, o);
}

CalibrationResult calibrate(const JointMeasured& j, const std::vector<Evaluator*>& evs, RunDatabase& db,
                            const CalibrationOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  if (evs.size() != j.experiments.size() || evs.empty())
    throw std::logic_error("calibrate: one evaluator per experiment");
  const MeasuredAngles& m = j.merged;
  Evaluator& ev = *evs.front();
  Box box = checked_box(o, ev.parameter_names());
  for (std::size_t e = 1; e < evs.size(); ++e) checked_box(o, evs[e]->parameter_names());  // settable on each
  Objective obj = make_objective(j, o.targets, {});
  // origin: identifies this calibration (same targets, method, space) so a resumed one replays
  std::string origin = calibration_origin(o, box, obj);

  // The verification runs come out of the budget: the search has what they leave.
  check_verify_budget(o.budget, o.verify);
  CalibrationOptions search = o;
  if (o.budget >= 0) search.budget = o.budget - o.verify;  // (negative: unlimited)
  std::vector<std::string> labels;
  for (auto& x : j.experiments) labels.push_back(x.label);
  Calibrator c(m, evs, labels, db, search, box, obj, origin);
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
  ReportedRegion rr = reported_region(c, a, m, o);
  r.region = std::move(rr.region);
  r.likelihood = std::move(rr.likelihood);
  r.likelihood_runs = rr.likelihood_runs;
  r.likelihood_degrees = rr.likelihood_degrees;
  r.truth = rr.truth;
  if (r.truth) r.truth_in_region = r.truth->in_region;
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
  r.sigma = a.sigma;
  for (std::size_t k = 0; k < r.objective.quantities.size(); ++k) {
    const std::size_t e = r.objective.experiment_of(k);
    std::string q = r.objective.quantities[k];
    if (j.joint()) q = q.substr(j.experiments[e].label.size() + 1);  // "label/quantity"
    r.target_experiment.push_back(j.joint() ? j.experiments[e].experiment
                                            : (o.experiment.empty() ? m.experiment_path.generic_string() : o.experiment));
    r.target_quantity.push_back(q);
  }
  if (j.joint()) {
    r.experiments = nlohmann::json::array();
    for (std::size_t e = 0; e < j.experiments.size(); ++e) {
      std::vector<std::string> files;
      for (auto& f : j.experiments[e].files) files.push_back(f.generic_string());
      r.experiments.push_back({{"label", j.experiments[e].label},
                               {"experiment", j.experiments[e].experiment},
                               {"kind", j.experiments[e].kind},
                               {"experiment_hash", evs[e]->experiment_hash()},
                               {"measured_files", files}});
    }
    for (auto& f : j.files) r.measured_files.push_back(f.source.generic_string());
  }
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
  r.origin = origin;
  r.experiment_hash = ev.experiment_hash();
  r.best_observed_chi2 = c.best_chi2;
  r.best_observed = c.best_x;
  r.missing_search_runs = missing_in_search;
  r.missing_verification_runs = missing_in_verification;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.json = calibration_json(r, m, o);
  return r;
}

}  // namespace cs::calib
