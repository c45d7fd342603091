// cargoslip CLI: the flags of the commands that start rig runs through an evaluator (`grid`,
// `calibrate`): each run's checkpoints and its progress lines.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "calibration/evaluator.h"

namespace cs::cli {

struct RigRunFlags {
  double checkpoint_every = 600;  // [s] of wall clock between checkpoints of a run
  bool no_checkpoints = false;
  double progress_every = 60;  // [s] of wall clock between progress lines of a run; 0: none

  void add_to(CLI::App* sub) {
    sub->add_option("--checkpoint-every", checkpoint_every,
                    "seconds of wall clock between checkpoints of each rig run (in <db>.checkpoints/): a killed "
                    "run, asked for again, resumes from its last one")
        ->capture_default_str();
    sub->add_flag("--no-checkpoints", no_checkpoints, "write no checkpoints of the rig runs");
    sub->add_option("--progress-every", progress_every,
                    "seconds of wall clock between the progress lines (stderr) of each rig run in flight, each "
                    "starting with its parameters and seed; 0: none")
        ->capture_default_str();
  }
  /// Checkpoints in <db>.checkpoints/ (unless --no-checkpoints) and progress lines, as asked.
  void apply(calib::Evaluator& ev, const std::string& db) const {
    if (!no_checkpoints) ev.set_checkpoints(db + ".checkpoints", checkpoint_every);
    ev.set_progress(progress_every);
  }
};

}  // namespace cs::cli
