// cargoslip calibration: several measured files, one calibration (issue 33, "joint calibration").
// Each file names its experiment (a rig, a tilting box, or an analytic stand-in); the targets are
// keyed by (experiment, target): the same experiment named by two files is one experiment (one
// evaluator, one set of runs), the same target of the same experiment in two files an error naming
// both. With one experiment the targets keep their plain names (alpha1, ...) and the calibration
// is exactly the one-file calibration; with several, each target's name is qualified by its
// experiment's label, "rig/alpha1", "tilt-box/slide_deg" (the label: the experiment file's stem or
// the analytic model's name, made unique), and one chi2 sums them all.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/measured.h"
#include "calibration/objective.h"

namespace cs::calib {

struct JointExperiment {
  std::string experiment;  // what the evaluator is made from: the path as the first file resolves it, or the analytic name
  std::string kind;        // "rig" or "tilt_box"
  std::string label;       // qualifies its targets' names with several experiments; empty with one
  std::vector<std::filesystem::path> files;  // the measured files naming it
};

struct JointTarget {
  std::size_t experiment = 0;  // index into JointMeasured::experiments
  std::string quantity;        // as the experiment reports it: "alpha1", "slide_deg"
  std::string name;            // in the calibration: quantity, or "label/quantity" with several experiments
  Target target;
  std::filesystem::path file;  // the measured file that gives it
};

struct JointMeasured {
  std::vector<MeasuredAngles> files;
  std::vector<JointExperiment> experiments;  // in the order the files first name them
  std::vector<JointTarget> targets;          // experiment by experiment, each in its kind's canonical order
  // One MeasuredAngles for the rest of the calibration: the targets under their names, the first
  // experiment's name and path, the truth (the files' truths agree; a seed only where all give the
  // same), the first file as source. With one file: that file, as read.
  MeasuredAngles merged;
  bool joint() const { return experiments.size() > 1; }
  /// The experiment index of a target's name (merged.targets' key); npos if none.
  std::size_t experiment_of(const std::string& name) const;
};

/// Joins measured files (each read with read_measured_for_calibration, so its kind is known).
/// InputError: no file; two files giving the same target of the same experiment (naming both
/// files); truths that disagree (naming both files and the parameter).
JointMeasured join_measured(std::vector<MeasuredAngles> files);

/// The objective over the targets named (empty: all, in JointMeasured::targets' order): a name is a
/// target's name ("rig/alpha1") or its plain quantity ("alpha1": that quantity of every experiment
/// that has it). With one experiment: make_objective(j.merged, ...), every target of experiment 0.
/// InputError for a name no file gives, or one named twice.
Objective make_objective(const JointMeasured& j, const std::vector<std::string>& targets, Scatter scatter);

/// The experiment's identity: an analytic name as it is, a file's normal absolute path.
std::string experiment_identity(const std::string& experiment);

}  // namespace cs::calib
