// cargoslip calibration: the 9x9 grid of the paper (see grid.h).
#include "calibration/grid.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "calibration/calibrate.h"
#include "calibration/objective.h"
#include "common/error.h"
#include "common/files.h"

namespace cs::calib {

std::vector<double> parse_values(const std::string& s) {
  std::vector<double> v;
  for (auto& item : split_list(s)) {
    try {
      std::size_t pos;
      double x = std::stod(item, &pos);
      require(pos == item.size(), "values", item, "not a number");
      require(x >= 0, "values", item, "must be >= 0");
      v.push_back(x);
    } catch (const std::invalid_argument&) {
      throw InputError("values = " + item + ": not a number");
    }
  }
  require(!v.empty(), "values", s, "no values");
  return v;
}

GridResult run_grid(Evaluator& ev, RunDatabase& db, const GridOptions& o, const MeasuredAngles* measured) {
  auto t0 = std::chrono::steady_clock::now();
  auto names = ev.parameter_names();
  for (const char* n : {"mu_s", "mu_r"})
    require(std::find(names.begin(), names.end(), n) != names.end(), "experiment parameter", n,
            "the evaluator cannot set it");
  std::vector<EvalRequest> reqs;
  for (double a : o.values)
    for (double b : o.values) reqs.push_back({{{"mu_s", a}, {"mu_r", b}}, o.seed});
  GridResult g;
  if (o.run) {
    Runner runner(ev, db, RunnerOptions{o.jobs, o.threads, -1, "grid", o.verbose});
    auto out = runner.run(reqs, 0);
    for (auto& r : out) g.runs.push_back(*r);
    g.new_evaluations = runner.new_evaluations();
    g.cache_hits = runner.cache_hits();
  } else {
    for (auto& q : reqs) {
      if (auto r = db.find(ev.experiment_hash(), q.params, q.seed)) g.runs.push_back(RunOutcome{*r, true});
      else g.missing.push_back(q);
    }
    g.cache_hits = static_cast<long>(g.runs.size());
  }
  for (auto& r : g.runs) {
    bool bad = r.record.result.status != EvalResult::Status::ok;
    for (auto& q : {"alpha1", "alpha2", "beta1", "beta2"})
      if (!r.record.result.values.count(q)) bad = true;
    if (bad) g.failed++;
  }
  using nlohmann::json;
  json j;
  j["experiment_hash"] = ev.experiment_hash();
  j["points"] = reqs.size();
  j["points_run"] = g.runs.size();
  j["complete"] = g.missing.empty();
  {
    json miss = json::array();
    for (auto& q : g.missing) miss.push_back(q.params);
    j["missing"] = miss;
  }
  j["values"] = o.values;
  j["seed"] = o.seed;
  j["new_evaluations"] = g.new_evaluations;
  j["cache_hits"] = g.cache_hits;
  j["failed"] = g.failed;
  j["best_match"] = nullptr;
  if (measured) {
    // chi2 per grid point with sigma^2 = sigma_meas^2 + sigma_sim^2 (scatter pooled from the DB)
    Objective obj = make_objective(*measured, {}, {});
    obj.scatter = pooled_scatter(db.records(ev.experiment_hash()), obj.quantities);
    double best = INFINITY;
    const RunOutcome* bestr = nullptr;
    for (auto& r : g.runs) {
      double c = obj.chi2(summarize({r.record}, obj.quantities));
      if (c < best) best = c, bestr = &r;
    }
    if (bestr) {
      json b;
      b["mu_s"] = bestr->record.params.at("mu_s");
      b["mu_r"] = bestr->record.params.at("mu_r");
      b["chi2"] = best;
      b["targets"] = obj.quantities;
      json sim;
      for (auto& q : obj.quantities) sim[q] = bestr->record.result.values.at(q);
      b["simulated"] = sim;
      bool sc = true;
      for (auto& q : obj.quantities) sc &= obj.scatter.dof_of(q) > 0;
      b["note"] = std::string(sc ? "one run per grid point; sigma includes the pooled replicate scatter"
                                 : "one run per grid point; no replicate scatter in the database, sigma = measured only") +
                  (g.missing.empty() ? "" : "; INCOMPLETE: best of the " + std::to_string(g.runs.size()) + " of " +
                                                std::to_string(reqs.size()) + " points run so far");
      if (measured->truth) {
        json t;
        for (auto& [k, v] : measured->truth->params) t[k] = v;
        b["truth"] = t;
      }
      j["best_match"] = b;
    }
  }
  g.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["wall_seconds"] = g.wall_seconds;
  g.json = j;
  return g;
}

void write_grid_outputs(const GridResult& g, const std::filesystem::path& dir, bool plots) {
  std::filesystem::create_directories(dir);
  std::ostringstream os;
  os << "mu_s,mu_r,seed,status,cached";
  for (auto& q : known_quantities()) os << "," << q;
  os << ",wall_seconds,message\n";
  char b[64];
  for (auto& r : g.runs) {
    const auto& rec = r.record;
    std::snprintf(b, sizeof b, "%.6g,%.6g", rec.params.at("mu_s"), rec.params.at("mu_r"));
    os << b << "," << rec.seed << "," << status_name(rec.result.status) << ","
       << (r.cached ? 1 : 0);
    for (auto& q : known_quantities()) {
      auto it = rec.result.values.find(q);
      if (it == rec.result.values.end()) os << ",";
      else {
        std::snprintf(b, sizeof b, ",%.8g", it->second);
        os << b;
      }
    }
    std::string msg = rec.result.message;
    for (auto& [q, why] : rec.result.not_measurable) msg += (msg.empty() ? "" : "; ") + q + " not measurable: " + why;
    for (auto& ch : msg)
      if (ch == ',' || ch == '\n') ch = ';';
    std::snprintf(b, sizeof b, ",%.4g,", rec.result.wall_seconds);
    os << b << msg << "\n";
  }
  for (auto& q : g.missing) {  // (blank in the heat maps)
    std::snprintf(b, sizeof b, "%.6g,%.6g", q.params.at("mu_s"), q.params.at("mu_r"));
    os << b << "," << q.seed << ",missing,0";
    for (std::size_t k = 0; k < known_quantities().size(); ++k) os << ",";
    os << ",,not yet run\n";
  }
  write_file_atomic(dir / "grid.csv", os.str());
  write_file_atomic(dir / "grid.json", g.json.dump(2) + "\n");
  if (plots) run_plot_script({"grid", (dir / "grid.csv").string(), dir.string()});
}

}  // namespace cs::calib
