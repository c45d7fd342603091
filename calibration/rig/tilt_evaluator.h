// cargoslip calibration: the tilting-box evaluator, the IMSBC Code's tilting box (experiment files of
// kind = "tilt_box", experiment/tilt_run.h) behind the calibration's narrow interface: mu_s, mu_r
// (restitution, wall_friction) and a seed in, the slide angle by the file's rule out ("slide_deg"
// [deg]; not measurable, with why, where the rule found no slide in its search range). A joint
// calibration (calibration/joint.h) runs it beside the rig. install_tilt_evaluator() registers it in
// tilt_evaluator_factory().
#pragma once
#include <memory>
#include <string>

#include "calibration/evaluator.h"
#include "experiment/tilt_run.h"

namespace cs::calib {

/// A tilt outcome as the calibration sees it.
EvalResult eval_result_from_tilt(const experiment::TiltOutcome& out);

/// The hash under which a tilting box's runs are kept: its file's content without comments and
/// layout (experiment::canonical_toml; its kind = "tilt_box" included, so never a rig's) and the
/// slide rule's code version.
std::string tilt_experiment_hash(const std::string& text, const std::string& path);

/// An evaluator running the tilting box at experiment_path in-process with `threads` threads.
std::unique_ptr<Evaluator> make_tilt_evaluator(const std::string& experiment_path, int threads);

/// Set tilt_evaluator_factory() to make_tilt_evaluator (idempotent).
void install_tilt_evaluator();

}  // namespace cs::calib
