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
#include "liggghts/mesh_deck.h"

namespace cs::liggghts {

// The tilting box's deck options (samples_all_phases false: samples in the tilt phase only).
struct TiltDeckOptions : MeshDeckOptions {};

struct TiltDeck : MeshDeck {
  TiltDeck() : MeshDeck("box_mesh") {}
  std::int64_t pour_batches = 0;   // insertion batches between moves of the pour's region
  std::int64_t tilt_steps = 0;     // the tilt's rotation, in steps (then held at its angle)
  double rate = 0;                 // [rad/s] the rotation's rate: max_tilt over whole steps
};

/// Write the tilting box's deck (in.cargoslip) and its mesh (box.stl) into dir (created).
/// InputError naming the experiment key for what LIGGGHTS cannot express here: a tilt phase that is
/// not until = "time", a strike phase or tilt phase that is not in the sequence, a phase rule with
/// no LIGGGHTS form.
TiltDeck write_tilt_deck(const experiment::TiltExperiment& x, const std::filesystem::path& dir,
                         const TiltDeckOptions& opt = {});

}  // namespace cs::liggghts
