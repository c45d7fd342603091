// cargoslip calibration: stand-ins for the DEM rig. SyntheticRigEvaluator is a smooth analytic
// angle model of (mu_s, mu_r[, restitution, wall_friction]) that follows the trends of the
// paper's Figure 10 (all angles rise with both frictions and saturate; the shear angles are
// weakly sensitive to mu_r, the repose angles strongly), plus seeded Gaussian replicate noise.
// FunctionEvaluator wraps any function (tests, analytic problems).
#pragma once
#include <atomic>
#include <functional>

#include "calibration/evaluator.h"

namespace cs::calib {

struct SyntheticConfig {
  double noise_deg = 0.6;          // replicate standard deviation of every angle [deg]
  double mass_noise_kg = 30.0;     // of middle_mass_kg
  double time_noise_s = 0.25;      // of discharge_time_s
  double unmeasurable_below = 0;   // mu_s below this: alpha1/alpha2 "not measurable" (0 = never)
  bool degenerate = false;         // every quantity depends on mu_s + mu_r only (valley test)
  double delay_ms = 0;             // sleep per evaluation (to mimic a costly run)
  /// "noise=0.6,degenerate=1,..." (InputError on an unknown key or a bad value).
  static SyntheticConfig parse(const std::string& spec);
  std::string canonical() const;
};

class SyntheticRigEvaluator : public Evaluator {
 public:
  explicit SyntheticRigEvaluator(SyntheticConfig cfg = {}) : cfg_(cfg) {}
  EvalResult evaluate(const EvalRequest& req) override;
  std::string experiment_hash() const override;
  std::vector<std::string> parameter_names() const override {
    return {"mu_s", "mu_r", "restitution", "wall_friction"};
  }
  /// The model's values where a request sets none (mu_s, mu_r 0.5; restitution, wall friction
  /// 0.3) and Table 2's modulus, Poisson's ratio and density; mu_r applies at the walls too.
  std::map<std::string, double> base_material() const override;
  std::string experiment_name() const override { return "synthetic"; }
  /// The noise-free model (the mean over infinitely many seeds), for tests.
  std::map<std::string, double> mean(const std::map<std::string, double>& params) const;
  const SyntheticConfig& config() const { return cfg_; }
  long calls() const { return calls_.load(); }

 private:
  SyntheticConfig cfg_;
  std::atomic<long> calls_{0};
};

/// The analytic stand-in for the tilting box ("synthetic-tilt[:key=value,...]"): the slide angle
///   slide_deg = 22 + 30 g(mu_s, 0.4) + 3 g(mu_r, 0.5) + 2 (wall_friction - 0.3),  g(x, k) = 1 - exp(-x/k),
/// mainly a function of mu_s (its contours run across the synthetic rig's valley, which its
/// repose angles' mu_r dependence shapes), plus seeded Gaussian replicate noise (its own stream: the
/// same seed at the same point is another packing than the rig's). Not a measured law: a test bed.
struct SyntheticTiltConfig {
  double noise_deg = 0.5;  // replicate standard deviation of the slide angle [deg]
  double delay_ms = 0;     // sleep per evaluation
  /// "noise=0.5,delay_ms=10" (InputError on an unknown key or a bad value).
  static SyntheticTiltConfig parse(const std::string& spec);
  std::string canonical() const;
};

class SyntheticTiltEvaluator : public Evaluator {
 public:
  explicit SyntheticTiltEvaluator(SyntheticTiltConfig cfg = {}) : cfg_(cfg) {}
  EvalResult evaluate(const EvalRequest& req) override;
  std::string experiment_hash() const override;
  std::vector<std::string> parameter_names() const override {
    return {"mu_s", "mu_r", "restitution", "wall_friction"};
  }
  std::map<std::string, double> base_material() const override;
  std::string kind() const override { return "tilt_box"; }
  std::string experiment_name() const override { return "synthetic-tilt"; }
  /// The noise-free model, for tests.
  std::map<std::string, double> mean(const std::map<std::string, double>& params) const;
  long calls() const { return calls_.load(); }

 private:
  SyntheticTiltConfig cfg_;
  std::atomic<long> calls_{0};
};

class FunctionEvaluator : public Evaluator {
 public:
  using Fn = std::function<EvalResult(const EvalRequest&)>;
  FunctionEvaluator(std::vector<std::string> names, std::string hash, Fn fn)
      : names_(std::move(names)), hash_(std::move(hash)), fn_(std::move(fn)) {}
  EvalResult evaluate(const EvalRequest& req) override { return fn_(req); }
  std::string experiment_hash() const override { return hash_; }
  std::vector<std::string> parameter_names() const override { return names_; }

 private:
  std::vector<std::string> names_;
  std::string hash_;
  Fn fn_;
};

}  // namespace cs::calib
