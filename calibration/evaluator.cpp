// cargoslip calibration: the evaluator registry (rig factory hook) and small helpers.
#include "calibration/evaluator.h"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "calibration/synthetic_evaluator.h"
#include "common/error.h"
#include "common/files.h"
#include "common/hash.h"

namespace cs::calib {

EvaluatorFactory& rig_evaluator_factory() {
  static EvaluatorFactory f;
  return f;
}

EvaluatorFactory& tilt_evaluator_factory() {
  static EvaluatorFactory f;
  return f;
}

bool is_synthetic_experiment(const std::string& experiment) {
  return experiment == "synthetic" || experiment.rfind("synthetic:", 0) == 0;
}

bool is_synthetic_tilt_experiment(const std::string& experiment) {
  return experiment == "synthetic-tilt" || experiment.rfind("synthetic-tilt:", 0) == 0;
}

bool is_analytic_experiment(const std::string& experiment) {
  return is_synthetic_experiment(experiment) || is_synthetic_tilt_experiment(experiment);
}

const std::vector<std::string>& calibration_kinds() {
  static const std::vector<std::string> k = {"rig", "tilt_box"};
  return k;
}

const std::vector<std::string>& quantities_of_kind(const std::string& kind) {
  if (kind == "tilt_box") return tilt_quantities();
  if (kind == "rig") return known_quantities();
  throw InputError("kind = \"" + kind + "\": not an experiment kind a calibration can fit (known: \"rig\", \"tilt_box\")");
}

std::string experiment_kind(const std::string& experiment) {
  if (is_synthetic_experiment(experiment)) return "rig";
  if (is_synthetic_tilt_experiment(experiment)) return "tilt_box";
  const std::string text = read_file(experiment, "experiment");
  toml::table root;
  try {
    root = toml::parse(text, experiment);
  } catch (const toml::parse_error& e) {
    throw InputError("experiment = " + experiment + ": TOML error: " + std::string(e.description()) + " (line " +
                     std::to_string(e.source().begin.line) + ")");
  }
  auto kind = root["kind"].value<std::string>();
  if (!kind) throw InputError("experiment = " + experiment + ": kind: missing (the experiment file must say its kind)");
  const auto& known = calibration_kinds();
  if (std::find(known.begin(), known.end(), *kind) == known.end())
    throw InputError("experiment = " + experiment + ": kind = \"" + *kind +
                     "\": not an experiment kind a calibration can fit (known: \"rig\", \"tilt_box\"; or the analytic "
                     "\"synthetic\", \"synthetic-tilt\")");
  return *kind;
}

std::unique_ptr<Evaluator> make_evaluator(const std::string& experiment, int threads) {
  if (is_synthetic_experiment(experiment)) {
    SyntheticConfig cfg = SyntheticConfig::parse(experiment == "synthetic" ? "" : experiment.substr(10));
    return std::make_unique<SyntheticRigEvaluator>(cfg);
  }
  if (is_synthetic_tilt_experiment(experiment)) {
    SyntheticTiltConfig cfg =
        SyntheticTiltConfig::parse(experiment == "synthetic-tilt" ? "" : experiment.substr(15));
    return std::make_unique<SyntheticTiltEvaluator>(cfg);
  }
  auto& f = rig_evaluator_factory();
  auto& t = tilt_evaluator_factory();
  // Only where a tilt evaluator is installed is the file's kind read: a build (or test) with the rig
  // evaluator alone hands every file to it, as before, and the rig evaluator checks the kind itself.
  if (t && experiment_kind(experiment) == "tilt_box") return t(experiment, threads);
  if (!f)
    throw InputError("experiment = " + experiment +
                     ": rig evaluator not available in this build (use --experiment synthetic to exercise "
                     "the pipeline with the analytic model)");
  return f(experiment, threads);
}

std::string describe_request(const std::map<std::string, double>& params, std::uint64_t seed) {
  std::string p;
  char buf[96];
  for (auto& [k, v] : params) {
    std::snprintf(buf, sizeof buf, "%s=%.4g ", k.c_str(), v);
    p += buf;
  }
  std::snprintf(buf, sizeof buf, "seed=%llu", static_cast<unsigned long long>(seed));
  return p + buf;
}

std::string content_hash(const std::string& text) { return fnv1a_hex(text); }

const std::vector<std::string>& known_quantities() {
  static const std::vector<std::string> q = {"alpha1",         "alpha2",           "beta1",
                                             "beta2",          "middle_mass_kg",   "discharge_time_s",
                                             "settled_left_deg", "settled_right_deg"};
  return q;
}

const std::vector<std::string>& tilt_quantities() {
  static const std::vector<std::string> q = {"slide_deg"};
  return q;
}

bool is_angle(const std::string& q) { return q == "alpha1" || q == "alpha2" || q == "beta1" || q == "beta2"; }

nlohmann::json result_to_json(const EvalResult& r) {
  return {{"status", status_name(r.status)},
          {"message", r.message},
          {"values", r.values},
          {"not_measurable", r.not_measurable},
          {"wall_seconds", r.wall_seconds}};
}

EvalResult result_from_json(const nlohmann::json& j) {
  EvalResult r;
  r.status = j.value("status", "failed") == "ok" ? EvalResult::Status::ok : EvalResult::Status::failed;
  r.message = j.value("message", "");
  r.values = j.value("values", std::map<std::string, double>{});
  r.not_measurable = j.value("not_measurable", std::map<std::string, std::string>{});
  r.wall_seconds = j.value("wall_seconds", 0.0);
  return r;
}

}  // namespace cs::calib
