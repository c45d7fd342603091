// cargoslip liggghts: the rig on LIGGGHTS (see rig_liggghts.h). The summary's keys are those of
// experiment::run_rig's summary.json; "engine" says which engine and how it ran.
#include "liggghts/rig_liggghts.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/progress.h"
#include "common/version.h"
#include "experiment/rig_measure.h"
#include "experiment/run_files.h"
#include "experiment/sequence.h"
#include "geometry/rig_walls.h"
#include "io/liggghts_dump.h"
#include "liggghts/deck.h"
#include "liggghts/run_log.h"
#include "liggghts/tools.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using namespace cs::experiment;

namespace {

// The discharge from the log's checks, as our engine: gate opening (at step lp.start_step, the
// settled state before it) until 95 % of the particles that end below the middle floor have
// passed it; the flow's end: the last change of that count.
void measure_discharge(RigOutcome& out, const LogPhase& lp, const dem::Particles& settled, const Experiment& e) {
  const double dt = e.numerics.dt;
  std::int64_t n0 = 0;
  for (const auto& x : settled.x) n0 += x.z() < e.rig.z_middle_floor;
  std::vector<std::pair<std::int64_t, std::int64_t>> counts = {{lp.start_step, n0}};
  counts.insert(counts.end(), lp.checks.begin(), lp.checks.end());
  const double nf = double(counts.back().second);
  const double target = double(n0) + 0.95 * (nf - double(n0));
  out.discharge_time_s = 0;
  for (const auto& [s, n] : counts)
    if (double(n) >= target) {
      out.discharge_time_s = double(s - lp.start_step) * dt;
      break;
    }
  std::int64_t end_step = lp.start_step;
  for (std::size_t k = 1; k < counts.size(); ++k)
    if (counts[k].second != counts[k - 1].second) end_step = counts[k].first;
  out.flow_end_time_s = double(end_step - lp.start_step) * dt;
}

// The run's end state: its particles and time.
struct EndState {
  dem::Particles particles;
  double time = 0;
};

// Phases, from the log's markers and each phase's end dump (read by read_phase(i): particles and
// time); the fill time, the gate's opening, the settled angles and the discharge on the way.
template <class ReadPhase>
EndState read_phases(RigOutcome& out, const RunLog& lg, const Experiment& e, const ReadPhase& read_phase) {
  const double dt = e.numerics.dt;
  PhasePoint prev;  // the empty rig at t = 0
  EndState end;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const LogPhase& lp = lg.phases[i];
    auto [p, t] = read_phase(i);
    PhaseRecord rec = log_phase_record(ph, lp, prev, point_of(p, t), dt);
    if (ph.until == "charge_in") {
      if (lp.charge_in_step >= 0) out.fill_time_s = rec.charge_in_time;
      if (lp.end_reason != "charge_in") out.status = "fill_incomplete";
    }
    const bool opens_gate = std::find(ph.remove_walls.begin(), ph.remove_walls.end(), "gate") != ph.remove_walls.end();
    if (opens_gate) {
      out.gate_open_time_s = double(lp.start_step) * dt;
      if (i > 0 && !out.settled_angles) {
        auto [ps, ts] = read_phase(i - 1);
        out.settled_angles = measure_settled_angles(e, ps, ts);
        measure_discharge(out, lp, ps, e);
      }
    }
    out.phases.push_back(rec);
    prev = rec.end;
    end.particles = std::move(p);
    end.time = t;
  }
  return end;
}

// Measure, exactly as for our engine.
void measure_rig_end(RigOutcome& out, const Experiment& e, const EndState& end, std::int64_t inserted) {
  out.accounting = account_rig(e, end.particles, inserted, inserted - static_cast<std::int64_t>(end.particles.size()),
                               out.middle_mass_kg, out.bottom_mass_kg);
  const Accounting& a = out.accounting;
  out.inserted_mass_kg = double(inserted) * e.particle.mass();
  if (out.status == "ok" && inserted != static_cast<std::int64_t>(e.charge_particles())) out.status = "fill_incomplete";
  if (out.status == "ok" && (!a.balanced() || a.lost > 0 || a.out_of_bounds > 0)) out.status = "particles_unaccounted";
  out.angles = measure_rig_angles(e, end.particles, end.time);
}

// The run folder's files (final.h5, the snapshot series, summary.json; the deck and log unless
// not kept), then the folder committed.
void finish_rig_folder(RunFolder& folder, RigOutcome& out, const EndState& end, const fs::path& deck_dir,
                       bool snapshots, bool keep_deck) {
  const Experiment& e = out.experiment;
  nlohmann::json& j = out.summary;
  write_frame_file(folder.dir() / "final.h5", end.particles, end.time);
  j["files"] = {{"experiment", "experiment.toml"},
                {"final", "final.h5"},
                {"summary", "summary.json"},
                {"liggghts_deck", "liggghts/in.cargoslip"},
                {"liggghts_log", "liggghts/log.liggghts"}};
  if (snapshots) {
    // The snapshot dumps become the same HDF5/XDMF series as our engine's (then are removed).
    {
      SnapshotSeries series(folder.dir());
      append_dump_frames(series, deck_dir / "snapshots", e.numerics.dt, e.particle.density);
      j["files"]["snapshots"] = "snapshots.h5";
      j["files"]["xdmf"] = "snapshots.xdmf";
      j["snapshot_frames"] = series.frames();
    }
    std::error_code ec;
    fs::remove_all(deck_dir / "snapshots", ec);
  }
  if (!keep_deck) {
    std::error_code ec;
    fs::remove_all(deck_dir, ec);
    j["files"].erase("liggghts_deck");
    j["files"].erase("liggghts_log");
  }
  write_file_atomic(folder.dir() / "summary.json", j.dump(2) + "\n");
  folder.commit();
  out.run_folder = folder.final_path();
}

}  // namespace

RigOutcome run_rig_liggghts(const Experiment& e0, const RigOverrides& o, const RunOptions& opt,
                            const EngineOptions& eng) {
  const auto t0 = std::chrono::steady_clock::now();
  require(eng.np >= 1, "np", eng.np, "must be >= 1");
  require(!opt.restart && !opt.restart_file, "--restart", opt.restart_file ? opt.restart_file->string() : "(state)",
          "restarts from our engine's state files are not available with --engine liggghts");
  require(!opt.keep_states, "keep_states", "true", "engine states are not available with --engine liggghts");
  RigOutcome out;
  out.experiment = with_overrides(e0, o);
  const Experiment& e = out.experiment;
  require(e.kind == "rig", "kind", "\"" + e.kind + "\"", "run_rig_liggghts runs the rig only");
  const Tools tools = find_tools();
  Progress progress(!opt.quiet);

  RunPlace place;
  open_run_place(place, opt.out_dir, e, e0.source);
  std::optional<RunFolder>& folder = place.folder;
  const fs::path& deck_dir = place.deck_dir;
  DeckOptions dopt;
  dopt.snapshots = folder && opt.snapshots;
  const Deck deck = write_deck(e, deck_dir, dopt);
  const Scenario sc = build_scenario(e, 1);  // for the time-step report only

  const RunLog lg = run_deck(tools, eng.np, place, deck.input, progress, "run", e.phases.size());
  const double dt = e.numerics.dt;
  const double density = e.particle.density;
  auto read_phase = [&](std::size_t i) {
    const io::DumpFrame f = io::read_liggghts_dump(deck_dir / deck.phase_dumps.at(i), -1, dt);
    return std::make_pair(to_particles(f.frame, density), double(f.timestep) * dt);
  };
  const std::int64_t inserted = lg.inserted >= 0 ? lg.inserted : 0;
  const EndState end = read_phases(out, lg, e, read_phase);

  measure_rig_end(out, e, end, inserted);
  out.particle_steps = lg.particle_steps;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.particle_steps_per_s = out.wall_seconds > 0 ? out.particle_steps / out.wall_seconds : 0;

  nlohmann::json& j = out.summary;
  j["cargoslip_version"] = version();
  j["experiment"] = {{"name", e.name}, {"kind", e.kind}, {"file", e0.source.string()}};
  j["engine"] = engine_json(lg, eng.np, deck.insert_seed);
  j["status"] = out.status;
  write_rig_summary_fields(j, e, out, sc.time_step);
  j["wall_seconds"] = out.wall_seconds;
  j["particle_steps"] = out.particle_steps;
  j["particle_steps_per_s"] = out.particle_steps_per_s;
  j["restarted_from"] = nullptr;
  if (folder) finish_rig_folder(*folder, out, end, deck_dir, dopt.snapshots, eng.keep_deck);
  return out;
}

}  // namespace cs::liggghts
