// cargoslip calibration: the one narrow interface between the calibration and whatever runs
// the rig ("run this experiment with these parameters and this seed, give me the angles"),
// and the hook through which the CLI obtains the real rig evaluator once it exists.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace cs::calib {

struct EvalRequest {
  std::map<std::string, double> params;  // e.g. mu_s, mu_r [-]
  std::uint64_t seed = 1;
};

struct EvalResult {
  enum class Status { ok, failed };
  Status status = Status::failed;
  std::string message;
  // "alpha1","alpha2","beta1","beta2" [deg], extras: "middle_mass_kg","discharge_time_s",
  // "settled_left_deg","settled_right_deg"
  std::map<std::string, double> values;
  std::map<std::string, std::string> not_measurable;  // quantity -> reason
  double wall_seconds = 0;
};

/// "ok" or "failed", as the run database, the CSVs and the JSON outputs write a status.
inline const char* status_name(EvalResult::Status s) { return s == EvalResult::Status::ok ? "ok" : "failed"; }
/// An evaluation's result as JSON ({status, message, values, not_measurable, wall_seconds}) and back.
nlohmann::json result_to_json(const EvalResult& r);
EvalResult result_from_json(const nlohmann::json& j);

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual EvalResult evaluate(const EvalRequest&) = 0;   // must be thread-safe for distinct requests
  virtual std::string experiment_hash() const = 0;       // identifies the experiment (its content without comments and layout)
  virtual std::vector<std::string> parameter_names() const = 0;  // which may be set: mu_s, mu_r, ...
  /// Where an evaluator whose runs can be checkpointed keeps the checkpoints of unfinished runs
  /// (one folder per request under `dir`), written every `every_s` seconds of wall clock: a
  /// killed calibration or grid, run again, resumes its unfinished evaluations from there.
  /// Evaluators that cannot checkpoint ignore it.
  virtual void set_checkpoints(const std::string& /*dir*/, double /*every_s*/) {}
  /// Progress lines on stderr from each run in flight (phase, simulated time, particles, kinetic
  /// energy, time left; phase starts and ends), every `every_s` seconds of wall clock, each line
  /// starting with the run's parameters and seed; 0: none (the default). Evaluators whose runs
  /// report no progress ignore it.
  virtual void set_progress(double /*every_s*/) {}
  /// The material the experiment runs with before a request's parameters are applied. The
  /// material file a calibration hands to the hold run takes from it everything the calibration
  /// does not set: "youngs_modulus" [Pa], "poisson_ratio", "density" [kg/m^3], "restitution",
  /// "mu_s", "mu_r", "wall_friction", and "wall_rolling_friction" unless the particle's mu_r
  /// applies at the walls too. Empty where the evaluator does not know it.
  virtual std::map<std::string, double> base_material() const { return {}; }
  /// The kind of experiment it runs, as its experiment file's `kind` says: "rig" (the default;
  /// the analytic "synthetic" too), "tilt_box" (the tilting box and "synthetic-tilt"), "hold". The
  /// run database keeps it with every run.
  virtual std::string kind() const { return "rig"; }
  /// The experiment as named (its file's path, or the analytic model's name), for the run database;
  /// empty where the evaluator does not know it.
  virtual std::string experiment_name() const { return {}; }
};

using EvaluatorFactory =
    std::function<std::unique_ptr<Evaluator>(const std::string& experiment_path, int threads)>;

/// The settable global through which the rig evaluator is provided (set by the layer that
/// knows the experiment room, e.g. at static-initialisation time in the CLI). Empty until then.
EvaluatorFactory& rig_evaluator_factory();
/// The same for the tilting box (experiment files of kind = "tilt_box"): its result is the slide
/// angle, "slide_deg" [deg].
EvaluatorFactory& tilt_evaluator_factory();

/// True for "synthetic" and "synthetic:key=value,..." (see synthetic_evaluator.h): the names of
/// the analytic stand-in, not of a file. A file merely named "synthetic-rig.toml" is a file.
bool is_synthetic_experiment(const std::string& experiment);
/// True for "synthetic-tilt" and "synthetic-tilt:key=value,...": the analytic stand-in for the
/// tilting box (SyntheticTiltEvaluator).
bool is_synthetic_tilt_experiment(const std::string& experiment);
/// Either analytic stand-in: a name, not a file.
bool is_analytic_experiment(const std::string& experiment);

/// The experiment kinds a calibration can fit, and the quantities each reports, in canonical order:
/// "rig" (known_quantities()) and "tilt_box" (tilt_quantities()).
const std::vector<std::string>& calibration_kinds();
const std::vector<std::string>& quantities_of_kind(const std::string& kind);
/// The kind of an experiment: "rig" for "synthetic", "tilt_box" for "synthetic-tilt", else its
/// file's `kind` key. InputError naming the file (and the `kind` field and its value) when the file
/// cannot be read, has no kind, or has a kind no calibration can fit.
std::string experiment_kind(const std::string& experiment);

/// A synthetic experiment (is_synthetic_experiment) gives the analytic SyntheticRigEvaluator,
/// "synthetic-tilt" the SyntheticTiltEvaluator; a file goes by its kind (experiment_kind) to
/// rig_evaluator_factory() or tilt_evaluator_factory(), and if that is unset: InputError
/// "experiment = <path>: rig evaluator not available ...".
std::unique_ptr<Evaluator> make_evaluator(const std::string& experiment, int threads);

/// "mu_r=0.625 mu_s=0.625 seed=101": an evaluation's parameters (%.4g) and seed, for log lines.
std::string describe_request(const std::map<std::string, double>& params, std::uint64_t seed);

/// 64-bit FNV-1a of a text as 16 hex digits: the experiment hash helper for implementers.
std::string content_hash(const std::string& text);

/// The quantity names the rig reports, in the canonical order (four angles, then extras).
const std::vector<std::string>& known_quantities();
bool is_angle(const std::string& quantity);
/// The tilting box's: "slide_deg", the slide angle by the file's rule [deg].
const std::vector<std::string>& tilt_quantities();

}  // namespace cs::calib
