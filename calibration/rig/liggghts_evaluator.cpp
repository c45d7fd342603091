// cargoslip calibration: the LIGGGHTS rig evaluator (see liggghts_evaluator.h).
#include "calibration/rig/liggghts_evaluator.h"

#include "calibration/rig/rig_evaluator.h"
#include "common/error.h"
#include "common/files.h"
#include "liggghts/rig_liggghts.h"
#include "liggghts/tools.h"

namespace cs::calib {

namespace {

class LiggghtsRigEvaluator : public Evaluator {
 public:
  LiggghtsRigEvaluator(const std::string& path, int np)
      : experiment_(experiment::read_experiment(path)),
        // Our engine's hash marked with the engine: the two engines' runs of one experiment never
        // mix in a run database (nor, as for ours, runs measured with different fits).
        hash_(rig_experiment_hash(read_file(path, "experiment file"), path, "\n#engine=liggghts")),
        np_(np), path_(path) {
    (void)liggghts::find_tools();  // say now, not at the first run, when a tool is missing
  }
  EvalResult evaluate(const EvalRequest& req) override {
    const experiment::RigOverrides o = overrides_from_request(req);
    experiment::RunOptions opt;
    opt.quiet = true;
    opt.snapshots = false;
    opt.save_state_after = "";
    try {
      return eval_result_from_outcome(liggghts::run_rig_liggghts(experiment_, o, opt, {np_, false}));
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      EvalResult out;
      out.message = e.what();
      return out;
    }
  }
  std::string experiment_hash() const override { return hash_; }
  std::vector<std::string> parameter_names() const override { return {"mu_s", "mu_r", "restitution", "wall_friction"}; }
  std::map<std::string, double> base_material() const override { return base_material_of(experiment_); }
  std::string experiment_name() const override { return path_; }

 private:
  experiment::Experiment experiment_;
  std::string hash_;
  int np_;
  std::string path_;
};

}  // namespace

std::unique_ptr<Evaluator> make_liggghts_evaluator(const std::string& path, int np) {
  require(np >= 1, "np", np, "must be >= 1");
  return std::make_unique<LiggghtsRigEvaluator>(path, np);
}

}  // namespace cs::calib
