// cargoslip liggghts: the hold roll run on LIGGGHTS (`cargoslip hold --engine liggghts`): write the
// hold's deck, run `mpirun -np N liggghts`, read the phase-end, sample and snapshot dumps and the
// log back, and hand them to the same analysis and run folder as our engine's run_hold
// (experiment::finish_hold_run): time series, slip onset, failure surface, centre of gravity.
#pragma once
#include "experiment/hold_run.h"
#include "liggghts/hold_deck.h"
#include "liggghts/rig_liggghts.h"

namespace cs::liggghts {

/// Run the hold on LIGGGHTS. The time series is sampled from the sample dumps (every
/// at_rest.check_interval, all phases unless deck.samples_all_phases is false); a LIGGGHTS failure
/// is a runtime_error quoting its ERROR line (deck and log kept beside the run folder).
experiment::HoldOutcome run_hold_liggghts(const experiment::HoldExperiment& e, const experiment::RigOverrides& o,
                                          const experiment::HoldOptions& opt, const EngineOptions& eng,
                                          const HoldDeckOptions& deck = {});

}  // namespace cs::liggghts
