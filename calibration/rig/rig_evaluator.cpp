// cargoslip calibration: the rig evaluator on our engine, the evaluator of either engine and the rig
// experiment hash (see rig_evaluator.h).
#include "calibration/rig/rig_evaluator.h"

#include "common/error.h"
#include "common/files.h"
#include "experiment/rig_run.h"
#include "experiment/toml_reader.h"
#include "analysis/angles.h"
#include "calibration/run_database.h"
#include "calibration/rig/liggghts_evaluator.h"
#include "calibration/rig/resumable_run.h"

#include <cmath>
#include <filesystem>
#include <optional>

namespace cs::calib {
namespace fs = std::filesystem;
namespace {

class RigEvaluator final : public EngineRunEvaluator {
 public:
  RigEvaluator(const std::string& path, int threads) : EngineRunEvaluator(path, threads) {
    const std::string text = read_file(path, "experiment");
    experiment_ = experiment::parse_experiment(text, path);
    require(experiment_.kind == "rig", "experiment " + path + " kind", experiment_.kind,
            "the calibration needs a rig experiment");
    // The hash names the experiment's content, not its file: a comment or layout edit keeps it
    // (and the database's runs of it), a changed value makes a new one; and the angle fit that
    // measures the runs (analysis::kAngleFit), so that runs measured with another fit are never
    // reused or mixed with these (legacy_experiment_hash: the hash before the fit had a name).
    hash_ = rig_experiment_hash(text, path);
  }

  EvalResult evaluate(const EvalRequest& req) override {
    experiment::RigOverrides o = overrides_from_request(req);
    o.threads = threads_;
    experiment::RunOptions opt;
    opt.quiet = progress_every_ <= 0;
    opt.progress_interval_s = progress_every_;
    opt.progress_label = "[" + describe_request(req.params, req.seed) + "]";
    opt.snapshots = false;
    opt.save_state_after = "";
    return evaluate_resumable(
        opt, checkpoints_, "run-" + content_hash(record_key(hash_, req.params, req.seed)),
        [&](const experiment::RunOptions& x) { return experiment::run_rig(experiment_, o, x); },
        eval_result_from_outcome);
  }

  std::string experiment_hash() const override { return hash_; }
  std::map<std::string, double> base_material() const override { return base_material_of(experiment_); }

 private:
  experiment::Experiment experiment_;
  std::string hash_;
};

}  // namespace

std::map<std::string, double> base_material_of(const experiment::Experiment& e) {
  std::map<std::string, double> m = {{"youngs_modulus", e.particle_material.youngs_modulus},
                                     {"poisson_ratio", e.particle_material.poisson_ratio},
                                     {"density", e.particle.density},
                                     {"restitution", e.particle_material.restitution},
                                     {"mu_s", e.particle_material.friction},
                                     {"mu_r", e.particle_material.rolling_friction},
                                     {"wall_friction", e.wall_material.friction}};
  if (!e.wall_rolling_from_particle) m["wall_rolling_friction"] = e.wall_material.rolling_friction;
  return m;
}

experiment::RigOverrides overrides_from_request(const EvalRequest& req) {
  experiment::RigOverrides o;
  for (const auto& [k, v] : req.params) {
    if (k == "mu_s") o.mu_s = v;
    else if (k == "mu_r") o.mu_r = v;
    else if (k == "restitution") o.restitution = v;
    else if (k == "wall_friction") o.wall_friction = v;
    else throw InputError("parameter = " + k + ": unknown (known: mu_s, mu_r, restitution, wall_friction)");
  }
  o.seed = req.seed;
  return o;
}

EvalResult eval_result_from_outcome(const experiment::RigOutcome& out) {
  EvalResult r;
  r.wall_seconds = out.wall_seconds;
  if (run_failed(r, out.status, "rig")) return r;
  auto take_angle = [&](const nlohmann::json& a, const std::string& key, const std::string& name) {
    if (!a.contains(key)) {
      r.not_measurable[name] = "not reported";
      return;
    }
    const auto& v = a.at(key);
    if (v.value("measurable", false) && v.at("deg").is_number()) r.values[name] = v.at("deg").get<double>();
    else r.not_measurable[name] = v.value("reason", std::string("not measurable"));
  };
  if (out.angles) {
    for (const char* k : {"alpha1", "alpha2", "beta1", "beta2"}) take_angle(*out.angles, k, k);
  } else {
    for (const char* k : {"alpha1", "alpha2", "beta1", "beta2"}) r.not_measurable[k] = "angle analysis unavailable";
  }
  if (out.settled_angles) {
    take_angle(*out.settled_angles, "left", "settled_left_deg");
    take_angle(*out.settled_angles, "right", "settled_right_deg");
  }
  r.values["middle_mass_kg"] = out.middle_mass_kg;
  if (out.discharge_time_s >= 0) r.values["discharge_time_s"] = out.discharge_time_s;
  else r.not_measurable["discharge_time_s"] = "no discharge phase";
  r.status = EvalResult::Status::ok;
  return r;
}

std::unique_ptr<Evaluator> make_rig_evaluator(const std::string& experiment_path, int threads) {
  return std::make_unique<RigEvaluator>(experiment_path, threads);
}

std::unique_ptr<Evaluator> make_engine_evaluator(const engines::Engine& engine, const std::string& experiment,
                                                 int threads) {
  if (engine.kind == engines::EngineKind::liggghts) return make_liggghts_evaluator(experiment, engine.options.np);
  return make_evaluator(experiment, threads);
}

std::string rig_experiment_hash(const std::string& text, const std::string& path, const std::string& engine_mark) {
  return content_hash(experiment::canonical_toml(text, path) + "\nangle_fit = " + analysis::kAngleFit + "\n" +
                      engine_mark);
}

void install_rig_evaluator() {
  auto& f = rig_evaluator_factory();
  if (!f) f = [](const std::string& path, int threads) { return make_rig_evaluator(path, threads); };
}

std::string legacy_experiment_hash(const std::string& experiment_path) {
  return content_hash(experiment::canonical_toml(read_file(experiment_path, "experiment"), experiment_path));
}

}  // namespace cs::calib
