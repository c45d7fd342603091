// cargoslip calibration: the hold evaluator, the real hold run (experiment/hold_run.h) behind the
// calibration's one narrow interface (calibration/evaluator.h), for a prediction (calibration/
// predict.h): mu_s, mu_r and a seed in; the slip onset under both detectors and the centre of
// gravity's shift out (predict.h's hold_quantities()). It runs through the engine door
// (engines/engines.h) and checkpoints each run of our engine so that a killed prediction resumes it.
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/evaluator.h"
#include "calibration/rig/resumable_run.h"
#include "engines/engines.h"
#include "experiment/hold_experiment.h"
#include "experiment/hold_run.h"

namespace cs::calib {

/// A hold outcome as the prediction sees it: onset_deg, onset_above_baseline_deg, cog_shift_m
/// (and cog_shift_at_max_roll_m, moved_mass_kg); an onset not found is not measurable, with why.
EvalResult eval_result_from_hold(const experiment::HoldOutcome& out);

class HoldEvaluator final : public EngineRunEvaluator {
 public:
  /// The hold experiment at hold_path (InputError "--hold = PATH: ..." unless kind = "hold"), with
  /// the calibration's material file applied where material_path is not empty: everything but mu_s
  /// and mu_r comes from it, and its wall rolling friction, where it equals its particle rolling
  /// friction (the rig's walls took the particle's), follows each request's mu_r.
  HoldEvaluator(const std::string& hold_path, const std::string& material_path, engines::Engine engine, int threads);

  EvalResult evaluate(const EvalRequest& req) override;
  /// The hold's content (experiment::canonical_toml), its material but mu_s and mu_r, the threads
  /// and the engine (with its ranks): the key of its runs with mu_s, mu_r and the seed.
  std::string experiment_hash() const override { return hash_; }
  std::vector<std::string> parameter_names() const override { return {"mu_s", "mu_r"}; }
  /// Our engine's runs only (LIGGGHTS runs cannot checkpoint).
  void set_checkpoints(const std::string& dir, double every_s) override;
  /// Where the material came from and what follows the requests, for prediction.json.
  const nlohmann::json& material() const { return material_; }
  std::string kind() const override { return "hold"; }

 private:
  experiment::HoldExperiment hold_;
  engines::Engine engine_;
  std::string hash_;
  nlohmann::json material_;
};

}  // namespace cs::calib
