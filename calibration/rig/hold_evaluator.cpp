// cargoslip calibration: the hold evaluator (see hold_evaluator.h).
#include "calibration/rig/hold_evaluator.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "calibration/rig/resumable_run.h"
#include "calibration/run_database.h"
#include "common/error.h"
#include "common/files.h"
#include "experiment/toml_reader.h"

namespace cs::calib {
namespace fs = std::filesystem;
namespace {

experiment::HoldExperiment read_hold(const std::string& path, std::string* text) {
  *text = read_file(path, "hold experiment");
  require(experiment::is_hold_experiment_text(*text), "--hold", path,
          "not a hold experiment (its kind must be \"hold\"; predict runs the hold, not the rig)");
  return experiment::parse_hold_experiment(*text, path);
}

// The calibration's material, but mu_s and mu_r (the requests set them); the walls' rolling
// friction follows the particle's where the material file wrote them equal (the rig's walls took
// the particle's mu_r, calibration_output.cpp's material_toml).
nlohmann::json apply_calibration_material(experiment::HoldExperiment& h, const std::string& material_path) {
  if (material_path.empty())
    return {{"file", nullptr}, {"from", "the hold experiment's [materials]; mu_s and mu_r from each set"}};
  const experiment::MaterialFile m = experiment::read_material_file(material_path);
  experiment::apply_material(h, m);
  const bool follows = m.wall_rolling_friction == m.particle.rolling_friction;
  h.base.wall_rolling_from_particle = follows;
  return {{"file", material_path},
          {"from", "the calibration's material file; mu_s and mu_r from each set"},
          {"wall_rolling_friction", follows ? nlohmann::json("each set's mu_r (the material file's wall and particle "
                                                             "rolling friction are equal: the rig's walls took the "
                                                             "particle's)")
                                            : nlohmann::json(m.wall_rolling_friction)}};
}

std::string material_mark(const experiment::HoldExperiment& h) {
  const auto& e = h.base;
  std::ostringstream os;
  os.precision(17);
  os << "particle E=" << e.particle_material.youngs_modulus << " nu=" << e.particle_material.poisson_ratio
     << " e=" << e.particle_material.restitution << " rho=" << e.particle.density << "; wall E="
     << e.wall_material.youngs_modulus << " nu=" << e.wall_material.poisson_ratio << " e="
     << e.wall_material.restitution << " mu_s=" << e.wall_material.friction << " mu_r=";
  if (e.wall_rolling_from_particle) os << "particle";
  else os << e.wall_material.rolling_friction;
  return os.str();
}

std::string engine_mark(const engines::Engine& engine) {
  std::string m = engine.name;
  if (engine.kind == engines::EngineKind::liggghts) m += " np=" + std::to_string(engine.options.np);
  return m;
}

experiment::RigOverrides hold_overrides(const EvalRequest& req, int threads) {
  experiment::RigOverrides o;
  for (const auto& [k, v] : req.params) {
    if (k == "mu_s") o.mu_s = v;
    else if (k == "mu_r") o.mu_r = v;
    else throw InputError("parameter = " + k + ": the hold evaluator sets mu_s and mu_r only");
  }
  o.seed = req.seed;
  o.threads = threads;
  return o;
}

void take_onset(EvalResult& r, const nlohmann::json& s, const char* key, const char* name) {
  const nlohmann::json onset = s.value(key, nlohmann::json());
  if (onset.is_object() && onset.value("found", false) && onset["roll_angle_deg"].is_number())
    r.values[name] = onset["roll_angle_deg"].get<double>();
  else
    r.not_measurable[name] = std::string("no slip onset under the rule (summary.json's ") + key + ")";
}

}  // namespace

EvalResult eval_result_from_hold(const experiment::HoldOutcome& out) {
  EvalResult r;
  r.wall_seconds = out.wall_seconds;
  if (run_failed(r, out.status, "hold")) return r;
  const auto& s = out.summary;
  take_onset(r, s, "slip_onset", "onset_deg");
  take_onset(r, s, "slip_onset_above_baseline", "onset_above_baseline_deg");
  const auto& cog = s.at("centre_of_gravity");
  r.values["cog_shift_m"] = cog.at("shift_magnitude_m").get<double>();
  if (cog.contains("shift_at_max_roll_m") && cog["shift_at_max_roll_m"].is_number())
    r.values["cog_shift_at_max_roll_m"] = cog["shift_at_max_roll_m"].get<double>();
  r.values["moved_mass_kg"] = out.moved_mass;
  r.status = EvalResult::Status::ok;
  return r;
}

HoldEvaluator::HoldEvaluator(const std::string& hold_path, const std::string& material_path, engines::Engine engine,
                             int threads)
    : EngineRunEvaluator(hold_path, threads), engine_(std::move(engine)) {
  std::string text;
  hold_ = read_hold(hold_path, &text);
  material_ = apply_calibration_material(hold_, material_path);
  hash_ = content_hash(experiment::canonical_toml(text, hold_path) + "\nmaterial = " + material_mark(hold_) +
                       "\nthreads = " + std::to_string(threads_) + "\nengine = " + engine_mark(engine_) +
                       "\nhold quantities = onset_deg, onset_above_baseline_deg, cog_shift_m\n");
}

void HoldEvaluator::set_checkpoints(const std::string& dir, double every_s) {
  const RunCheckpoints cp = checked_checkpoints(dir, every_s);
  if (engine_.kind == engines::EngineKind::cargoslip) checkpoints_ = cp;
}

EvalResult HoldEvaluator::evaluate(const EvalRequest& req) {
  const experiment::RigOverrides o = hold_overrides(req, threads_);
  experiment::HoldOptions opt;
  opt.snapshots = false;
  opt.plots = false;
  opt.quiet = progress_every_ <= 0;
  opt.material = material_;
  return evaluate_resumable(
      opt, checkpoints_, "hold-" + content_hash(record_key(hash_, req.params, req.seed)),
      [&](const experiment::HoldOptions& x) { return engine_.run_hold(hold_, o, x); }, eval_result_from_hold);
}

}  // namespace cs::calib
