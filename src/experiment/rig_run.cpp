// cargoslip experiment: the calibration rig run (see rig_run.h).
#include "experiment/rig_run.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/progress.h"
#include "common/version.h"
#include "experiment/checkpoint.h"
#include "experiment/insertion.h"
#include "experiment/rig_measure.h"
#include "experiment/run_files.h"
#include "geometry/rig_walls.h"

namespace cs::experiment {
namespace fs = std::filesystem;

nlohmann::json Accounting::to_json() const {
  return {{"inserted", inserted},         {"middle_chamber", middle_chamber}, {"bottom_chamber", bottom_chamber},
          {"above_middle_chamber", above}, {"lost", lost},                     {"out_of_bounds", out_of_bounds},
          {"balanced", balanced()}};
}

Experiment with_overrides(const Experiment& e, const RigOverrides& o) {
  Experiment x = e;
  auto set = [&](const std::optional<double>& v, double& field, const std::string& key, const std::string& why,
                 bool allow_zero = true) {
    if (!v) return;
    require(std::isfinite(*v) && (allow_zero ? *v >= 0 : *v > 0), key, *v, why);
    field = *v;
    set_table_number(x, key, *v);
  };
  set(o.mu_s, x.particle_material.friction, "materials.particle.friction", "mu_s must be >= 0");
  set(o.mu_r, x.particle_material.rolling_friction, "materials.particle.rolling_friction", "mu_r must be >= 0");
  if (o.restitution) {
    require(*o.restitution > 0 && *o.restitution <= 1, "restitution", *o.restitution, "must be in (0, 1]");
    x.particle_material.restitution = *o.restitution;
    x.wall_material.restitution = *o.restitution;
    set_table_number(x, "materials.particle.restitution", *o.restitution);
    set_table_number(x, "materials.wall.restitution", *o.restitution);
  }
  set(o.wall_friction, x.wall_material.friction, "materials.wall.friction", "must be >= 0");
  if (o.seed) {
    x.seed = *o.seed;
    x.table.at_path("run").as_table()->insert_or_assign("seed", static_cast<std::int64_t>(*o.seed));
  }
  if (o.threads) {
    require(*o.threads >= 0, "threads", *o.threads, "must be >= 0");
    x.threads = *o.threads;
    x.table.at_path("run").as_table()->insert_or_assign("threads", static_cast<std::int64_t>(*o.threads));
  }
  return x;
}

Accounting account_rig(const Experiment& e, const dem::Particles& p, std::int64_t inserted, std::int64_t lost,
                       double& middle_mass, double& bottom_mass) {
  Accounting a;
  a.inserted = inserted;
  a.lost = lost;
  middle_mass = bottom_mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    switch (geometry::classify(e.rig, p.x[i])) {
      case geometry::RigRegion::bottom_chamber:
        ++a.bottom_chamber;
        bottom_mass += p.mass[i];
        break;
      case geometry::RigRegion::middle_chamber:
        ++a.middle_chamber;
        middle_mass += p.mass[i];
        break;
      case geometry::RigRegion::above:
        ++a.above;
        break;
      case geometry::RigRegion::outside:
        ++a.out_of_bounds;
        break;
    }
  }
  return a;
}

static std::size_t count_below(const dem::Particles& p, double z) {
  std::size_t n = 0;
  for (const auto& x : p.x) n += x.z() < z;
  return n;
}

void write_rig_summary_fields(nlohmann::json& j, const Experiment& e, const RigOutcome& out,
                              const dem::TimeStepReport& ts) {
  j["parameters"] = run_parameters_json(e);
  j["time_step"] = {{"dt_s", e.numerics.dt},
                    {"rayleigh_time_s", ts.rayleigh},
                    {"hertz_time_s", ts.hertz},
                    {"hertz_impact_speed_m_s", ts.impact_speed},
                    {"fraction_of_rayleigh", ts.fraction_rayleigh()}};
  j["seed"] = e.seed;
  j["threads"] = e.threads;
  j["charge"] = {{"mass_kg", e.feed.charge_mass},
                 {"particles", e.charge_particles()},
                 {"particle_mass_kg", e.particle.mass()},
                 {"inserted_mass_kg", out.inserted_mass_kg},
                 {"mass_rate_kg_s", e.feed.mass_rate},
                 {"batch_period_s", e.feed.batch_period},
                 {"fill_time_s", out.fill_time_s}};
  j["phases"] = nlohmann::json::array();
  for (const auto& r : out.phases) j["phases"].push_back(r.to_json());
  j["accounting"] = out.accounting.to_json();
  j["middle_mass_kg"] = out.middle_mass_kg;
  j["bottom_mass_kg"] = out.bottom_mass_kg;
  j["gate_open_time_s"] = out.gate_open_time_s;
  j["discharge_time_s"] = out.discharge_time_s;
  j["discharge_flow_end_s"] = out.flow_end_time_s;
  j["angles"] = out.angles ? *out.angles : nlohmann::json(nullptr);
  j["settled_angles"] = out.settled_angles ? *out.settled_angles : nlohmann::json(nullptr);
}

namespace {

constexpr const char* kRigCheckpointFormat = "cargoslip-rig-checkpoint";

// Where the run starts: the first phase to run and, for a restart, the state it starts from.
struct RigStart {
  std::size_t first = 0;
  bool restarting = false;
  dem::EngineState loaded;                    // the state read from --restart
  const dem::EngineState* restart = nullptr;  // the restart's state (given or loaded)
};

// Which phases to run: all, or, for a restart, those after --restart-after (which must not come
// before the fill: the feed's state is not saved).
void plan_start(RigStart& s, const Experiment& e, const RunOptions& opt) {
  s.restart = opt.restart;
  const int fill_index = [&] {
    for (std::size_t i = 0; i < e.phases.size(); ++i)
      if (e.phases[i].until == "charge_in") return static_cast<int>(i);
    return -1;
  }();
  s.restarting = s.restart || opt.restart_file;
  if (s.restarting) {
    const int k = e.phase_index(opt.restart_after);
    require(k >= 0, "--restart-after", opt.restart_after, "no such phase in phases.sequence");
    require(k >= fill_index, "--restart-after", opt.restart_after,
            "a restart must come after the fill phase (the feed's state is not saved)");
    s.first = static_cast<std::size_t>(k) + 1;
    if (!s.restart) {
      s.loaded = read_state_file(*opt.restart_file);
      s.restart = &s.loaded;
    }
  }
}

// The options that name phases or exclude each other.
void check_run_options(const Experiment& e, const RunOptions& opt, bool restarting) {
  if (!opt.save_state_after.empty())
    require(e.phase_index(opt.save_state_after) >= 0, "--save-state-at", opt.save_state_after,
            "no such phase in phases.sequence");
  if (opt.resume && opt.out_dir)
    require(!restarting, "--resume", opt.out_dir->string(), "cannot be combined with --restart");
  check_checkpoint_options(opt.out_dir, opt.checkpoint_every, opt.resume);
}

// What the sequence keeps above the engine (restored from a checkpoint on --resume).
struct RigSequenceState {
  // The bottom chamber's particle count at every at-rest check after the gate opens.
  std::vector<std::pair<double, std::size_t>> bottom_count;
  bool watching_discharge = false;
  std::string state_file;
  // A run restarted from a saved state says so in its summary (and a checkpoint of it keeps that).
  nlohmann::json restarted_from = nullptr;
};

// A resumed run: the checkpoint's engine state and sequence state, and where its phase stood.
struct RigResume {
  dem::EngineState state;
  nlohmann::json seq;
  std::optional<PhaseProgress> at;
};

// Read a resumed run's checkpoint into r, the outcome so far and the sequence state; the run
// starts at the checkpoint's phase. The checkpoint must be of the same inputs (the experiment as run).
void read_rig_checkpoint(RigResume& r, std::size_t& first, RigOutcome& out, RigSequenceState& seq,
                         CheckpointSchedule& schedule, const std::string& as_run, const Experiment& e,
                         const RunOptions& opt) {
  CheckpointFile cf = read_checkpoint(*opt.out_dir, kRigCheckpointFormat, "rig");
  r.state = std::move(cf.state);
  r.seq = std::move(cf.seq);
  const nlohmann::json& ckpt = r.seq;
  const std::string& where = cf.where;
  read_checkpoint_fields(where, [&] {
    if (ckpt.at("experiment_as_run").get<std::string>() != as_run) {
      const auto& p = ckpt.at("parameters");
      std::ostringstream os;
      os << "the checkpoint was written for other inputs (its mu_s " << p.at("mu_s") << ", mu_r " << p.at("mu_r")
         << ", seed " << p.at("seed") << ", threads " << p.at("threads") << ", experiment " << p.at("experiment")
         << "); give the same experiment and options, or another --out";
      throw InputError("--resume " + where + ": " + os.str());
    }
    r.at = PhaseProgress::from_json(ckpt.at("phase"));
    first = r.at->index;
    for (const auto& rec : ckpt.at("phases_done")) out.phases.push_back(PhaseRecord::from_json(rec));
    for (const auto& tn : ckpt.at("bottom_count"))
      seq.bottom_count.emplace_back(tn.at(0).get<double>(), tn.at(1).get<std::size_t>());
    seq.watching_discharge = ckpt.at("watching_discharge").get<bool>();
    out.gate_open_time_s = ckpt.at("gate_open_time_s").get<double>();
    out.fill_time_s = ckpt.at("fill_time_s").get<double>();
    out.status = ckpt.at("status").get<std::string>();
    if (!ckpt.at("settled_angles").is_null()) out.settled_angles = ckpt.at("settled_angles");
    seq.state_file = ckpt.at("state_file").get<std::string>();
    seq.restarted_from = ckpt.value("restarted_from", nlohmann::json(nullptr));  // (absent in the first checkpoints)
    schedule.resume_from(ckpt);
    ckpt.at("snapshot_frames").get<std::size_t>();
  });
  if (r.at->index >= e.phases.size())
    throw InputError("--resume " + where + ": the checkpoint's phase is not in phases.sequence");
}

// The engine's and the feed's state at the run's start: a restart's saved state (the feed done)
// or a checkpoint's (the feed as it stood).
void load_start(dem::Simulation& sim, BoxInserter& feed, const RigStart& s, const RigResume& r, const Experiment& e,
                const RunOptions& opt) {
  if (s.restart) {
    const dem::EngineState* restart = s.restart;
    // The next phase's start (removing the gate) makes the engine build its neighbour list
    // afresh in the continuous run; a restart must do the same, so it gets no saved list to
    // reconstruct (the contact histories travel in the state's contact list either way).
    dem::EngineState fresh;
    const bool removes = s.first < e.phases.size() && !e.phases[s.first].remove_walls.empty();
    if (removes) {
      fresh = *restart;
      fresh.x_at_build.clear();
      fresh.skin_at_build.clear();
      restart = &fresh;
    }
    sim.load_state(*restart);
    require(static_cast<std::size_t>(sim.particles().size() + sim.lost()) == e.charge_particles(), "--restart",
            opt.restart_file ? opt.restart_file->string() : std::string("(state)"),
            "the state's particle count does not match the experiment's charge");
    feed.mark_done();
  }
  if (r.at) {
    sim.load_state(r.state);
    restore_feed(feed, r.seq, checkpoint_path(*opt.out_dir).string());
  }
}

// RUN/experiment.toml: the experiment as run, its header naming the source and the overrides.
void write_experiment_as_run(const RunFolder& folder, const Experiment& e, const Experiment& e0) {
  std::ostringstream hdr;
  hdr << "experiment as run by cargoslip " << version() << " (from " << e0.source.string() << ")\n"
      << "overrides applied: mu_s = " << e.particle_material.friction
      << ", mu_r = " << e.particle_material.rolling_friction << ", seed = " << e.seed;
  write_file_atomic(folder.dir() / "experiment.toml", to_toml(e, hdr.str()));
}

// A checkpoint's sequence state: everything above the engine that the rest of the run reads.
nlohmann::json rig_checkpoint(const PhaseProgress& pr, const std::string& as_run, const Experiment& e,
                              const Experiment& e0, const RigOutcome& out, const BoxInserter& feed,
                              const RigSequenceState& seq, std::size_t snapshot_frames) {
  nlohmann::json c;
  c["experiment_as_run"] = as_run;
  c["parameters"] = {{"mu_s", e.particle_material.friction}, {"mu_r", e.particle_material.rolling_friction},
                     {"seed", e.seed},    {"threads", e.threads},
                     {"experiment", e0.source.string()}};
  c["phase"] = pr.to_json();
  c["phases_done"] = nlohmann::json::array();
  for (const auto& r : out.phases) c["phases_done"].push_back(r.to_json());
  c["feed"] = feed.state();
  c["bottom_count"] = nlohmann::json::array();
  for (const auto& [t, n] : seq.bottom_count) c["bottom_count"].push_back({t, n});
  c["watching_discharge"] = seq.watching_discharge;
  c["gate_open_time_s"] = out.gate_open_time_s;
  c["fill_time_s"] = out.fill_time_s;
  c["status"] = out.status;
  c["settled_angles"] = out.settled_angles ? *out.settled_angles : nlohmann::json(nullptr);
  c["state_file"] = seq.state_file;
  c["restarted_from"] = seq.restarted_from;
  c["snapshot_frames"] = snapshot_frames;
  return c;
}

// The gate opens: its time, the bottom chamber's count from now on, and the settled pile's angles
// (measured once, before the discharge).
void open_gate(RigOutcome& out, RigSequenceState& seq, const dem::Simulation& sim, const Experiment& e,
               std::size_t phase) {
  out.gate_open_time_s = sim.time();
  seq.watching_discharge = true;
  seq.bottom_count.emplace_back(sim.time(), count_below(sim.particles(), e.rig.z_middle_floor));
  if (phase > 0 && !out.settled_angles) out.settled_angles = measure_settled_angles(e, sim.particles(), sim.time());
}

// The state at the end of phase `name` (--save-state-at): into the run folder and/or the outcome.
void save_phase_state(RigOutcome& out, RigSequenceState& seq, const dem::Simulation& sim,
                      const std::optional<RunFolder>& folder, const std::string& name, bool keep_states) {
  dem::EngineState st = sim.save_state();
  if (folder) {
    seq.state_file = name == "settle" ? "settled.state.h5" : name + ".state.h5";
    write_state_file(folder->dir() / seq.state_file, st);
  }
  if (keep_states) out.saved_state = std::move(st);
}

// Discharge time: gate opening until 95 % of the particles that end in the bottom chamber have
// passed the middle floor (robust to the last few grains trickling off the plates); the end of
// the flow: the last change of the count.
void measure_discharge(RigOutcome& out, const std::vector<std::pair<double, std::size_t>>& bottom_count,
                       const dem::Particles& p, const Experiment& e) {
  const std::size_t n0 = bottom_count.front().second;
  const std::size_t nf = count_below(p, e.rig.z_middle_floor);
  const double target = n0 + 0.95 * (static_cast<double>(nf) - static_cast<double>(n0));
  out.discharge_time_s = 0;
  for (const auto& [t, n] : bottom_count)
    if (static_cast<double>(n) >= target) {
      out.discharge_time_s = t - out.gate_open_time_s;
      break;
    }
  out.flow_end_time_s = out.gate_open_time_s;
  for (std::size_t k = 1; k < bottom_count.size(); ++k)
    if (bottom_count[k].second != bottom_count[k - 1].second) out.flow_end_time_s = bottom_count[k].first;
  out.flow_end_time_s -= out.gate_open_time_s;
}

// Measure: the accounting of the particles, the status, the angles and the run's throughput.
void measure_rig_end(RigOutcome& out, const Experiment& e, const dem::Simulation& sim, std::int64_t inserted,
                     const CheckpointSchedule& schedule, bool keep_states) {
  out.accounting = account_rig(e, sim.particles(), inserted, sim.lost(), out.middle_mass_kg, out.bottom_mass_kg);
  out.inserted_mass_kg = static_cast<double>(inserted) * e.particle.mass();
  if (out.status == "ok" && (!out.accounting.balanced() || out.accounting.lost > 0 || out.accounting.out_of_bounds > 0))
    out.status = "particles_unaccounted";
  out.angles = measure_rig_angles(e, sim.particles(), sim.time());
  for (const auto& r : out.phases) out.particle_steps += r.particle_steps;
  out.wall_seconds = schedule.wall_seconds();
  out.particle_steps_per_s = out.wall_seconds > 0 ? out.particle_steps / out.wall_seconds : 0;
  if (keep_states) out.final_state = sim.save_state();
}

// summary.json's fields (the files written are added by finish_rig_folder).
void write_rig_summary(RigOutcome& out, const Experiment& e, const Experiment& e0, const dem::TimeStepReport& ts,
                       const CheckpointSchedule& schedule, const nlohmann::json& restarted_from) {
  nlohmann::json& j = out.summary;
  j["cargoslip_version"] = version();
  j["experiment"] = {{"name", e.name}, {"kind", e.kind}, {"file", e0.source.string()}};
  j["status"] = out.status;
  write_rig_summary_fields(j, e, out, ts);
  j["wall_seconds"] = out.wall_seconds;
  // Process CPU time (all threads): on a shared machine wall time depends on the load.
  j["cpu_seconds"] = schedule.cpu_seconds();
  j["particle_steps"] = out.particle_steps;
  j["particle_steps_per_s"] = out.particle_steps_per_s;
  j["restarted_from"] = restarted_from;
  j["checkpoints"] = schedule.summary();
}

// The run folder's last files (final.h5, the closed snapshot series, summary.json), then the
// folder committed; the checkpoint removed (the finished run needs none).
void finish_rig_folder(RunFolder& folder, RigOutcome& out, const dem::Simulation& sim,
                       std::unique_ptr<SnapshotSeries>& series, const std::string& state_file,
                       const fs::path& out_dir) {
  nlohmann::json& j = out.summary;
  std::error_code ec;
  std::filesystem::remove(checkpoint_path(out_dir), ec);  // the finished run needs none
  write_frame_file(folder.dir() / "final.h5", sim.particles(), sim.time());
  j["files"] = {{"experiment", "experiment.toml"}, {"final", "final.h5"}, {"summary", "summary.json"}};
  if (series) {
    j["files"]["snapshots"] = "snapshots.h5";
    j["files"]["xdmf"] = "snapshots.xdmf";
    j["snapshot_frames"] = series->frames();
    series.reset();  // close the files before the folder is committed
  }
  if (!state_file.empty()) j["files"]["state"] = state_file;
  write_file_atomic(folder.dir() / "summary.json", j.dump(2) + "\n");
  folder.commit();
  out.run_folder = folder.final_path();
}

}  // namespace

RigOutcome run_rig(const Experiment& e0, const RigOverrides& o, const RunOptions& opt) {
  // The run's clocks (over all its sittings) and when it writes checkpoints.
  CheckpointSchedule schedule(kRigCheckpointFormat, opt.checkpoint_every);
  RigOutcome out;
  out.experiment = with_overrides(e0, o);
  const Experiment& e = out.experiment;
  Progress progress(!opt.quiet, opt.progress_interval_s, opt.progress_label);

  RigStart start;
  plan_start(start, e, opt);
  check_run_options(e, opt, start.restarting);

  std::optional<RunFolder> folder;
  open_run_folder(folder, opt.out_dir, opt.resume);
  const std::string as_run = to_toml(e, "");

  RigSequenceState seq;
  if (start.restarting)
    seq.restarted_from = {{"file", opt.restart_file ? opt.restart_file->string() : ""},
                          {"after_phase", opt.restart_after},
                          {"time_s", start.restart->time}};
  RigResume resume;
  if (opt.resume) read_rig_checkpoint(resume, start.first, out, seq, schedule, as_run, e, opt);

  Scenario sc = build_scenario(e, e.threads);
  dem::Simulation& sim = *sc.sim;
  BoxInserter feed(e.feed, e.particle, e.charge_particles(), sc.particle_material, e.seed);
  load_start(sim, feed, start, resume, e, opt);
  if (folder) write_experiment_as_run(*folder, e, e0);
  std::unique_ptr<SnapshotSeries> series =
      open_snapshot_series(folder, opt.snapshots, resume.at ? &resume.seq : nullptr);

  SequenceRunner runner(e, sc, &feed, progress);
  SequenceHooks hooks;
  if (series) hooks.snapshot = [&](const dem::Simulation& s) { series->write(s.particles(), s.time()); };
  hooks.check = [&](const dem::Simulation& s) {
    if (seq.watching_discharge)
      seq.bottom_count.emplace_back(s.time(), count_below(s.particles(), e.rig.z_middle_floor));
  };
  hooks.checkpoint = checkpoint_hook(schedule, folder, opt.out_dir, sim, [&](const PhaseProgress& pr) {
    return rig_checkpoint(pr, as_run, e, e0, out, feed, seq, series ? series->frames() : 0);
  }, opt.after_checkpoint);
  const std::size_t first = start.first;
  for (std::size_t i = first; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const bool opens_gate = std::find(ph.remove_walls.begin(), ph.remove_walls.end(), "gate") != ph.remove_walls.end();
    const bool resumed_phase = resume.at && i == first;
    if (opens_gate && !resumed_phase) open_gate(out, seq, sim, e, i);
    PhaseRecord rec = runner.run_phase(i, hooks, resumed_phase ? &*resume.at : nullptr);
    if (ph.until == "charge_in") {
      out.fill_time_s = rec.charge_in_time;
      if (!feed.done()) out.status = "fill_incomplete";
    }
    out.phases.push_back(rec);
    if (ph.name == opt.save_state_after) save_phase_state(out, seq, sim, folder, ph.name, opt.keep_states);
  }
  if (seq.watching_discharge) measure_discharge(out, seq.bottom_count, sim.particles(), e);

  const std::int64_t inserted = start.restart ? static_cast<std::int64_t>(e.charge_particles())
                                              : static_cast<std::int64_t>(feed.inserted());
  measure_rig_end(out, e, sim, inserted, schedule, opt.keep_states);
  write_rig_summary(out, e, e0, sc.time_step, schedule, seq.restarted_from);
  if (folder) finish_rig_folder(*folder, out, sim, series, seq.state_file, *opt.out_dir);
  return out;
}

}  // namespace cs::experiment
