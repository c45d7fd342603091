// cargoslip calibration: the tilting-box evaluator (see tilt_evaluator.h).
#include "calibration/rig/tilt_evaluator.h"

#include "calibration/rig/resumable_run.h"
#include "calibration/rig/rig_evaluator.h"
#include "calibration/run_database.h"
#include "common/angle_units.h"
#include "common/error.h"
#include "common/files.h"
#include "experiment/toml_reader.h"

namespace cs::calib {
namespace {

class TiltEvaluator final : public EngineRunEvaluator {
 public:
  TiltEvaluator(const std::string& path, int threads) : EngineRunEvaluator(path, threads) {
    const std::string text = read_file(path, "experiment");
    experiment_ = experiment::parse_tilt_experiment(text, path);  // (InputError unless kind = "tilt_box")
    experiment_.base.source = path;
    hash_ = tilt_experiment_hash(text, path);
  }

  EvalResult evaluate(const EvalRequest& req) override {
    experiment::RigOverrides o = overrides_from_request(req);
    o.threads = threads_;
    experiment::TiltOptions opt;
    opt.quiet = progress_every_ <= 0;
    opt.snapshots = false;
    opt.plots = false;
    return evaluate_resumable(
        opt, checkpoints_, "tilt-" + content_hash(record_key(hash_, req.params, req.seed)),
        [&](const experiment::TiltOptions& x) { return experiment::run_tilt(experiment_, o, x); },
        eval_result_from_tilt);
  }

  std::string experiment_hash() const override { return hash_; }
  std::map<std::string, double> base_material() const override { return base_material_of(experiment_.base); }
  std::string kind() const override { return "tilt_box"; }

 private:
  experiment::TiltExperiment experiment_;
  std::string hash_;
};

}  // namespace

EvalResult eval_result_from_tilt(const experiment::TiltOutcome& out) {
  EvalResult r;
  r.wall_seconds = out.wall_seconds;
  if (run_failed(r, out.status, "tilt")) return r;
  if (out.slide.found) {
    r.values["slide_deg"] = rad2deg(out.slide.angle);
  } else {
    const auto j = out.slide.to_json();
    r.not_measurable["slide_deg"] = j.value("reason", std::string("no slide by the file's rule in its search range"));
  }
  r.status = EvalResult::Status::ok;
  return r;
}

std::string tilt_experiment_hash(const std::string& text, const std::string& path) {
  return content_hash(experiment::canonical_toml(text, path) + "\nslide_rule = tilt-slide-v1\n");
}

std::unique_ptr<Evaluator> make_tilt_evaluator(const std::string& experiment_path, int threads) {
  return std::make_unique<TiltEvaluator>(experiment_path, threads);
}

void install_tilt_evaluator() {
  auto& f = tilt_evaluator_factory();
  if (!f) f = [](const std::string& path, int threads) { return make_tilt_evaluator(path, threads); };
}

}  // namespace cs::calib
