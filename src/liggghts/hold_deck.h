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
#include "liggghts/mesh_deck.h"

namespace cs::liggghts {

// The hold's deck options. chunk_interval: loading's spout follows the pile this often; each
// LIGGGHTS run has a setup (~1.5 s on one core for the full hold's domain), so runs are few and long.
// samples_all_phases false: samples in the roll phase only (full-size runs).
struct HoldDeckOptions : MeshDeckOptions {
  std::int64_t stop_after_steps = -1;  // >= 0: the deck ends after this many steps (acceptance checks)
};

struct HoldDeck : MeshDeck {
  HoldDeck() : MeshDeck("hold_mesh") {}
  std::int64_t spout_batches = 0;       // insertion batches between spout updates
  std::int64_t out_steps = 0, back_steps = 0;  // the roll's legs, in steps
  double rate_out = 0, rate_back = 0;   // constant profile: the legs' angular speeds [rad/s]
};

/// Write the hold's deck (in.cargoslip) and its mesh (hold.stl) into dir (created). InputError
/// naming the experiment key for what LIGGGHTS cannot express: a roll phase that is not
/// until = "time" or shorter than roll.out_time + roll.back_time.
HoldDeck write_hold_deck(const experiment::HoldExperiment& h, const std::filesystem::path& dir,
                         const HoldDeckOptions& opt = {});

}  // namespace cs::liggghts
