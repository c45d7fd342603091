// cargoslip calibration: the output of a calibration: calibration.json's object (calibration_json)
// and the output folder: calibration.json, evaluations.csv, convergence.csv, fit.csv (fitted vs
// measured), chi2_contributions.csv (each target's share of the final chi2), region.csv (the 95%
// ellipse), likelihood_region.csv (the global surrogate's chi2 on its grid), material.toml, and the
// plots made by scripts/plot_calibration.py.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "calibration/calibrate.h"
#include "common/files.h"
#include "common/version.h"

namespace cs::calib {
namespace fs = std::filesystem;

static std::string num(double v) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

void run_plot_script(const std::vector<std::string>& args) {
  fs::path script = fs::path(cs::scripts_dir()) / "plot_calibration.py";
  if (!fs::exists("/usr/bin/python3") || !fs::exists(script)) {
    std::fprintf(stderr, "warning: /usr/bin/python3 or %s missing: no plots\n", script.c_str());
    return;
  }
  std::string cmd = "/usr/bin/python3 '" + script.string() + "'";
  for (auto& a : args) cmd += " '" + a + "'";
  cmd += " 1>&2";
  int rc = std::system(cmd.c_str());
  if (rc != 0) std::fprintf(stderr, "warning: plotting failed (%s): the CSV files are there\n", cmd.c_str());
}

namespace {

using nlohmann::json;

json truth_json(const MeasuredAngles& m) {
  if (!m.truth) return nullptr;
  json t;
  for (auto& [k, v] : m.truth->params) t[k] = v;
  if (m.truth->seed) t["seed"] = *m.truth->seed;
  return t;
}

// recovered (rounded to what the interval supports), recovered_unrounded, interval95,
// identifiable and valley: the reported region's verdicts.
void add_recovered(json& j, const CalibrationResult& r) {
  const Box& box = r.box;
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
}

// The surrogate is fitted to every compatible run in the database, the grid's and other
// calibrations' included: the DEM runs behind the answer are these, not only the evaluations.
json runs_in_fit_json(const CalibrationResult& r) {
  long total = 0, own = 0;
  json other = json::object();
  for (auto& [org, count] : r.fit_origins) {
    total += count;
    if (org == r.origin) own += count;
    else other[org.empty() ? "(none)" : org] = count;
  }
  return {{"total", total}, {"this_calibration", own}, {"other_origins", other}};
}

json fit_json(const CalibrationResult& r) {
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
  return fit;
}

// Each target's share of the final chi2 (chi2_surrogate): ((fitted - measured) / sigma)^2, fitted
// the final surrogate at the recovered set, sigma the inverse problem's (the target's uncertainty,
// one run's scatter or the surface's misfit, and the surface's standard error, combined).
json chi2_contributions_json(const CalibrationResult& r) {
  json out = json::array();
  for (std::size_t k = 0; k < r.objective.quantities.size(); ++k) {
    const double fitted = k < r.simulated_at_best.size() ? r.simulated_at_best[k] : NAN;
    const double sigma = k < r.sigma.size() ? r.sigma[k] : NAN;
    const double measured = r.objective.targets[k].value;
    const double z = (fitted - measured) / sigma;
    auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    out.push_back({{"experiment", k < r.target_experiment.size() ? r.target_experiment[k] : std::string()},
                   {"target", k < r.target_quantity.size() ? r.target_quantity[k] : r.objective.quantities[k]},
                   {"measured", measured},
                   {"fitted", finite_or_null(fitted)},
                   {"sigma", finite_or_null(sigma)},
                   {"contribution", finite_or_null(z * z)}});
  }
  return out;
}

json verification_json(const std::optional<Verification>& verification) {
  if (!verification) return nullptr;
  const Verification& v = *verification;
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
  return {{"params", v.params},   {"seeds", v.seeds},
          {"failed", v.failed},   {"quantities", qs},
          {"all_within_scatter", v.all_within_scatter}, {"all_consistent", v.all_consistent}};
}

// likelihood_region95 (the reported region where there is one) and beside it ellipse95.
void add_likelihood_region(json& j, const CalibrationResult& r) {
  const Box& box = r.box;
  const auto& lr = r.likelihood;
  if (!lr) {
    j["likelihood_region95"] = nullptr;
    return;
  }
  json li;
  for (std::size_t jj = 0; jj < box.size(); ++jj) li[box.names[jj]] = {lr->interval[jj].first, lr->interval[jj].second};
  j["likelihood_region95"] = {{"interval95", li}, {"chi2_min", lr->chi2_min}, {"threshold", lr->threshold},
                              {"runs", r.likelihood_runs}, {"degrees", r.likelihood_degrees}, {"box_fraction", lr->box_fraction()},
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
}

}  // namespace

nlohmann::json calibration_json(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o) {
  const Box& box = r.box;
  json j;
  j["truth"] = truth_json(m);
  add_recovered(j, r);
  j["evaluations"] = static_cast<long>(r.runs.size());
  j["runs_in_fit"] = runs_in_fit_json(r);
  j["new_evaluations"] = r.new_evaluations;
  j["cache_hits"] = r.cache_hits;
  j["failed_evaluations"] = r.failed_runs;
  j["method"] = o.method == "nlopt" ? "nlopt:" + o.global + "+" + o.local : "surrogate";
  j["experiment"] = o.experiment.empty() ? m.experiment_path.generic_string() : o.experiment;
  j["experiment_hash"] = r.experiment_hash;
  if (!r.experiments.empty()) {  // a joint calibration: every experiment, and every measured file
    j["experiments"] = r.experiments;
    j["measured_files"] = r.measured_files;
  }
  j["free"] = box.names;
  json bj;
  for (std::size_t k = 0; k < box.size(); ++k) bj[box.names[k]] = {box.lo[k], box.hi[k]};
  j["bounds"] = bj;
  j["fixed"] = o.fixed;
  j["targets"] = r.objective.quantities;
  j["chi2_surrogate"] = r.surrogate.chi2;
  j["dof"] = r.surrogate.dof;
  j["covariance_inflation"] = r.surrogate.inflation;
  j["best_observed_chi2"] = r.best_observed_chi2;
  {
    json bo;
    for (std::size_t k = 0; k < box.size() && k < r.best_observed.size(); ++k) bo[box.names[k]] = r.best_observed[k];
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
  j["fit"] = fit_json(r);
  j["chi2_contributions"] = chi2_contributions_json(r);
  j["verification"] = verification_json(r.verification);
  j["warnings"] = r.region.warnings;
  if (o.from_database) {  // (only then: a calibration that ran keeps its calibration.json as it was)
    const long missing = r.missing_search_runs + r.missing_verification_runs;
    j["from_database"] = {{"missing_runs", missing}, {"missing_search_runs", r.missing_search_runs},
                          {"missing_verification_runs", r.missing_verification_runs}};
    j["interim"] = missing > 0;
  }
  add_likelihood_region(j, r);
  if (r.truth) {
    j["truth_in_region95"] = r.truth->in_region;
    j["truth_in_ellipse95"] = r.truth->in_ellipse;
    if (r.truth->in_likelihood) j["truth_in_likelihood_region95"] = *r.truth->in_likelihood;
  }
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

std::string material_toml(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o) {
  // What the calibration does not set comes from the experiment it calibrated (its base material);
  // only where the evaluator does not know it, from Table 2 of the paper (shared/spec/calibration-rig.md).
  const bool from_experiment = !r.base_material.empty();
  std::map<std::string, double> p = {{"youngs_modulus", 1e7}, {"poisson_ratio", 0.3}, {"density", 4800.0},
                                     {"restitution", 0.3},    {"mu_s", 0.5},          {"mu_r", 0.0},
                                     {"wall_friction", 0.3}};
  for (auto& [k, v] : r.base_material) p[k] = v;
  for (auto& [k, v] : o.fixed) p[k] = v;
  for (std::size_t j = 0; j < r.box.size(); ++j) p[r.box.names[j]] = r.recovered[j];
  // The wall's rolling friction: the experiment's own number, or the (calibrated) particle mu_r
  // where the experiment says the particle's applies at the walls too.
  const auto wall_rolling = p.find("wall_rolling_friction");
  const double wall_mu_r = wall_rolling != p.end() ? wall_rolling->second : p.at("mu_r");
  std::ostringstream os;
  os << "# Material calibrated by cargoslip " << cs::version() << " (" << r.json.value("method", "") << ") against ";
  if (r.measured_files.empty()) {
    os << (m.source.empty() ? std::string("(measured)") : m.source.generic_string()) << "\n"
       << "# experiment = " << r.json.value("experiment", m.experiment) << " (hash "
       << r.json.value("experiment_hash", "") << ")\n";
  } else {  // a joint calibration; the material not calibrated is the first experiment's
    for (std::size_t i = 0; i < r.measured_files.size(); ++i) os << (i ? ", " : "") << r.measured_files[i];
    os << " jointly\n";
    for (auto& x : r.experiments)
      os << "# experiment = " << x["experiment"].get<std::string>() << " (" << x["kind"].get<std::string>()
         << ", hash " << x["experiment_hash"].get<std::string>() << ")\n";
  }
  std::string calibrated;
  for (std::size_t j = 0; j < r.box.size(); ++j) calibrated += (j ? ", " : "") + r.box.names[j];
  os << "# Calibrated: " << calibrated << "; everything else "
     << (from_experiment ? "as the experiment has it" : "Table 2 of the paper (the evaluator gave no material)")
     << (o.fixed.empty() ? "" : ", but the calibration's fixed values") << ".\n\n";
  os << "[material.particle]\nyoungs_modulus = " << num(p.at("youngs_modulus"))
     << "\npoisson_ratio = " << num(p.at("poisson_ratio")) << "\ndensity = " << num(p.at("density"))
     << "\nrestitution = " << num(p.at("restitution")) << "\nfriction = " << num(p.at("mu_s"))
     << "\nrolling_friction = " << num(p.at("mu_r")) << "\n\n";
  os << "[material.wall]\nfriction = " << num(p.at("wall_friction")) << "\nrolling_friction = " << num(wall_mu_r)
     << "\n\n";
  os << "[calibration]\nmethod = \"" << r.json.value("method", "") << "\"\nevaluations = " << r.runs.size()
     << "\nfree = [";
  for (std::size_t j = 0; j < r.box.size(); ++j) os << (j ? ", " : "") << "\"" << r.box.names[j] << "\"";
  os << "]\n";
  for (std::size_t j = 0; j < r.box.size(); ++j) {
    os << r.box.names[j] << "_interval95 = [" << num(r.region.interval95[j].first) << ", "
       << num(r.region.interval95[j].second) << "]\n";
    os << r.box.names[j] << "_identifiable = " << (r.region.identifiable[j] ? "true" : "false") << "\n";
  }
  os << "valley = " << (r.region.valley ? "true" : "false") << "\n";
  return os.str();
}

// evaluations.csv: every run of the calibration, its parameters, quantities and messages.
// A joint calibration's adds the experiment (its label) of each run and every kind's quantities;
// chi2 is then the run's against its own experiment's targets.
static std::string evaluations_csv(const CalibrationResult& r) {
  const bool joint = !r.experiments.empty();
  std::vector<std::string> quantities = known_quantities();
  if (joint) quantities.insert(quantities.end(), tilt_quantities().begin(), tilt_quantities().end());
  std::ostringstream os;
  os << "index," << (joint ? "experiment," : "") << "origin,iteration,seed,status,cached,chi2";
  for (auto& n : r.box.names) os << "," << n;
  for (auto& q : quantities) os << "," << q;
  os << ",wall_seconds,message\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const auto& rec = r.runs[i].run.record;
    os << i << ",";
    if (joint) {
      std::string label;
      for (auto& x : r.experiments)
        if (x["experiment_hash"].get<std::string>() == rec.experiment_hash) label = x["label"].get<std::string>();
      os << label << ",";
    }
    os << rec.origin << "," << rec.iteration << "," << rec.seed << ","
       << status_name(rec.result.status) << "," << (r.runs[i].run.cached ? 1 : 0)
       << "," << num(r.runs[i].chi2);
    for (auto& n : r.box.names) os << "," << num(rec.params.count(n) ? rec.params.at(n) : NAN);
    for (auto& q : quantities) {
      auto it = rec.result.values.find(q);
      os << "," << (it == rec.result.values.end() ? std::string("") : num(it->second));
    }
    std::string msg = rec.result.message;
    for (auto& [q, why] : rec.result.not_measurable) msg += (msg.empty() ? "" : "; ") + q + " not measurable: " + why;
    for (auto& ch : msg)
      if (ch == ',' || ch == '\n') ch = ';';
    os << "," << num(rec.result.wall_seconds) << "," << msg << "\n";
  }
  return os.str();
}

// convergence.csv: the search's steps, the best chi2 and the estimate with its half widths.
static std::string convergence_csv(const CalibrationResult& r) {
  std::ostringstream os;
  os << "step,stage,evaluations,best_observed_chi2";
  for (auto& n : r.box.names) os << "," << n << "," << n << "_half95";
  os << "\n";
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const auto& h = r.history[i];
    os << i << "," << h.stage << "," << h.evaluations << "," << num(h.best_chi2);
    for (std::size_t j = 0; j < r.box.size(); ++j)
      os << "," << (j < h.estimate.size() ? num(h.estimate[j]) : "nan") << ","
         << (j < h.half_width95.size() ? num(h.half_width95[j]) : "nan");
    os << "\n";
  }
  return os.str();
}

// fit.csv: per quantity, measured against simulated.
static std::string fit_csv(const CalibrationResult& r) {
  std::ostringstream os;
  // simulated: the surrogate at the recovered set; verified_*: the verification runs there (if any)
  os << "quantity,measured,measured_uncertainty,simulated,simulated_uncertainty,replicate_scatter,"
        "replicate_scatter_dof,surrogate_residual_sd,verified_mean,verified_sd,verified_runs,verified_run_sd\n";
  for (auto& f : r.json["fit"]) {
    const std::string q = f["quantity"].get<std::string>();
    const VerifiedQuantity* v = nullptr;
    if (r.verification)
      for (auto& x : r.verification->quantities)
        if (x.quantity == q) v = &x;
    os << q << "," << num(f["measured"].get<double>()) << "," << num(f["measured_uncertainty"].get<double>()) << ","
       << num(f["simulated"].get<double>()) << "," << num(f["simulated_uncertainty"].get<double>()) << ","
       << num(f["replicate_scatter"].get<double>()) << "," << f["replicate_scatter_dof"].get<int>() << ","
       << (f["surrogate_residual_sd"].is_number() ? num(f["surrogate_residual_sd"].get<double>()) : "nan") << ","
       << (v ? num(v->mean) : "nan") << ","
       << (v ? num(v->sd) : "nan") << "," << (v ? v->runs : 0) << "," << (v ? num(v->run_sd) : "nan") << "\n";
  }
  return os.str();
}

// chi2_contributions.csv: each target's share of the final chi2 (calibration.json's chi2_contributions).
static std::string chi2_contributions_csv(const CalibrationResult& r) {
  std::ostringstream os;
  os << "experiment,target,measured,fitted,sigma,contribution\n";
  auto n = [](const nlohmann::json& x) { return x.is_number() ? num(x.get<double>()) : std::string("nan"); };
  for (auto& c : r.json["chi2_contributions"])
    os << c["experiment"].get<std::string>() << "," << c["target"].get<std::string>() << "," << n(c["measured"]) << ","
       << n(c["fitted"]) << "," << n(c["sigma"]) << "," << n(c["contribution"]) << "\n";
  return os.str();
}

// region.csv: the 95% ellipse of the first two parameters (two or more, a finite covariance).
static std::string region_csv(const CalibrationResult& r) {
  std::ostringstream os;
  os << r.box.names[0] << "," << r.box.names[1] << "\n";
  Eigen::Matrix2d c = r.covariance.topLeftCorner(2, 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  double q = chi2_95(r.box.size());
  for (int i = 0; i <= 180; ++i) {
    double t = 2 * M_PI * i / 180.0;
    Eigen::Vector2d z(std::cos(t) * std::sqrt(std::max(0.0, es.eigenvalues()[0]) * q),
                      std::sin(t) * std::sqrt(std::max(0.0, es.eigenvalues()[1]) * q));
    Eigen::Vector2d p = es.eigenvectors() * z;
    os << num(r.recovered[0] + p[0]) << "," << num(r.recovered[1] + p[1]) << "\n";
  }
  return os.str();
}

// likelihood_region.csv: one or two parameters, the whole grid; three, the points inside only.
static std::string likelihood_region_csv(const CalibrationResult& r) {
  const auto& l = *r.likelihood;
  std::ostringstream os;
  for (auto& n : r.box.names) os << n << ",";
  os << "chi2,inside\n";
  char buf[32];
  for (std::size_t i = 0; i < l.points.size(); ++i) {
    if (r.box.size() > 2 && !l.inside(l.chi2[i])) continue;
    for (double v : l.points[i]) {
      std::snprintf(buf, sizeof buf, "%.6g,", v);
      os << buf;
    }
    std::snprintf(buf, sizeof buf, "%.5g", l.chi2[i]);
    os << buf << "," << (l.inside(l.chi2[i]) ? 1 : 0) << "\n";
  }
  return os.str();
}

void write_calibration_outputs(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o,
                               const fs::path& dir, bool plots) {
  fs::create_directories(dir);
  write_file_atomic(dir / "calibration.json", r.json.dump(2) + "\n");
  write_file_atomic(dir / "evaluations.csv", evaluations_csv(r));
  write_file_atomic(dir / "convergence.csv", convergence_csv(r));
  write_file_atomic(dir / "fit.csv", fit_csv(r));
  write_file_atomic(dir / "chi2_contributions.csv", chi2_contributions_csv(r));
  if (r.box.size() >= 2 && r.covariance.allFinite())  // the 95% ellipse of the first two parameters
    write_file_atomic(dir / "region.csv", region_csv(r));
  else
    std::filesystem::remove(dir / "region.csv");  // none from an earlier calibration in this folder
  if (r.likelihood)  // one or two parameters: the whole grid; three: the points inside only
    write_file_atomic(dir / "likelihood_region.csv", likelihood_region_csv(r));
  else
    std::filesystem::remove(dir / "likelihood_region.csv");
  write_file_atomic(dir / "material.toml", material_toml(r, m, o));
  if (plots) run_plot_script({"calibration", dir.string()});
}

}  // namespace cs::calib
