// cargoslip experiment: what the runs that checkpoint (the rig, the hold, the tilt) share. A checkpoint is
// <out>.partial/checkpoint.h5: the engine state with its contact histories (io/state_file.h) and,
// beside it, the run's own sequence state as JSON (the phase's progress, the feed's generator, the
// measurements so far). Here: where it lives, the checks of the options, reading one back (every
// way it can be missing or damaged is an InputError naming the file), the check that a resume
// repeats the inputs of the run it continues, and the schedule (a checkpoint every `every` seconds
// of wall clock at the sequence's checkpoint moments, the run's wall and CPU time over resumes).
#pragma once
#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/files.h"
#include "dem/simulation.h"

namespace cs {
class RunFolder;
}

namespace cs::experiment {

class BoxInserter;
class SnapshotSeries;
struct PhaseProgress;
struct PhaseRecord;

/// The checkpoint file of a run folder (in its partial folder while the run is unfinished).
std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir);

/// InputErrors naming --checkpoint-every (negative or not finite; no run folder) or --resume (no
/// run folder; no checkpoint in its partial folder).
void check_checkpoint_options(const std::optional<std::filesystem::path>& out_dir,
                              const std::optional<double>& checkpoint_every, bool resume);

/// A checkpoint read back.
struct CheckpointFile {
  std::string where;  // the file, for messages
  dem::EngineState state;
  nlohmann::json seq;  // the run's sequence state
};

/// Read the checkpoint of `out_dir` and check that it is a `kind` run's checkpoint (its sequence
/// state's "format" is `format`). InputError naming the file when it is missing, truncated or
/// otherwise unreadable, its sequence state is not JSON, or it is another kind's.
CheckpointFile read_checkpoint(const std::filesystem::path& out_dir, const std::string& format,
                               const std::string& kind);

/// Run `read` (which reads fields of a checkpoint's sequence state): a missing or mistyped field
/// becomes an InputError naming the file ("damaged or incomplete").
template <class F>
void read_checkpoint_fields(const std::string& where, F&& read) {
  try {
    read();
  } catch (const nlohmann::json::exception& x) {
    throw InputError("--resume " + where + ": the checkpoint's sequence state is damaged or incomplete (" +
                     x.what() + ")");
  }
}

/// One input a resume must repeat: its name and value (compared as JSON) and, when the value is
/// not what a reader should see (a hash), what a message shows instead.
struct ResumeInput {
  std::string field;
  nlohmann::json value;
  std::string shown;
};
/// The inputs as a checkpoint keeps them (an array, in the order they are checked).
nlohmann::json resume_inputs_json(const std::vector<ResumeInput>& inputs);
struct Experiment;
/// What a resume of a hold or tilt run must repeat, in the order checked: seed, threads, the
/// material and numerics of summary.json's "parameters" (mu_s, mu_r, ...), then the whole
/// experiment as run (`as_run`, compared by its hash).
std::vector<ResumeInput> experiment_resume_inputs(const Experiment& e, const std::string& as_run);
/// InputError naming the first input that differs, with the checkpoint's value and this run's
/// (also an input this run has that the checkpoint lacks).
void check_resume_inputs(const std::string& where, const nlohmann::json& saved, const std::vector<ResumeInput>& now);

// ---------------------------------------------------------------- what the runs' sequences share (rig, hold, tilt)
class CheckpointSchedule;
/// The fields every hold or tilt checkpoint's sequence state starts with: the inputs, the phase's
/// progress, the phases done and the feed's state.
nlohmann::json sequence_state_head(const PhaseProgress& pr, const std::vector<ResumeInput>& inputs,
                                   const std::vector<PhaseRecord>& done, const BoxInserter& feed);
/// Those fields read back (inside read_checkpoint_fields): the inputs checked against this run's,
/// the phase's progress, the phases done appended to `done`.
void read_sequence_state_head(const nlohmann::json& c, const std::string& where,
                              const std::vector<ResumeInput>& inputs, std::optional<PhaseProgress>& at,
                              std::vector<PhaseRecord>& done);
/// The fields read later there (the feed's count, the snapshot frames), and the schedule resumed.
void read_sequence_state_tail(const nlohmann::json& c, CheckpointSchedule& schedule);
/// A frame's positions as a checkpoint keeps them: x, y, z of each, in one array.
std::vector<double> flat_positions(const std::vector<dem::Vec3>& x);
/// The positions back from such an array (three numbers each).
std::vector<dem::Vec3> positions_from_flat(const std::vector<double>& x);
/// A resumed run's feed as its checkpoint's sequence state `seq` left it (InputError naming the
/// checkpoint `where` if that state cannot be read).
void restore_feed(BoxInserter& feed, const nlohmann::json& seq, const std::string& where);
/// The run folder of a run (none without out_dir); a resumed run continues its partial folder.
void open_run_folder(std::optional<RunFolder>& folder, const std::optional<std::filesystem::path>& out_dir,
                     bool resume);
/// The sequence's checkpoint hook (none without a folder or without checkpoints): whenever the
/// schedule is due, `state` (the run's sequence state) written with the engine's state to out_dir's
/// checkpoint, then `after` (if any) called.
std::function<void(const PhaseProgress&)> checkpoint_hook(CheckpointSchedule& schedule,
                                                          std::optional<RunFolder>& folder,
                                                          const std::optional<std::filesystem::path>& out_dir,
                                                          const dem::Simulation& sim,
                                                          std::function<nlohmann::json(const PhaseProgress&)> state,
                                                          std::function<void()> after);
/// A finished run's checkpoint removed from its folder (it needs none).
void remove_checkpoint(const std::optional<RunFolder>& folder, const std::optional<std::filesystem::path>& out_dir);
/// The run's snapshot series in its run folder (none without a folder or without snapshots); a
/// resumed run's (resumed_seq: its checkpoint's sequence state) continues after the checkpoint's frames.
std::unique_ptr<SnapshotSeries> open_snapshot_series(const std::optional<RunFolder>& folder, bool snapshots,
                                                     const nlohmann::json* resumed_seq);



/// When a run writes its checkpoints, and the bookkeeping every checkpoint carries: the format,
/// the interval, how many times the run was resumed, and its wall and CPU seconds over all its
/// sittings. The clocks start when it is made (at the run's start).
class CheckpointSchedule {
 public:
  CheckpointSchedule(std::string format, std::optional<double> every);
  /// A resumed run: one resume more, the wall and CPU seconds of the sittings before, and, unless
  /// an interval was asked for, the checkpoint's own (json exceptions for a damaged state).
  void resume_from(const nlohmann::json& seq);
  /// Whether the run writes checkpoints at all.
  bool enabled() const { return every_.has_value(); }
  const std::optional<double>& every() const { return every_; }
  /// The interval has passed since the last checkpoint (or the start of this sitting).
  bool due() const;
  /// Write a checkpoint: `seq` with the schedule's fields added, beside the engine state `s`, to
  /// the checkpoint of `out_dir` (atomically); from then on `folder` is kept if the run fails;
  /// then `after` (if any) is called.
  void write(RunFolder& folder, const std::filesystem::path& out_dir, const dem::EngineState& s, nlohmann::json seq,
             const std::function<void()>& after);
  int written() const { return written_; }
  int resumes() const { return resumes_; }
  double wall_seconds() const;  // over all sittings, until now
  double cpu_seconds() const;   // process CPU time (all threads), over all sittings
  /// The sitting's start shifted back by the wall seconds of the sittings before (for code that
  /// measures the run's wall time from a start point).
  std::chrono::steady_clock::time_point run_start() const;
  /// summary.json's "checkpoints": written, every_s, resumes.
  nlohmann::json summary() const;

 private:
  std::string format_;
  std::optional<double> every_;
  bool every_given_;
  std::chrono::steady_clock::time_point t0_, last_;
  std::clock_t cpu0_;
  double wall_before_ = 0, cpu_before_ = 0;
  int written_ = 0, resumes_ = 0;
};

}  // namespace cs::experiment
