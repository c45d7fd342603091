// cargoslip engines: the one door to the two engines that run the rig, the hold and the tilting box: our engine
// ("cargoslip": experiment/rig_run.h, experiment/hold_run.h) and LIGGGHTS 3.8 ("liggghts":
// src/liggghts/, each run `mpirun -np N liggghts`). A command turns its --engine name into an Engine
// here and runs through it, never asking which engine it holds; the calibration's evaluator of an
// engine is made in calibration/rig/rig_evaluator.h (make_engine_evaluator).
#pragma once
#include <string>
#include <vector>

#include "experiment/hold_run.h"
#include "experiment/rig_run.h"
#include "experiment/tilt_run.h"

namespace cs::engines {

enum class EngineKind { cargoslip, liggghts };

struct EngineOptions {
  int np = 1;                           // MPI ranks of each LIGGGHTS run (LIGGGHTS only)
  bool hold_samples_all_phases = true;  // LIGGGHTS hold deck: time-series dumps in all phases, or the roll only
  bool tilt_samples_all_phases = true;  // LIGGGHTS tilt deck: time-series dumps in all phases, or the tilt only
};

struct Engine {
  std::string name;  // as --engine names it
  EngineKind kind = EngineKind::cargoslip;
  EngineOptions options;

  /// What a run folder's default name ends with: "" for our engine, "-liggghts".
  std::string run_folder_suffix() const;
  /// The rig run (fill, settle, gate, discharge, measure) and its run folder. Checkpoints
  /// (checkpoint_every, resume) are our engine's only: asked of LIGGGHTS, an InputError naming --engine.
  experiment::RigOutcome run_rig(const experiment::Experiment& e, const experiment::RigOverrides& o,
                                 const experiment::RunOptions& opt) const;
  /// The hold run (load, settle, roll) and its run folder; checkpoints as for run_rig.
  experiment::HoldOutcome run_hold(const experiment::HoldExperiment& e, const experiment::RigOverrides& o,
                                   const experiment::HoldOptions& opt) const;
  /// The tilting box (pour, settle, strike off, tilt) and its run folder; checkpoints as for run_rig.
  experiment::TiltOutcome run_tilt(const experiment::TiltExperiment& e, const experiment::RigOverrides& o,
                                   const experiment::TiltOptions& opt) const;
};

/// The names --engine knows, in the order the error lists them: cargoslip, liggghts.
const std::vector<std::string>& engine_names();

/// The engine of that name; any other name: InputError "--engine = NAME: unknown engine (known:
/// cargoslip, liggghts)".
Engine engine(const std::string& name, const EngineOptions& options = {});

}  // namespace cs::engines
