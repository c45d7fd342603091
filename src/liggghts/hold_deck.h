// cargoslip liggghts: a hold experiment (kind "hold") as a LIGGGHTS 3.8 input deck: the hold's walls
// as one STL mesh (fix mesh/surface + fix wall/gran mesh), the roll as fix move/mesh about the roll
// axis, a periodic y boundary for a fore-aft slice, the loading stream whose insertion region follows
// the pile (re-created every spout update from a compute reduce/region of the pile top), the
// phases with the rig deck's CS_* log markers, and dumps: snapshots, time-series samples, phase ends.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiment/hold_experiment.h"
#include "liggghts/deck.h"

namespace cs::liggghts {

struct HoldDeckOptions {
  bool snapshots = true;            // a dump every output.snapshot_interval (snapshots/snap.*.dump)
  bool samples = true;              // time-series dumps every at_rest.check_interval (samples/sample.*.dump)
  bool samples_all_phases = true;   // false: samples in the roll phase only (full-size runs)
  // [s] loading: the insertion region follows the pile this often (whole batches); "time" phases
  // run in `run` chunks this long (each LIGGGHTS run has a setup: ~1.5 s on one core for the full
  // hold's domain, so runs are few and long).
  double chunk_interval = 0.5;
  std::int64_t stop_after_steps = -1;  // >= 0: the deck ends after this many steps (acceptance checks)
};

struct HoldDeck : Deck {
  std::int64_t sample_steps = 0;        // steps between time-series samples
  std::int64_t spout_batches = 0;       // insertion batches between spout updates
  std::int64_t chunk_steps = 0;         // steps per run in "time" phases (>= check_steps)
  std::int64_t out_steps = 0, back_steps = 0;  // the roll's legs, in steps
  double rate_out = 0, rate_back = 0;   // constant profile: the legs' angular speeds [rad/s]
  std::string sample_pattern = "samples/sample.*.dump";
  std::string mesh_fix = "hold_mesh";
};

/// Write the hold's deck (in.cargoslip) and its mesh (hold.stl) into dir (created). InputError
/// naming the experiment key for what LIGGGHTS cannot express: a roll phase that is not
/// until = "time" or shorter than roll.out_time + roll.back_time.
HoldDeck write_hold_deck(const experiment::HoldExperiment& h, const std::filesystem::path& dir,
                         const HoldDeckOptions& opt = {});

}  // namespace cs::liggghts
