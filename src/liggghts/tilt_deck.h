// cargoslip liggghts: a tilting-box experiment (kind "tilt_box", the IMSBC Code's Appendix 2, 2.1)
// as a LIGGGHTS 3.8 input deck: the box's walls and its floor grating as one STL mesh (the triangles
// geometry::build_tilt_box_walls makes for our engine; fix mesh/surface + fix wall/gran mesh), the
// rig's and the hold's material and pair style (Hertz-Mindlin, tangential history, EPSD2 rolling
// friction), the pour (batches over the box from a layer whose insertion region is re-created above
// the bed's level every chunk), the settle, the strike-off (delete_atoms of every grain above the rim
// at the strike phase's start), the tilt about the box's lower edge (fix move/mesh rotate, axis -y
// through the origin, period 2 pi / rate) to max tilt and held there, the phases with the rig deck's
// CS_* log markers, and dumps: snapshots, time-series samples (every at_rest.check_interval), phase
// ends, and the mesh at the tilt's turning point.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "experiment/tilt_experiment.h"
#include "liggghts/deck.h"

namespace cs::liggghts {

struct TiltDeckOptions {
  bool snapshots = true;            // a dump every output.snapshot_interval (snapshots/snap.*.dump)
  bool samples = true;              // time-series dumps every at_rest.check_interval (samples/sample.*.dump)
  bool samples_all_phases = true;   // false: samples in the tilt phase only
  // [s] the pour's region follows the bed this often (whole batches: each move re-creates the
  // insertion, a run with a set-up); "time" phases run in `run` chunks this long.
  double chunk_interval = 0.5;
};

struct TiltDeck : Deck {
  std::int64_t sample_steps = 0;   // steps between time-series samples
  std::int64_t pour_batches = 0;   // insertion batches between moves of the pour's region
  std::int64_t chunk_steps = 0;    // steps per run in "time" phases (>= check_steps)
  std::int64_t tilt_steps = 0;     // the tilt's rotation, in steps (then held at its angle)
  double rate = 0;                 // [rad/s] the rotation's rate: max_tilt over whole steps
  std::string sample_pattern = "samples/sample.*.dump";
  std::string mesh_fix = "box_mesh";
};

/// Write the tilting box's deck (in.cargoslip) and its mesh (box.stl) into dir (created).
/// InputError naming the experiment key for what LIGGGHTS cannot express here: a tilt phase that is
/// not until = "time", a strike phase or tilt phase that is not in the sequence, a phase rule with
/// no LIGGGHTS form.
TiltDeck write_tilt_deck(const experiment::TiltExperiment& x, const std::filesystem::path& dir,
                         const TiltDeckOptions& opt = {});

}  // namespace cs::liggghts
