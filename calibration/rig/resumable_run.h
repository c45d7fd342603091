// cargoslip calibration: one run behind an evaluator that checkpoints (the rig's, the tilting box's
// and the hold's evaluators: rig_evaluator.cpp, tilt_evaluator.cpp, hold_evaluator.cpp): its folder under the checkpoints' folder, a
// resume from the checkpoint where an earlier, killed process left one, the folder's removal once
// the database holds the result, and a failed run as a failed result.
#pragma once
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "calibration/evaluator.h"
#include "common/error.h"
#include "common/files.h"
#include "experiment/checkpoint.h"

namespace cs::calib {

/// run(opt) after trying run(opt with resume) where `folder`'s partial folder holds a checkpoint;
/// a checkpoint that does not fit (another code version's, a damaged file: an InputError) is
/// dropped and the run made afresh. *resumed says which.
template <class Options, class Run>
auto run_resuming(const std::optional<std::filesystem::path>& folder, const Options& opt, Run run, bool* resumed) {
  *resumed = false;
  if (folder && std::filesystem::exists(experiment::checkpoint_path(*folder))) {
    Options again = opt;
    again.resume = true;
    try {
      auto out = run(again);
      *resumed = true;
      return out;
    } catch (const InputError&) {
      // does not fit: run afresh below
    }
  }
  return run(opt);
}

/// Remove a run's folder and its partial folder (the result is in the database).
inline void remove_run_folder(const std::filesystem::path& f) {
  std::error_code ec;
  std::filesystem::remove_all(f, ec);
  std::filesystem::remove_all(RunFolder::partial_path(f), ec);
}

/// Where an evaluator keeps its unfinished runs' checkpoints (empty: none) and how often it writes them.
struct RunCheckpoints {
  std::filesystem::path dir;
  double every_s = 600;
};

/// Evaluator::set_checkpoints' and set_progress' intervals, checked (InputError naming the flag).
inline RunCheckpoints checked_checkpoints(const std::string& dir, double every_s) {
  require(std::isfinite(every_s) && every_s >= 0, "--checkpoint-every", every_s, "must be >= 0 seconds");
  return {dir, every_s};
}
inline double checked_progress_interval(double every_s) {
  require(std::isfinite(every_s) && every_s >= 0, "--progress-every", every_s, "must be >= 0 seconds");
  return every_s;
}

/// What the evaluators of one experiment run share (the rig's, the tilting box's and the hold's): the
/// experiment file they were made from, the threads of each run, where an unfinished run keeps its
/// checkpoints and how often it reports progress, and the parameters a request may set (the hold's
/// evaluator narrows them to mu_s and mu_r).
class EngineRunEvaluator : public Evaluator {
 public:
  EngineRunEvaluator(std::string path, int threads) : path_(std::move(path)), threads_(threads) {}
  std::vector<std::string> parameter_names() const override {
    return {"mu_s", "mu_r", "restitution", "wall_friction"};
  }
  std::string experiment_name() const override { return path_; }
  void set_checkpoints(const std::string& dir, double every_s) override {
    checkpoints_ = checked_checkpoints(dir, every_s);
  }
  void set_progress(double every_s) override { progress_every_ = checked_progress_interval(every_s); }

 protected:
  std::string path_;
  int threads_;
  RunCheckpoints checkpoints_;  // dir empty: none
  double progress_every_ = 0;   // 0: quiet
};

/// A run that did not end "ok": r failed with "<what> run: <status>" (true); r as it was otherwise.
inline bool run_failed(EvalResult& r, const std::string& status, const std::string& what) {
  if (status == "ok") return false;
  r.status = EvalResult::Status::failed;
  r.message = what + " run: " + status;
  return true;
}

/// One evaluation: run(opt) in cp.dir / folder_name with checkpoints where cp.dir is set (resumed
/// where one is there, the folder removed at the end), its outcome as to_result makes it; an
/// InputError passes (bad parameters are the caller's error), any other exception is a failed run.
template <class Options, class Run, class ToResult>
EvalResult evaluate_resumable(Options opt, const RunCheckpoints& cp, const std::string& folder_name, Run run,
                              ToResult to_result) {
  std::optional<std::filesystem::path> folder;
  if (!cp.dir.empty()) {
    // One folder per request; the run's checkpoint lives in its partial folder until it ends.
    folder = cp.dir / folder_name;
    opt.out_dir = folder;
    opt.checkpoint_every = cp.every_s;
  }
  try {
    bool resumed = false;
    const auto out = run_resuming(folder, opt, run, &resumed);
    if (folder) remove_run_folder(*folder);
    EvalResult r = to_result(out);
    if (resumed && r.message.empty()) r.message = "resumed from a checkpoint";
    return r;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    EvalResult r;
    r.status = EvalResult::Status::failed;
    r.message = e.what();
    return r;
  }
}

}  // namespace cs::calib
