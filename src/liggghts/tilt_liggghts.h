// cargoslip liggghts: the tilting box run on LIGGGHTS (`cargoslip tilt --engine liggghts`): write the
// box's deck, run `mpirun -np N liggghts`, read the phase-end, sample and snapshot dumps and the log
// back, and hand them to the same analysis and run folder as our engine's run_tilt
// (experiment::finish_tilt_run): the time series with the slide detector's samples, the displaced
// mass and the surface profiles from the same functions, summary.json with the same keys plus
// "engine", and a README.md in the run folder saying what LIGGGHTS does differently.
#pragma once
#include <string>
#include <vector>

#include "experiment/tilt_run.h"
#include "liggghts/rig_liggghts.h"
#include "liggghts/tilt_deck.h"

namespace cs::liggghts {

/// What the LIGGGHTS run cannot do as our engine does (summary.json engine.differences, the run
/// folder's README.md), for the deck as written.
std::vector<std::string> tilt_differences(const experiment::TiltExperiment& x, const TiltDeck& deck,
                                          const TiltDeckOptions& opt);

/// Run the tilting box on LIGGGHTS. Checkpoints (opt.checkpoint_every, opt.resume) are InputErrors
/// naming --engine; a LIGGGHTS failure is a runtime_error quoting its ERROR line (deck and log kept
/// beside the run folder).
experiment::TiltOutcome run_tilt_liggghts(const experiment::TiltExperiment& e, const experiment::RigOverrides& o,
                                          const experiment::TiltOptions& opt, const EngineOptions& eng,
                                          const TiltDeckOptions& deck = {});

}  // namespace cs::liggghts
