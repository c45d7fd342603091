// cargoslip liggghts: what the hold's and the tilting box's decks (hold_deck.h, tilt_deck.h) share.
// Both have one mesh as their only wall (fix mesh/surface + fix wall/gran mesh), turned by fix
// move/mesh in one "time" phase (the roll, the tilt); time-series sample dumps every check; "time"
// phases in `run` chunks; a feed whose insertion region rises with the bed (fix insert/rate/region
// has a fixed region, so it is re-created every few batches: the hold's spout over the pile top, the
// box's pour over the bed's level); and the phases in order with the rig deck's CS_* log markers.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>

#include "dem/vec.h"
#include "experiment/experiment.h"
#include "liggghts/deck.h"

namespace cs::liggghts {

/// The options of a one-mesh deck (HoldDeckOptions, TiltDeckOptions).
struct MeshDeckOptions {
  bool snapshots = true;           // a dump every output.snapshot_interval (snapshots/snap.*.dump)
  bool samples = true;             // time-series dumps every at_rest.check_interval (samples/sample.*.dump)
  bool samples_all_phases = true;  // false: samples in the moving phase (the roll, the tilt) only
  // [s] the feed's region follows the bed this often (whole batches: each move re-creates the
  // insertion, a run with a set-up); "time" phases run in `run` chunks this long.
  double chunk_interval = 0.5;
};

/// A one-mesh deck (HoldDeck, TiltDeck): the Deck with its samples, chunks and mesh.
struct MeshDeck : Deck {
  explicit MeshDeck(std::string mesh) : mesh_fix(std::move(mesh)) {}
  std::int64_t sample_steps = 0;  // steps between time-series samples
  std::int64_t chunk_steps = 0;   // steps per run in "time" phases (>= check_steps)
  std::string sample_pattern = "samples/sample.*.dump";
  std::string mesh_fix;  // the mesh's fix mesh/surface
};

/// The deck's `run`s: plain, or, with stop_after_steps set (an acceptance check), capped there and
/// followed by a jump to the deck's end (label cs_stop) once the cap is reached.
struct DeckRuns {
  std::ostream& os;
  std::int64_t stop_after_steps = -1;
  bool stopping() const { return stop_after_steps >= 0; }
  /// A run of `expr` steps (a formula), capped at stop_after_steps when that is set.
  void of_formula(const std::string& expr) const;
  void of(std::int64_t n) const;
  RunEmitter emitter() const {
    return [this](std::int64_t n) { of(n); };
  }
};

/// InputError unless the experiment has phases and the chunk interval is positive (after the
/// caller built our engine's scenario: the same checks of time step, walls and materials).
void check_mesh_deck(const experiment::Experiment& e, const MeshDeckOptions& opt);

/// The deck's folder (with snapshots/ and samples/ as asked) and its step counts: batches of
/// batch_period, checks, snapshots, samples (every check), "time" chunks of opt.chunk_interval (at
/// least a check); the insertion seed. Returns the whole batches in a chunk (at least one): how
/// often the feed's region follows the bed.
std::int64_t set_up_mesh_deck(MeshDeck& d, const experiment::Experiment& e, const std::filesystem::path& dir,
                              const MeshDeckOptions& opt, double batch_period);

/// The header note on the seeds: "LIGGGHTS insertion seeds: successive primes from <seed>, one per
/// <move>" (each move of the feed's region re-creates its insertion).
std::string rising_feed_seed_note(const MeshDeck& d, const std::string& move);

/// The mesh (the STL file `stl` beside the deck, fix d.mesh_fix) as the one wall, and the integrator.
void write_mesh_wall(std::ostream& os, const MeshDeck& d, const std::string& stl);

/// The at-rest rule's speeds (v_vmag, c_vmax, c_vmean), v_stepnow and v_nbelow (0: no chamber).
void write_speed_probes(std::ostream& os);
/// thermo every check with the speeds and `column` (a compute the thermo output keeps current at
/// the end of every run), the snapshot dump, the sample dump when it is in all phases, a blank line.
void write_thermo_and_dumps(std::ostream& os, const MeshDeck& d, const MeshDeckOptions& opt,
                            const std::string& column);

/// The dump of the time-series samples (every d.sample_steps).
std::string sample_dump(const MeshDeck& d);
/// The moving phase's start: its sample dump, when the samples are in that phase only.
void write_moving_phase_samples(std::ostream& os, const MeshDeck& d, const MeshDeckOptions& opt);
/// A mesh move's end: its fix unfixed (the mesh stays where it is), `marker` printed with the step,
/// the mesh dumped (<stl_prefix><step>.stl).
void write_mesh_move_end(std::ostream& os, const MeshDeck& d, const std::string& fix, const std::string& marker,
                         const std::string& stl_prefix);
/// The moving phase's end: its sample dump closed (when the samples are in that phase only) and
/// CS_PHASE_END <name> time.
void write_moving_phase_end(std::ostream& os, const MeshDeckOptions& opt, const std::string& name);

/// A feed whose insertion region ("feed", its bottom the deck variable `bottom`) rises with the
/// bed: every `batches_per_move` batches the region and its fix insert/rate/region (for what is
/// left of the charge, seeded with successive primes from the deck's seed) are re-created, the
/// bottom raised to `level`, never lowered, never above `highest`.
struct RisingFeed {
  std::string marker;   // printed with the step and the bottom at each move: "CS_SPOUT", "CS_POUR"
  std::string bottom;   // the bottom's variable: "sb", "rb"
  std::string region;   // the `region feed ...` command(s) at ${bottom}
  std::string level;    // a formula: where the bottom goes at a move
  std::string highest;  // a number: the highest bottom
  double mass_rate = 0;  // [kg/s]
  std::int64_t max_attempts = 1;
  dem::Vec3 velocity = dem::Vec3::Zero();
  std::int64_t batches_per_move = 1;
};
/// The charge_in phase with a rising feed: batches of one insertion period, until the charge is in
/// (CS_CHARGE_IN, then extra_time) or the phase's max_time; CS_PHASE_END and CS_INSERTED.
void write_rising_feed_phase(std::ostream& os, const experiment::Experiment& e, const MeshDeck& d,
                             const experiment::PhaseSpec& ph, const std::string& pid, std::int64_t max_steps,
                             const RisingFeed& feed, const DeckRuns& runs);

/// What the phases of a one-mesh deck write besides the plain ones (write_plain_phase).
struct MeshDeckPhases {
  using PhaseWriter = std::function<void(const experiment::PhaseSpec& ph, const std::string& pid,
                                         std::int64_t max_steps)>;
  int moving_index = -1;   // the phase in which the mesh moves
  PhaseWriter moving;      // that phase
  PhaseWriter charge;      // the charge_in phase (one only)
  std::string feed_word;   // the deck's one feed in the error for a second charge_in phase: "feed", "pour"
  std::function<void(std::size_t i)> at_start;  // after phase i's start marker (none: nothing)
};
/// The phases in order, each with its start marker and ending with the dump of its end state (named
/// in d.phase_dumps).
void write_mesh_deck_phases(std::ostream& os, MeshDeck& d, const experiment::Experiment& e,
                            const MeshDeckPhases& phases, const DeckRuns& runs);

/// The deck's end (label cs_stop when the runs stop early, CS_DONE), its text in d.text and its
/// input file written.
void finish_mesh_deck(std::ostringstream& os, MeshDeck& d, const DeckRuns& runs);

}  // namespace cs::liggghts
