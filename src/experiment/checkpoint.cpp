// cargoslip experiment: checkpoints shared by the rig, hold and tilt runs (see checkpoint.h).
#include "experiment/checkpoint.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/files.h"
#include "common/hash.h"
#include "experiment/experiment.h"
#include "experiment/insertion.h"
#include "experiment/sequence.h"
#include "experiment/run_files.h"

namespace cs::experiment {
namespace fs = std::filesystem;

fs::path checkpoint_path(const fs::path& out_dir) { return RunFolder::partial_path(out_dir) / "checkpoint.h5"; }

void check_checkpoint_options(const std::optional<fs::path>& out_dir, const std::optional<double>& every,
                              bool resume) {
  if (every) {
    require(std::isfinite(*every) && *every >= 0, "--checkpoint-every", *every, "must be >= 0 seconds");
    require(out_dir.has_value(), "--checkpoint-every", *every, "needs a run folder (--out)");
  }
  if (resume) {
    require(out_dir.has_value(), "--resume", "true", "needs the run folder (--out) of the stopped run");
    require(fs::exists(checkpoint_path(*out_dir)), "--resume", checkpoint_path(*out_dir).string(),
            "no checkpoint there (a run writes one with --checkpoint-every)");
  }
}

CheckpointFile read_checkpoint(const fs::path& out_dir, const std::string& format, const std::string& kind) {
  CheckpointFile c;
  c.where = checkpoint_path(out_dir).string();
  std::string text;
  try {
    c.state = read_state_file(checkpoint_path(out_dir), &text);
  } catch (const InputError& x) {
    throw InputError("--resume " + c.where + ": the checkpoint cannot be read (" + x.what() + ")");
  } catch (const std::exception& x) {
    throw InputError("--resume " + c.where + ": the checkpoint cannot be read, truncated or damaged (" + x.what() +
                     ")");
  }
  read_checkpoint_fields(c.where, [&] { c.seq = nlohmann::json::parse(text); });
  if (!c.seq.is_object() || c.seq.value("format", "") != format)
    throw InputError("--resume " + c.where + ": not a " + kind + " checkpoint");
  return c;
}

nlohmann::json resume_inputs_json(const std::vector<ResumeInput>& inputs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& i : inputs) a.push_back({{"field", i.field}, {"value", i.value}, {"shown", i.shown}});
  return a;
}

void check_resume_inputs(const std::string& where, const nlohmann::json& saved, const std::vector<ResumeInput>& now) {
  auto shown = [](const nlohmann::json& value, const std::string& text) {
    return text.empty() ? (value.is_string() ? value.get<std::string>() : value.dump()) : text;
  };
  for (const auto& in : now) {
    const nlohmann::json* old = nullptr;
    for (const auto& s : saved)
      if (s.at("field").get<std::string>() == in.field) old = &s;
    if (old && old->at("value") == in.value) continue;
    std::ostringstream os;
    os << "--resume " << where << ": " << in.field << " differs from the stopped run's: the checkpoint's "
       << (old ? shown(old->at("value"), old->value("shown", "")) : std::string("(none)")) << ", this run's "
       << shown(in.value, in.shown)
       << "; a resume needs the same experiment, parameters, seed and threads (or give another --out)";
    throw InputError(os.str());
  }
}


CheckpointSchedule::CheckpointSchedule(std::string format, std::optional<double> every)
    : format_(std::move(format)),
      every_(every),
      every_given_(every.has_value()),
      t0_(std::chrono::steady_clock::now()),
      last_(t0_),
      cpu0_(std::clock()) {}

void CheckpointSchedule::resume_from(const nlohmann::json& seq) {
  resumes_ = seq.at("resumes").get<int>() + 1;
  wall_before_ = seq.at("wall_seconds").get<double>();
  cpu_before_ = seq.at("cpu_seconds").get<double>();
  // A resumed run goes on checkpointing at the interval it was started with, unless told otherwise.
  if (!every_given_ && seq.contains("every_s") && seq["every_s"].is_number()) every_ = seq["every_s"].get<double>();
}

bool CheckpointSchedule::due() const {
  return every_ && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= *every_;
}

void CheckpointSchedule::write(RunFolder& folder, const fs::path& out_dir, const dem::EngineState& s,
                               nlohmann::json seq, const std::function<void()>& after) {
  seq["format"] = format_;
  seq["version"] = 1;
  seq["resumes"] = resumes_;
  seq["every_s"] = every_ ? nlohmann::json(*every_) : nlohmann::json(nullptr);
  seq["wall_seconds"] = wall_seconds();
  seq["cpu_seconds"] = cpu_seconds();
  write_state_file(checkpoint_path(out_dir), s, seq.dump());
  folder.keep_on_failure();
  ++written_;
  last_ = std::chrono::steady_clock::now();
  if (after) after();
}

double CheckpointSchedule::wall_seconds() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double CheckpointSchedule::cpu_seconds() const {
  return cpu_before_ + static_cast<double>(std::clock() - cpu0_) / CLOCKS_PER_SEC;
}

std::chrono::steady_clock::time_point CheckpointSchedule::run_start() const {
  return t0_ - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(wall_before_));
}

nlohmann::json CheckpointSchedule::summary() const {
  return {{"written", written_},
          {"every_s", every_ ? nlohmann::json(*every_) : nlohmann::json(nullptr)},
          {"resumes", resumes_}};
}

nlohmann::json sequence_state_head(const PhaseProgress& pr, const std::vector<ResumeInput>& inputs,
                                   const std::vector<PhaseRecord>& done, const BoxInserter& feed) {
  nlohmann::json c;
  c["inputs"] = resume_inputs_json(inputs);
  c["phase"] = pr.to_json();
  c["phases_done"] = nlohmann::json::array();
  for (const auto& r : done) c["phases_done"].push_back(r.to_json());
  c["feed"] = feed.state();
  return c;
}

void read_sequence_state_head(const nlohmann::json& c, const std::string& where,
                              const std::vector<ResumeInput>& inputs, std::optional<PhaseProgress>& at,
                              std::vector<PhaseRecord>& done) {
  check_resume_inputs(where, c.at("inputs"), inputs);
  at = PhaseProgress::from_json(c.at("phase"));
  for (const auto& r : c.at("phases_done")) done.push_back(PhaseRecord::from_json(r));
}

void read_sequence_state_tail(const nlohmann::json& c, CheckpointSchedule& schedule) {
  c.at("feed").at("inserted").get<std::size_t>();
  c.at("snapshot_frames").get<std::size_t>();
  schedule.resume_from(c);
}

std::vector<double> flat_positions(const std::vector<dem::Vec3>& x) {
  std::vector<double> v;
  v.reserve(3 * x.size());
  for (const auto& p : x) v.insert(v.end(), {p.x(), p.y(), p.z()});
  return v;
}

std::vector<dem::Vec3> positions_from_flat(const std::vector<double>& x) {
  std::vector<dem::Vec3> v(x.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = dem::Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  return v;
}

void restore_feed(BoxInserter& feed, const nlohmann::json& seq, const std::string& where) {
  try {
    feed.restore(seq.at("feed"));
  } catch (const std::exception& x) {
    throw InputError("--resume " + where + ": the feed's state cannot be read (" + x.what() + ")");
  }
}

void open_run_folder(std::optional<RunFolder>& folder, const std::optional<fs::path>& out_dir, bool resume) {
  if (out_dir) folder.emplace(*out_dir, resume ? RunFolder::Start::Continue : RunFolder::Start::Fresh);
}

std::function<void(const PhaseProgress&)> checkpoint_hook(CheckpointSchedule& schedule,
                                                          std::optional<RunFolder>& folder,
                                                          const std::optional<fs::path>& out_dir,
                                                          const dem::Simulation& sim,
                                                          std::function<nlohmann::json(const PhaseProgress&)> state,
                                                          std::function<void()> after) {
  if (!folder || !schedule.enabled()) return {};
  return [&schedule, &folder, out = *out_dir, &sim, state = std::move(state),
          after = std::move(after)](const PhaseProgress& pr) {
    if (!schedule.due()) return;
    nlohmann::json c = state(pr);
    schedule.write(*folder, out, sim.save_state(), std::move(c), after);
  };
}

void remove_checkpoint(const std::optional<RunFolder>& folder, const std::optional<fs::path>& out_dir) {
  if (!folder) return;
  std::error_code ec;
  fs::remove(checkpoint_path(*out_dir), ec);
}

std::unique_ptr<SnapshotSeries> open_snapshot_series(const std::optional<RunFolder>& folder, bool snapshots,
                                                     const nlohmann::json* resumed_seq) {
  if (!folder || !snapshots) return nullptr;
  if (resumed_seq)
    return std::make_unique<SnapshotSeries>(folder->dir(), resumed_seq->at("snapshot_frames").get<std::size_t>());
  return std::make_unique<SnapshotSeries>(folder->dir());
}

std::vector<ResumeInput> experiment_resume_inputs(const Experiment& e, const std::string& as_run) {
  std::vector<ResumeInput> in = {{"seed", e.seed, ""}, {"threads", e.threads, ""}};
  const nlohmann::json parameters = run_parameters_json(e);
  for (const auto& [k, v] : parameters.items()) in.push_back({k, v, ""});
  const std::string hash = fnv1a_hex(as_run);
  in.push_back({"experiment", hash, e.source.string() + " (hash " + hash + " of the experiment as run)"});
  return in;
}

}  // namespace cs::experiment
