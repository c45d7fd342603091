// cargoslip calibration: the output folder of a calibration: calibration.json, evaluations.csv,
// convergence.csv, fit.csv (fitted vs measured), region.csv (the 95% ellipse),
// likelihood_region.csv (the global surrogate's chi2 on its grid), material.toml, and the plots
// made by scripts/plot_calibration.py.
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
  os << "# Material calibrated by cargoslip " << cs::version() << " (" << r.json.value("method", "") << ") against "
     << (m.source.empty() ? std::string("(measured)") : m.source.generic_string()) << "\n"
     << "# experiment = " << r.json.value("experiment", m.experiment) << " (hash "
     << r.json.value("experiment_hash", "") << ")\n";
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

void write_calibration_outputs(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o,
                               const fs::path& dir, bool plots) {
  fs::create_directories(dir);
  write_file_atomic(dir / "calibration.json", r.json.dump(2) + "\n");
  {
    std::ostringstream os;
    os << "index,origin,iteration,seed,status,cached,chi2";
    for (auto& n : r.box.names) os << "," << n;
    for (auto& q : known_quantities()) os << "," << q;
    os << ",wall_seconds,message\n";
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
      const auto& rec = r.runs[i].run.record;
      os << i << "," << rec.origin << "," << rec.iteration << "," << rec.seed << ","
         << status_name(rec.result.status) << "," << (r.runs[i].run.cached ? 1 : 0)
         << "," << num(r.runs[i].chi2);
      for (auto& n : r.box.names) os << "," << num(rec.params.count(n) ? rec.params.at(n) : NAN);
      for (auto& q : known_quantities()) {
        auto it = rec.result.values.find(q);
        os << "," << (it == rec.result.values.end() ? std::string("") : num(it->second));
      }
      std::string msg = rec.result.message;
      for (auto& [q, why] : rec.result.not_measurable) msg += (msg.empty() ? "" : "; ") + q + " not measurable: " + why;
      for (auto& ch : msg)
        if (ch == ',' || ch == '\n') ch = ';';
      os << "," << num(rec.result.wall_seconds) << "," << msg << "\n";
    }
    write_file_atomic(dir / "evaluations.csv", os.str());
  }
  {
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
    write_file_atomic(dir / "convergence.csv", os.str());
  }
  {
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
    write_file_atomic(dir / "fit.csv", os.str());
  }
  if (r.box.size() >= 2 && r.covariance.allFinite()) {  // the 95% ellipse of the first two parameters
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
    write_file_atomic(dir / "region.csv", os.str());
  } else {
    std::filesystem::remove(dir / "region.csv");  // none from an earlier calibration in this folder
  }
  if (r.likelihood) {  // one or two parameters: the whole grid; three: the points inside only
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
    write_file_atomic(dir / "likelihood_region.csv", os.str());
  } else {
    std::filesystem::remove(dir / "likelihood_region.csv");
  }
  write_file_atomic(dir / "material.toml", material_toml(r, m, o));
  if (plots) run_plot_script({"calibration", dir.string()});
}

}  // namespace cs::calib
