// cargoslip liggghts: the tilting box on LIGGGHTS (see tilt_liggghts.h). The analysis and the run
// folder are our engine's (experiment::finish_tilt_run, with the time series' rows and profiles made
// by experiment::tilt_sample and tilt_profile); this file only turns LIGGGHTS' log and dumps into
// their inputs: phase records, the sampled series, the frame at the tilt's start, the end state.
#include "liggghts/tilt_liggghts.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "common/angle_units.h"
#include "common/error.h"
#include "common/files.h"
#include "common/progress.h"
#include "experiment/run_files.h"
#include "experiment/tilt_report.h"
#include "io/liggghts_dump.h"
#include "liggghts/deck.h"
#include "liggghts/run_log.h"
#include "liggghts/tools.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using namespace cs::experiment;

namespace {

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

// Reading the run back: the box's pose at a step (the tilt as the deck made it: whole steps at
// deck.rate from the tilt phase's first step) and a dump's particles and step.
struct TiltReadBack {
  TiltExperiment motion;
  std::int64_t tilt_step = 0;
  double dt = 0, density = 0;
  analysis::HoldPose pose_at_step(std::int64_t s) const { return tilt_pose(motion, double(s - tilt_step) * dt); }
  DumpState read_dump(const fs::path& f) const { return read_dump_state(f, dt, density); }
};

TiltFrame frame_of(const dem::Particles& p, double time) {
  return {time, point_of(p, time).kinetic_energy, p.id, p.x, p.mass};
}

// Phases: the log's markers and each phase's end dump; the frame at the tilt's start (the end of the
// phase before it) and its particles (for the first surface profile). Returns the run's end state.
DumpState read_phases(TiltOutcome& out, TiltRunRecord& rec, dem::Particles& at_tilt_start, const RunLog& lg,
                     const TiltDeck& deck, const fs::path& deck_dir, const TiltReadBack& rb, int tilt_index) {
  const Experiment& e = out.experiment.base;
  PhasePoint prev;  // the empty box at t = 0
  DumpState end;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const LogPhase& lp = lg.phases[i];
    auto [p, step] = rb.read_dump(deck_dir / deck.phase_dumps.at(i));
    const double t = double(step) * rb.dt;
    PhaseRecord r = log_phase_record(ph, lp, prev, point_of(p, t), rb.dt);
    if (ph.until == "charge_in" && lp.end_reason != "charge_in") out.status = "fill_incomplete";
    if (static_cast<int>(i) + 1 == tilt_index) {
      rec.before = frame_of(p, t);
      at_tilt_start = p;
    }
    out.phases.push_back(r);
    prev = r.end;
    end.particles = std::move(p);
    end.step = step;
  }
  return end;
}

// The time series from the sample dumps, each row made as our engine makes it at a check; the
// surface profile at the tilt's start and at every slide.profile_every of tilt.
void read_time_series(TiltOutcome& out, const RunLog& lg, const TiltDeck& deck, const fs::path& deck_dir,
                      const TiltReadBack& rb, const dem::Particles& at_tilt_start, const TiltFrame* before) {
  const TiltExperiment& x = out.experiment;
  const Experiment& e = x.base;
  analysis::SlipMonitor sampler(analysis::SlipRule{x.slide.speed, 0, x.slide.duration});
  analysis::DisplacementMonitor displaced;
  if (before) {
    displaced = analysis::DisplacementMonitor(before->id, before->x, tilt_pose(x, 0), x.slide.moved_distance);
    out.profiles.push_back(tilt_profile(at_tilt_start, before->time, x, tilt_pose(x, 0)));
  }
  const analysis::DisplacementMonitor inactive;
  for (const fs::path& f : dumps_by_step(deck_dir / "samples")) {
    auto [p, step] = rb.read_dump(f);
    if (p.size() == 0) continue;  // the empty box at step 0
    const double t = double(step) * rb.dt;
    const bool tilting = before && step > rb.tilt_step;
    const analysis::HoldPose pose = rb.pose_at_step(step);
    const std::string phase = phase_at_step(lg, e, step);
    out.series.push_back(tilt_sample(p, t, point_of(p, t).kinetic_energy, rb.motion, pose, phase, sampler,
                                     tilting ? displaced : inactive));
    if (tilting && tilt_profile_due(x, out.profiles.size(), pose.angle))
      out.profiles.push_back(tilt_profile(p, t, x, pose));
  }
}

nlohmann::json tilt_engine_json(const RunLog& lg, int np, const TiltDeck& deck, const TiltDeckOptions& dopt,
                                const std::vector<std::string>& differences) {
  nlohmann::json j = engine_json(lg, np, deck.insert_seed);
  j["tilt_steps"] = deck.tilt_steps;
  j["tilt_rate_deg_s"] = rad2deg(deck.rate);
  j["pour_region_moved_every_batches"] = deck.pour_batches;
  j["time_series"] = std::string("sample dumps every ") + std::to_string(deck.sample_steps) + " steps" +
                     (dopt.samples_all_phases ? "" : " (tilt phase only)");
  j["differences"] = differences;
  return j;
}

std::string notes_text(const TiltOutcome& out, int np, const std::vector<std::string>& differences) {
  const TiltExperiment& x = out.experiment;
  const auto& pm = x.base.particle_material;
  std::ostringstream os;
  os << "# " << x.base.name << " on LIGGGHTS 3.8 (mu_s " << pm.friction << ", mu_r " << pm.rolling_friction
     << ", seed " << x.base.seed << ", " << np << (np == 1 ? " rank" : " ranks") << ")\n\n"
     << "The same experiment file, run folder and analysis as `cargoslip tilt` on our engine: the deck and\n"
     << "LIGGGHTS' log are in `liggghts/` (`in.cargoslip`, `box.stl`, `log.liggghts`), the dumps were read\n"
     << "back into `timeseries.csv`, `surface_profile.csv`, `final.h5`, the snapshot series and\n"
     << "`summary.json` (the same keys as our engine's, plus `engine`).\n\n"
     << "## What LIGGGHTS does differently here\n\n";
  for (const auto& d : differences) os << "- " << d << "\n";
  os << "\nSo a grain-for-grain identical bed is not expected: the two engines' slide angles at one seed each\n"
     << "are two samples, and their difference is no equivalence test.\n";
  return os.str();
}

}  // namespace

std::vector<std::string> tilt_differences(const TiltExperiment& x, const TiltDeck& deck, const TiltDeckOptions& opt) {
  const double dt = x.base.numerics.dt;
  std::vector<std::string> v;
  v.push_back("the pour: LIGGGHTS' fix insert/rate/region places each batch at random positions in the pour's "
              "layer with its own generator (seeded with primes derived from the seed), not our engine's, and "
              "rounds each batch's mean count up or down at random: the same seed gives another bed, so a "
              "grain-for-grain identical bed is not expected");
  v.push_back("the pour's layer follows the bed every " + std::to_string(deck.pour_batches) + " batches (" +
              fixed(double(deck.pour_batches) * x.fill.batch_period, 3) +
              " s; each move re-creates the insertion) where our engine moves it before every batch; the level "
              "rule is the same (the slow grains below the layer, their volume over the floor at "
              "fill.bed_packing, plus fill.clearance, never lower, at most fill.max_region_bottom)");
  v.push_back("the tilt: fix move/mesh rotate about the hinge (origin 0 0 0, axis 0 -1 0) for " +
              std::to_string(deck.tilt_steps) + " whole steps at " + fixed(rad2deg(deck.rate), 7) +
              " deg/s (max_tilt over whole steps; the file's " + fixed(rad2deg(x.tilt.rate), 7) +
              " deg/s), then held; the read-back uses that rate");
  v.push_back("runs: LIGGGHTS sets a run up (neighbour lists rebuilt, forces recomputed, EPSD2's rolling spring "
              "advanced once more) after each fix, region or dump change: at every move of the pour, the "
              "strike-off, and the tilt's start and end (liggghts/ deck, results/liggghts/README.md \"Run "
              "boundaries\"); our engine has no such set-ups");
  v.push_back("walls: the box and the grating are one LIGGGHTS mesh of the same surfaces as our engine's walls, "
              "triangulated otherwise (liggghts/box.stl: the bar tops cut at every crossing so that no triangles "
              "overlap, where our engine's overlapping bar tops are one surface; no slivers, which LIGGGHTS "
              "refuses); LIGGGHTS' mesh contact (its edge and corner rules between neighbouring triangles) is its "
              "own");
  v.push_back(std::string("the time series: sample dumps every ") + std::to_string(deck.sample_steps) + " steps (" +
              fixed(double(deck.sample_steps) * dt, 4) + " s) on LIGGGHTS' step grid" +
              (opt.samples_all_phases ? "" : ", in the tilt phase only") +
              ", where our engine samples at each at-rest check counted from its phase's start; the at-rest "
              "rule is checked at the end of each run chunk of a phase, as on our engine");
  v.push_back("no checkpoints: a LIGGGHTS run is one mpirun");
  return v;
}

TiltOutcome run_tilt_liggghts(const TiltExperiment& e0, const RigOverrides& o, const TiltOptions& opt,
                              const EngineOptions& eng, const TiltDeckOptions& deck_opt) {
  const auto t0 = std::chrono::steady_clock::now();
  require(eng.np >= 1, "np", eng.np, "must be >= 1");
  require(!opt.checkpoint_every && !opt.resume, "--engine", "liggghts",
          "checkpoints (--checkpoint-every, --resume) are for our engine only");
  TiltOutcome out;
  out.experiment = with_overrides(e0, o);
  const TiltExperiment& x = out.experiment;
  const Experiment& e = x.base;
  LiggghtsRun liggghts(opt.quiet, opt.out_dir, e, e0.base.source);
  std::optional<RunFolder>& folder = liggghts.place.folder;
  const fs::path& deck_dir = liggghts.place.deck_dir;
  const TiltDeckOptions dopt = liggghts.read_back_options(deck_opt, opt.snapshots);
  const TiltDeck deck = write_tilt_deck(x, deck_dir, dopt);
  const double dt = e.numerics.dt;
  const Scenario sc = build_tilt_scenario(x, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));

  std::string log_text;
  const RunLog lg = run_deck(liggghts.tools, eng.np, liggghts.place, deck.input, liggghts.progress, "tilt run",
                             e.phases.size(), &log_text);

  // The tilt as the deck made it: whole steps at deck.rate from the tilt phase's first step.
  TiltReadBack rb{x, 0, dt, e.particle.density};
  rb.motion.tilt.rate = deck.rate;
  const int tilt_index = e.phase_index(x.tilt.phase);
  rb.tilt_step = lg.phases.at(tilt_index).start_step;

  TiltRunRecord rec;
  rec.tilt_start = tilt_index > 0 ? double(rb.tilt_step) * dt : std::numeric_limits<double>::infinity();
  dem::Particles at_tilt_start;
  const DumpState end = read_phases(out, rec, at_tilt_start, lg, deck, deck_dir, rb, tilt_index);
  const auto struck = log_markers(log_text, "CS_STRUCK");
  out.struck_off = struck.empty() ? 0 : static_cast<std::size_t>(std::llround(struck.back().second));
  if (out.struck_off == 0 && out.status == "ok") out.status = "box_not_full";
  // The series' rows with the tilt's own rate (rb.motion), its profiles and summary with the file's.
  read_time_series(out, lg, deck, deck_dir, rb, at_tilt_start, rec.before ? &*rec.before : nullptr);

  rec.final_particles = &end.particles;
  rec.final_time = double(end.step) * dt;
  rec.inserted = lg.inserted >= 0 ? lg.inserted : 0;
  rec.lost = rec.inserted - static_cast<std::int64_t>(out.struck_off) - static_cast<std::int64_t>(end.particles.size());
  rec.time_step = sc.time_step;
  rec.checkpoints = {{"written", 0}, {"every_s", nullptr}, {"resumes", 0}};
  const std::vector<std::string> differences = tilt_differences(x, deck, dopt);
  rec.engine = tilt_engine_json(lg, eng.np, deck, dopt, differences);
  rec.notes = notes_text(out, eng.np, differences);

  std::unique_ptr<SnapshotSeries> series;
  if (folder)
    series = tidy_run_folder(*folder, rec.extra_files, deck_dir, dt, rb.density, dopt.snapshots, eng.keep_deck);
  finish_tilt_run(out, rec, opt, folder ? &*folder : nullptr, std::move(series), t0);
  return out;
}

}  // namespace cs::liggghts
