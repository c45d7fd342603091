// cargoslip liggghts: an experiment as a LIGGGHTS 3.8 input deck plus STL meshes. Material
// (two atom types: 1 particle, 2 wall; pair matrices from the particle-particle and
// particle-wall pairs), contact model hertz / tangential history / rolling_friction epsd2,
// plane walls as primitive walls, polygons as meshes (one mesh per wall group, removable by
// unfix), insertion at the feed's mass rate, and the phase sequence with its stop rules
// written as LIGGGHTS loops (`run` in chunks, `if` on the mean/max particle speed). Markers
// printed into the log (CS_PHASE_START/CS_CHARGE_IN/CS_CHECK/CS_PHASE_END) and one dump per
// phase end let the run be read back. Whatever the deck cannot express is an InputError.
// Also the pieces every deck writer and the hold's and the tilt's read-backs share (those of the
// hold's and the tilt's one-mesh decks only: mesh_deck.h).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "common/files.h"
#include "common/progress.h"
#include "dem/particles.h"
#include "dem/walls.h"
#include "experiment/experiment.h"
#include "experiment/sequence.h"
#include "io/particle_frame.h"
#include "liggghts/run_log.h"
#include "liggghts/tools.h"

namespace cs::experiment {
class SnapshotSeries;
}

namespace cs::liggghts {

/// Wall groups as the experiment's geometry builds them (rig: "walls" and "gate").
std::vector<dem::WallGroup> experiment_walls(const experiment::Experiment& e);

struct DeckOptions {
  bool snapshots = true;  // a dump every output.snapshot_interval
  std::int64_t stop_after_steps = -1;  // >= 0: end the deck after this many steps (acceptance checks)
};

struct Deck {
  std::filesystem::path dir, input;  // the folder and its input file (in.cargoslip)
  std::string text;                  // the input file's text
  std::int64_t insert_seed = 0;      // LIGGGHTS seeds are primes > 10000, derived from run.seed
  std::int64_t batch_steps = 0, check_steps = 0, snapshot_steps = 0;
  std::vector<std::string> meshes;      // STL files written beside the deck
  std::vector<std::string> phase_dumps;  // per phase: the dump of its end state
  std::string snapshot_pattern = "snapshots/snap.*.dump";
};

/// The LIGGGHTS seed for an experiment seed: the smallest prime >= 1000003 + 1000 * (seed mod 2e6)
/// (distinct for distinct seeds mod 2e6, below 2^31).
std::int64_t liggghts_seed(std::uint64_t seed);

/// Write the deck (in.cargoslip) and its meshes into dir (created). InputError naming the
/// experiment key when something has no LIGGGHTS form.
Deck write_deck(const experiment::Experiment& e, const std::filesystem::path& dir, const DeckOptions& opt = {});

/// The dump file holding phase `name`'s end state.
std::string phase_dump_name(const std::string& name);

// ---------------------------------------------------------------- shared deck pieces
/// A number as the deck writes it (%.12g).
std::string deck_number(double v);
/// "model hertz tangential history rolling_friction epsd2"
extern const char* const kContactModel;
/// The columns of every particle dump the decks write.
extern const char* const kDumpColumns;
/// Run boundaries. A LIGGGHTS 3.8 `run` with `pre yes` (the default) calls Verlet::setup()
/// (src/verlet.cpp), which rebuilds the neighbour lists and recomputes every force with the
/// full-step velocities, and rolling_friction epsd2 (src/rolling_model_epsd2.h, calcRollTorque)
/// adds kr w dt to its rolling-spring history at every force call, setup's included (it does not
/// look at shearupdate); the first step then integrates from those forces. So cutting a run in
/// two changed the trajectory (results/liggghts/README.md, "Run boundaries"). With `pre no`,
/// Run::command (src/run.cpp) skips lmp->init() and the setup: consecutive runs are bit for bit
/// one run. The decks write every run as run_line() ("pre ${cs_pre}") and kNeedSetup after each
/// command that needs LIGGGHTS' init (fix, unfix, region, dump, undump), so only those runs set up.
extern const char* const kNeedSetup;  // "variable cs_pre string yes\n"
/// "run <steps> pre ${cs_pre} post no" and "variable cs_pre string no" (steps: a number or $(...)).
std::string run_line(const std::string& steps);
/// The end-state dump of a phase (or any moment) without a run: write_dump, no setup.
std::string write_state_dump(const std::string& file);
/// min(a, b) and max(a, b) as LIGGGHTS 3.8 formulas (its variable parser has no two-argument
/// min/max: "Invalid special function"), from comparisons that give 1 or 0.
std::string deck_min(const std::string& a, const std::string& b);
std::string deck_max(const std::string& a, const std::string& b);
/// "variable NAME index P1 P2 ...\n": n successive primes from `from` (the insertion seeds of an
/// insertion re-created n times, one per re-creation).
std::string prime_seed_index(const std::string& name, std::int64_t from, std::int64_t n);
/// Emits one `run` of n steps into the deck (plain, or capped for stop_after_steps).
using RunEmitter = std::function<void(std::int64_t n)>;
/// The box (region domain, create_box with the two atom types), the neighbour skin (numerics.skin,
/// else half a particle radius) and the first run's setup (kNeedSetup).
void write_domain_section(std::ostream& os, const experiment::Experiment& e);
/// The material fixes (types 1 particle, 2 wall), pair style, timestep and gravity.
void write_material_section(std::ostream& os, const experiment::Experiment& e);
/// A deck's head, alike for every experiment kind: the header comments (cargoslip's version, the
/// experiment and `kind`, the case where `case_what` is not empty, mu_s, mu_r and the seed with
/// `seed_note` in brackets: how the deck's insertions use it), the atom style and boundary (periodic
/// in y for a slice, its processors not cut across y), then write_domain_section and
/// write_material_section.
void write_deck_head(std::ostream& os, const experiment::Experiment& e, const std::string& kind,
                     const std::string& case_what, const std::string& seed_note, bool periodic_y = false);
/// `steps` steps in runs of check_steps, each followed by "CS_CHECK <phase> <step> ${nbelow}",
/// then the remainder (no CS_PHASE_END). loop_id names the loop variable (<loop_id>_i).
void write_timed_steps(std::ostream& os, const std::string& loop_id, const std::string& phase_name,
                       std::int64_t steps, std::int64_t check_steps, const RunEmitter& run);
/// An at_rest phase: checks every check_steps, ends by the rule (after min_steps) or at
/// max_steps, with its CS_CHECK and CS_PHASE_END markers.
void write_at_rest_loop(std::ostream& os, const std::string& pid, const std::string& phase_name,
                        std::int64_t max_steps, std::int64_t min_steps, std::int64_t check_steps,
                        const experiment::AtRestRule& rule, const RunEmitter& run);
/// A phase that every deck writes alike: until = "at_rest" (write_at_rest_loop) or "time" (its
/// max_steps in runs of chunk_steps, then CS_PHASE_END); any other rule has no LIGGGHTS form and is
/// refused (InputError naming phases.<name>.until).
void write_plain_phase(std::ostream& os, const experiment::PhaseSpec& ph, const std::string& pid,
                       std::int64_t max_steps, std::int64_t min_steps, std::int64_t check_steps,
                       std::int64_t chunk_steps, const experiment::AtRestRule& rule, const RunEmitter& run);
/// A phase's start: its comment line and the CS_PHASE_START marker (phase i of the sequence).
void write_phase_start(std::ostream& os, std::size_t i, const experiment::PhaseSpec& ph);
/// A phase's end state: a dump named for the phase (phase_dump_name), its name appended to dumps.
void write_phase_end_state(std::ostream& os, const std::string& phase_name, std::vector<std::string>& dumps);

// ---------------------------------------------------------------- reading a run back
/// A scratch folder removed when it goes out of scope (runs without an output folder).
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};
/// Where a LIGGGHTS run works: with an output folder, its run folder (written atomically) and
/// the deck under RUN/liggghts/, with RUN/experiment.toml the experiment as run (header: the
/// source file, mu_s, mu_r and the seed applied); without one, a scratch folder.
struct RunPlace {
  std::optional<RunFolder> folder;
  std::optional<ScratchDir> scratch;
  std::filesystem::path deck_dir;
};
void open_run_place(RunPlace& place, const std::optional<std::filesystem::path>& out_dir,
                    const experiment::Experiment& e, const std::filesystem::path& source);
/// Where and with what a hold or tilt run on LIGGGHTS works: the tools found, the progress lines
/// (none if quiet) and the run's place (open_run_place).
struct LiggghtsRun {
  LiggghtsRun(bool quiet, const std::optional<std::filesystem::path>& out_dir, const experiment::Experiment& e,
              const std::filesystem::path& source);
  Tools tools;
  Progress progress;
  RunPlace place;
  /// The deck options of its read-back: samples always, snapshots only into a run folder and when asked.
  template <class DeckOptions>
  DeckOptions read_back_options(DeckOptions opt, bool snapshots) const {
    opt.snapshots = opt.snapshots && place.folder && snapshots;
    opt.samples = true;
    return opt;
  }
};
/// Run a written deck with `mpirun -np np liggghts` in place.deck_dir and parse its log (its
/// text in *log_text if given). A failed run (non-zero exit or no end marker) keeps the deck and
/// log beside the run folder (RUN.liggghts-failed) and throws, quoting LIGGGHTS' ERROR line;
/// `what` names the run in the message ("run", "hold run"). A log whose phases are not the
/// experiment's `phases` is an InputError naming the log.
RunLog run_deck(const Tools& tools, int np, const RunPlace& place, const std::filesystem::path& input,
                const Progress& progress, const std::string& what, std::size_t phases,
                std::string* log_text = nullptr);
/// A dump's frame as particles of one density.
dem::Particles to_particles(const io::ParticleFrame& f, double density);
/// A dump read back: its particles (of one density) and its step.
struct DumpState {
  dem::Particles particles;
  std::int64_t step = 0;
};
DumpState read_dump_state(const std::filesystem::path& f, double dt, double density);
/// The phase a step belongs to: the last phase of the log that started before it (the first phase
/// at its own start).
std::string phase_at_step(const RunLog& lg, const experiment::Experiment& e, std::int64_t step);
/// Particles, kinetic energy (translational + rotational), mean and max speed.
experiment::PhasePoint point_of(const dem::Particles& p, double time);
/// The step of a dump file named <name>.<step>.dump.
std::int64_t dump_step(const std::filesystem::path& f);
/// The .dump files of a folder, by step (none if the folder is missing).
std::vector<std::filesystem::path> dumps_by_step(const std::filesystem::path& dir);
/// The dumps of a folder, by step, as frames of the series (empty ones skipped): the snapshot
/// dumps become the same HDF5/XDMF series as our engine's.
void append_dump_frames(experiment::SnapshotSeries& series, const std::filesystem::path& dir, double dt,
                        double density);
/// A phase's record from its log markers and its start and end points (charge_in_time from the
/// CS_CHARGE_IN marker of a charge_in phase, if it has one).
experiment::PhaseRecord log_phase_record(const experiment::PhaseSpec& ph, const LogPhase& lp,
                                         const experiment::PhasePoint& start, const experiment::PhasePoint& end,
                                         double dt);
/// The run folder of a hold or tilt run after the read-back: the snapshot dumps as the same HDF5/XDMF
/// series as our engine's (returned; none unless `snapshots`), the snapshot and sample dumps removed,
/// and the deck and log kept (named in extra_files, merged into the summary's files) or removed.
std::unique_ptr<experiment::SnapshotSeries> tidy_run_folder(const RunFolder& folder, nlohmann::json& extra_files,
                                                            const std::filesystem::path& deck_dir, double dt,
                                                            double density, bool snapshots, bool keep_deck);
/// summary.json's "engine" keys that the rig and the hold share: LIGGGHTS, its version, ranks,
/// command, insertion seed and loop time.
nlohmann::json engine_json(const RunLog& lg, int np, std::int64_t insert_seed);

}  // namespace cs::liggghts
