// cargoslip liggghts: the hold on LIGGGHTS (see hold_liggghts.h). The analysis and the run folder are
// our engine's (experiment::finish_hold_run); this file only turns LIGGGHTS' log and dumps into its
// inputs: phase records, the sampled time series with the slip monitor fed, the frames at the
// roll's start, its turning point and the run's end.
#include "liggghts/hold_liggghts.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "analysis/centre_of_gravity.h"
#include "common/error.h"
#include "common/files.h"
#include "common/progress.h"
#include "common/version.h"
#include "experiment/run_files.h"
#include "io/liggghts_dump.h"
#include "liggghts/deck.h"
#include "liggghts/run_log.h"
#include "liggghts/tools.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using namespace cs::experiment;

namespace {

// Reading the run back: the hold's pose at a step (its motion as the deck made it: each leg is
// whole steps) and a dump's particles and step.
struct HoldReadBack {
  HoldExperiment motion;
  std::int64_t roll_step = 0;  // the roll phase's first step
  double dt = 0, density = 0;
  analysis::HoldPose pose_at_step(std::int64_t s) const { return hold_pose(motion, double(s - roll_step) * dt); }
  DumpState read_dump(const fs::path& f) const { return read_dump_state(f, dt, density); }
};

// Phases: the log's markers and each phase's end dump; the frame before the roll. Returns the
// run's end state.
DumpState read_phases(HoldOutcome& out, HoldRunRecord& rec, const RunLog& lg, const HoldDeck& deck,
                     const fs::path& deck_dir, const HoldReadBack& rb, int roll_index) {
  const Experiment& e = out.experiment.base;
  PhasePoint prev;  // the empty hold at t = 0
  DumpState end;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const LogPhase& lp = lg.phases[i];
    auto [p, step] = rb.read_dump(deck_dir / deck.phase_dumps.at(i));
    PhaseRecord r = log_phase_record(ph, lp, prev, point_of(p, double(step) * rb.dt), rb.dt);
    if (ph.until == "charge_in" && lp.end_reason != "charge_in") out.status = "loading_incomplete";
    if (static_cast<int>(i) + 1 == roll_index)
      rec.before = hold_frame(p, double(step) * rb.dt, rb.pose_at_step(step));
    out.phases.push_back(r);
    prev = r.end;
    end.particles = std::move(p);
    end.step = step;
  }
  if (roll_index == 0) rec.before = hold_frame(dem::Particles{}, out.roll_start, rb.pose_at_step(rb.roll_step));
  return end;
}

// The time series from the sample dumps, the slip monitor fed as our engine feeds it; the frame
// at the roll's turning point.
void read_time_series(HoldOutcome& out, HoldRunRecord& rec, analysis::SlipMonitor& monitor, const RunLog& lg,
                      const std::vector<std::pair<std::int64_t, double>>& spouts, const HoldDeck& deck,
                      const fs::path& deck_dir, const HoldReadBack& rb) {
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  for (const fs::path& f : dumps_by_step(deck_dir / "samples")) {
    auto [p, step] = rb.read_dump(f);
    if (p.size() == 0) continue;  // the empty hold at step 0
    const double t = double(step) * rb.dt;
    const analysis::HoldPose pose = rb.pose_at_step(step);
    HoldSample r;
    r.time = t;
    r.angle = pose.angle;
    r.rate = pose.rate;
    r.phase = phase_at_step(lg, e, step);
    r.particles = p.size();
    r.kinetic_energy = point_of(p, t).kinetic_energy;
    r.slipped_mass = monitor.add(t, p.x, p.v, p.mass, pose);
    r.slipped_mass_half = monitor.mass(0).back();
    r.slipped_mass_double = monitor.mass(2).back();
    r.cog_hold = analysis::centre_of_gravity_in_hold(p.x, p.mass, pose);
    r.spout_bottom = h.loading.clearance;
    for (const auto& [s, z] : spouts)
      if (s <= step) r.spout_bottom = z;
    out.series.push_back(r);
    if (!rec.at_max_roll && step >= rb.roll_step + deck.out_steps) rec.at_max_roll = hold_frame(p, t, pose);
  }
}

// summary.json's "engine": LIGGGHTS and how the deck moved the hold, fed it and sampled it.
nlohmann::json hold_engine_json(const RunLog& lg, int np, const HoldDeck& deck, const HoldDeckOptions& dopt) {
  nlohmann::json j = engine_json(lg, np, deck.insert_seed);
  j["roll_legs_steps"] = {deck.out_steps, deck.back_steps};
  j["roll_rates_rad_s"] = {deck.rate_out, deck.rate_back};
  j["spout_update_every_batches"] = deck.spout_batches;
  j["time_series"] = std::string("sample dumps every ") + std::to_string(deck.sample_steps) + " steps" +
                     (dopt.samples_all_phases ? "" : " (roll phase only)");
  return j;
}

}  // namespace

HoldOutcome run_hold_liggghts(const HoldExperiment& e0, const RigOverrides& o, const HoldOptions& opt,
                              const EngineOptions& eng, const HoldDeckOptions& deck_opt) {
  const auto t0 = std::chrono::steady_clock::now();
  require(eng.np >= 1, "np", eng.np, "must be >= 1");
  require(deck_opt.stop_after_steps < 0, "stop_after_steps", deck_opt.stop_after_steps,
          "a hold run reads its phases back: run the whole deck");
  HoldOutcome out;
  out.experiment = with_overrides(e0, o);
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  LiggghtsRun liggghts(opt.quiet, opt.out_dir, e, e0.base.source);
  std::optional<RunFolder>& folder = liggghts.place.folder;
  const fs::path& deck_dir = liggghts.place.deck_dir;
  const HoldDeckOptions dopt = liggghts.read_back_options(deck_opt, opt.snapshots);
  const HoldDeck deck = write_hold_deck(h, deck_dir, dopt);
  const double dt = e.numerics.dt;
  const Scenario sc = build_hold_scenario(h, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));

  std::string log_text;
  const RunLog lg = run_deck(liggghts.tools, eng.np, liggghts.place, deck.input, liggghts.progress, "hold run",
                             e.phases.size(), &log_text);

  // The hold's motion as the deck made it: each leg is whole steps (deck.out_steps, back_steps).
  HoldReadBack rb{h, 0, dt, e.particle.density};
  rb.motion.roll.out_time = double(deck.out_steps) * dt;
  rb.motion.roll.back_time = double(deck.back_steps) * dt;
  const int roll_index = e.phase_index(h.roll.phase);
  rb.roll_step = lg.phases.at(roll_index).start_step;
  out.roll_start = double(rb.roll_step) * dt;
  out.roll_end = double(lg.phases.at(roll_index).end_step) * dt;

  HoldRunRecord rec;
  const DumpState end = read_phases(out, rec, lg, deck, deck_dir, rb, roll_index);
  const auto spouts = log_markers(log_text, "CS_SPOUT");
  analysis::SlipMonitor monitor(hold_slip_rule(h));
  read_time_series(out, rec, monitor, lg, spouts, deck, deck_dir, rb);

  rec.after = hold_frame(end.particles, double(end.step) * dt, rb.pose_at_step(end.step));
  rec.inserted = lg.inserted >= 0 ? lg.inserted : 0;
  rec.lost = rec.inserted - static_cast<std::int64_t>(end.particles.size());
  rec.spout_bottom = spouts.empty() ? h.loading.clearance : spouts.back().second;
  rec.time_step = sc.time_step;
  rec.final_particles = &end.particles;
  rec.engine = hold_engine_json(lg, eng.np, deck, dopt);

  std::unique_ptr<SnapshotSeries> series;
  if (folder)
    series = tidy_run_folder(*folder, rec.extra_files, deck_dir, dt, rb.density, dopt.snapshots, eng.keep_deck);
  finish_hold_run(out, monitor, rec, opt, folder ? &*folder : nullptr, std::move(series), t0);
  return out;
}

}  // namespace cs::liggghts
