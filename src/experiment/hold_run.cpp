// cargoslip experiment: the hold roll run (see hold_run.h).
#include "experiment/hold_run.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/centre_of_gravity.h"
#include "analysis/pile_shape.h"
#include "common/error.h"
#include "common/files.h"
#include "common/hash.h"
#include "common/progress.h"
#include "common/version.h"
#include "experiment/checkpoint.h"
#include "experiment/hold_cost.h"
#include "experiment/insertion.h"
#include "experiment/run_files.h"
#include "geometry/hold_walls.h"

namespace cs::experiment {
namespace fs = std::filesystem;
using analysis::HoldPose;
using analysis::Vec3;

HoldExperiment with_overrides(const HoldExperiment& e, const RigOverrides& o) {
  HoldExperiment h = e;
  h.base = with_overrides(e.base, o);
  return h;
}

Scenario build_hold_scenario(const HoldExperiment& h, int threads, std::shared_ptr<double> roll_start) {
  const Experiment& e = h.base;
  // Gravity is fixed in the world frame; the hold's walls rotate.
  Scenario sc = engine_scenario(e, threads, {false, h.periodic(), false});
  const double margin = e.particle.diameter;
  dem::WallGroup g = geometry::build_hold_walls(h.geometry, sc.wall_material, e.domain.lo.y() - margin,
                                                e.domain.hi.y() + margin);
  // One rigid body rotating about the roll axis (parallel to y through x = roll_axis_x, z =
  // roll_axis_z); positive angles about -y are anticlockwise looking forward (starboard up). The
  // motion is a function of absolute time, offset to the roll's start (set when the phase begins).
  g.motion.axis_point = dem::Vec3(h.geometry.roll_axis_x, 0, h.geometry.roll_axis_z);
  g.motion.axis = -dem::Vec3::UnitY();
  const RollProfile prof = h.roll;
  g.motion.angle = [roll_start, prof](double t) { return prof.angle(t - *roll_start); };
  g.motion.angular_rate = [roll_start, prof](double t) { return prof.rate(t - *roll_start); };
  sc.wall_groups["hold"] = sc.sim->add_wall_group(g);
  return sc;
}

namespace {

// Top of the pile under the source: the highest slow particle (speed < 1 m/s, so not one falling
// in the stream) below the loading region, in the source's footprint. 0 (the tank top) if none.
double pile_top(const dem::Particles& p, const HoldLoading& L, double region_bottom) {
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.x[i];
    const bool under = L.source == "stream" ? x.x() * x.x() + x.y() * x.y() < L.stream_radius * L.stream_radius
                                            : std::fabs(x.x()) < L.line_half_width;
    if (!under || x.z() >= region_bottom || p.v[i].squaredNorm() > 1.0) continue;
    top = std::max(top, x.z() + p.radius[i]);
  }
  return top;
}

HoldFrame grab(const dem::Simulation& sim, const HoldPose& pose) { return hold_frame(sim.particles(), sim.time(), pose); }

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

HoldPose hold_pose(const HoldExperiment& h, double tau) {
  HoldPose p;
  p.angle = h.roll.angle(tau);
  p.rate = h.roll.rate(tau);
  p.axis_point = Vec3(h.geometry.roll_axis_x, 0, h.geometry.roll_axis_z);
  p.axis = -Vec3::UnitY();
  return p;
}

analysis::SlipRule hold_slip_rule(const HoldExperiment& h) {
  const Experiment& e = h.base;
  analysis::SlipRule rule;
  rule.speed = h.slip.speed;
  rule.mass = h.slip.mass_fraction * static_cast<double>(e.charge_particles()) * e.particle.mass();
  rule.duration = h.slip.duration;
  return rule;
}

HoldFrame hold_frame(const dem::Particles& p, double time, const HoldPose& pose) {
  return {time, pose, p.id, p.x, p.mass};
}

namespace {

constexpr const char* kHoldCheckpointFormat = "cargoslip-hold-checkpoint";

// A checkpoint's numbers: JSON keeps a double to the last bit (shortest round-trip form) but has
// no NaN or infinity (written as null).
double number_or_nan(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

nlohmann::json frame_json(const HoldFrame& f) {
  return {{"time", f.time}, {"angle", f.pose.angle}, {"rate", f.pose.rate},
          {"id", f.id},     {"x", flat_positions(f.x)}, {"mass", f.mass}};
}

HoldFrame frame_from_json(const nlohmann::json& j, const HoldExperiment& h, const std::string& where) {
  HoldFrame f;
  f.time = j.at("time").get<double>();
  f.pose = hold_pose(h, 0);  // the axis; angle and rate as saved
  f.pose.angle = j.at("angle").get<double>();
  f.pose.rate = j.at("rate").get<double>();
  f.id = j.at("id").get<std::vector<std::int64_t>>();
  const auto x = j.at("x").get<std::vector<double>>();
  f.mass = j.at("mass").get<std::vector<double>>();
  if (x.size() != 3 * f.id.size() || f.mass.size() != f.id.size())
    throw InputError("--resume " + where + ": a saved frame's arrays differ in length");
  f.x = positions_from_flat(x);
  return f;
}

nlohmann::json sample_json(const HoldSample& r) {
  return {r.time,        r.angle,          r.rate,         r.phase,          r.particles,
          r.kinetic_energy, r.slipped_mass, r.slipped_mass_half, r.slipped_mass_double, r.cog_hold.x(),
          r.cog_hold.y(), r.cog_hold.z(), r.spout_bottom, r.displaced_mass};
}

HoldSample sample_from_json(const nlohmann::json& a) {
  HoldSample r;
  r.time = a.at(0).get<double>();
  r.angle = a.at(1).get<double>();
  r.rate = a.at(2).get<double>();
  r.phase = a.at(3).get<std::string>();
  r.particles = a.at(4).get<std::size_t>();
  r.kinetic_energy = number_or_nan(a.at(5));
  r.slipped_mass = a.at(6).get<double>();
  r.slipped_mass_half = a.at(7).get<double>();
  r.slipped_mass_double = a.at(8).get<double>();
  r.cog_hold = Vec3(number_or_nan(a.at(9)), number_or_nan(a.at(10)), number_or_nan(a.at(11)));
  r.spout_bottom = a.at(12).get<double>();
  r.displaced_mass = a.at(13).get<double>();
  return r;
}

// Where the run starts: at the beginning, or (--resume) at a checkpoint with everything above the
// engine that it saved.
struct HoldStart {
  std::optional<CheckpointFile> ckpt;
  std::optional<PhaseProgress> at;
  std::size_t first = 0;
  double roll_start = std::numeric_limits<double>::infinity();  // the roll's start (infinity: not yet)
  double spout_bottom = 0;                                     // the loading region's bottom
  std::optional<HoldFrame> before, at_max_roll;
};

// A resumed run: the checkpoint's engine state and everything above the engine, read (and the
// inputs checked) before anything is written.
void read_hold_checkpoint(HoldStart& s, HoldOutcome& out, CheckpointSchedule& schedule,
                          const std::vector<ResumeInput>& inputs, const HoldExperiment& h, const fs::path& out_dir) {
  const Experiment& e = h.base;
  s.ckpt = read_checkpoint(out_dir, kHoldCheckpointFormat, "hold");
  const nlohmann::json& c = s.ckpt->seq;
  const std::string& where = s.ckpt->where;
  read_checkpoint_fields(where, [&] {
    read_sequence_state_head(c, where, inputs, s.at, out.phases);
    s.first = s.at->index;
    for (const auto& r : c.at("series")) out.series.push_back(sample_from_json(r));
    if (!c.at("roll_start_s").is_null()) s.roll_start = c.at("roll_start_s").get<double>();
    out.roll_start = c.at("roll_start").get<double>();
    out.roll_end = c.at("roll_end").get<double>();
    out.status = c.at("status").get<std::string>();
    s.spout_bottom = c.at("spout_bottom_m").get<double>();
    if (!c.at("before").is_null()) s.before = frame_from_json(c.at("before"), h, where);
    if (!c.at("at_max_roll").is_null()) s.at_max_roll = frame_from_json(c.at("at_max_roll"), h, where);
    read_sequence_state_tail(c, schedule);
  });
  if (s.at->index >= e.phases.size())
    throw InputError("--resume " + where + ": the checkpoint's phase is not in phases.sequence");
  if (s.ckpt->state.particles.size() + static_cast<std::size_t>(s.ckpt->state.lost) > e.charge_particles())
    throw InputError("--resume " + where + ": the checkpoint holds more particles than the experiment's charge");
}

// Loading: the shared box inserter, with its region following the pile (a trimming spout kept
// `clearance` above the pile under it, never above the hatch) and, for a stream, round.
void follow_the_pile(BoxInserter& feed, const HoldExperiment& h, double& spout_bottom) {
  const HoldLoading& L = h.loading;
  const double highest = h.geometry.hatch_z - L.region_height;
  feed.region_update = [&feed = feed, &L = h.loading, &spout_bottom = spout_bottom,
                        highest](const dem::Simulation& s) {
    const double top = pile_top(s.particles(), L, spout_bottom);
    spout_bottom = std::max(spout_bottom, std::min(top + L.clearance, highest));
    Box b = feed.region();
    b.lo.z() = spout_bottom;
    b.hi.z() = spout_bottom + L.region_height;
    return b;
  };
  if (L.source == "stream") {
    const double rr = L.stream_radius - h.base.particle.radius();
    feed.accept = [rr](const dem::Vec3& c) { return c.x() * c.x() + c.y() * c.y() <= rr * rr; };
  }
}

// A resumed run's engine, feed and slip monitor as the checkpoint left them.
void restore_from_checkpoint(dem::Simulation& sim, BoxInserter& feed, analysis::SlipMonitor& monitor,
                             const CheckpointFile& ckpt, const std::vector<HoldSample>& series) {
  sim.load_state(ckpt.state);
  restore_feed(feed, ckpt.seq, ckpt.where);
  // The slip monitor's samples are the time series' (one per at-rest check).
  std::vector<double> t, a;
  std::array<std::vector<double>, 3> m;
  for (const auto& r : series) {
    t.push_back(r.time);
    a.push_back(r.angle);
    m[0].push_back(r.slipped_mass_half);
    m[1].push_back(r.slipped_mass);
    m[2].push_back(r.slipped_mass_double);
  }
  monitor.restore(std::move(t), std::move(a), std::move(m));
}

// The progress line's time left is the whole run's: the phases weighted by their projected
// particle-steps (experiment/hold_cost.h; the arithmetic only, no bench).
void weigh_phases_by_cost(SequenceRunner& runner, const HoldExperiment& h) {
  ThroughputBench nominal;
  nominal.particle_steps_per_s = 1;
  nominal.pairs_per_particle = 7;
  std::vector<double> w;
  for (const auto& p : estimate_hold_cost(h, nominal).phases) w.push_back(p.at("particle_steps").get<double>());
  runner.set_phase_weights(std::move(w));
}

// One sample of the time series (at an at-rest check), the slip monitor fed with it.
HoldSample take_sample(const dem::Simulation& s, const HoldPose& pose, const std::string& phase,
                       analysis::SlipMonitor& monitor, const analysis::DisplacementMonitor& displaced,
                       double spout_bottom) {
  const auto& p = s.particles();
  const dem::Stats st = s.stats();
  HoldSample r;
  r.time = s.time();
  r.angle = pose.angle;
  r.rate = pose.rate;
  r.phase = phase;
  r.particles = p.size();
  r.kinetic_energy = st.kinetic_energy;
  r.slipped_mass = monitor.add(s.time(), p.x, p.v, p.mass, pose);
  r.slipped_mass_half = monitor.mass(0).back();
  r.slipped_mass_double = monitor.mass(2).back();
  r.cog_hold = analysis::centre_of_gravity_in_hold(p.x, p.mass, pose);
  r.spout_bottom = spout_bottom;
  if (displaced.active()) r.displaced_mass = displaced.displaced_mass(p.id, p.x, p.mass, pose);
  return r;
}

// A checkpoint's sequence state: everything above the engine that the rest of the run reads.
nlohmann::json hold_checkpoint(const PhaseProgress& pr, const std::vector<ResumeInput>& inputs,
                               const HoldOutcome& out, const BoxInserter& feed, double spout_bottom,
                               double roll_start, const std::optional<HoldFrame>& before,
                               const std::optional<HoldFrame>& at_max_roll, std::size_t snapshot_frames) {
  nlohmann::json c = sequence_state_head(pr, inputs, out.phases, feed);
  c["spout_bottom_m"] = spout_bottom;
  c["roll_start_s"] = std::isfinite(roll_start) ? nlohmann::json(roll_start) : nlohmann::json(nullptr);
  c["roll_start"] = out.roll_start;
  c["roll_end"] = out.roll_end;
  c["status"] = out.status;
  c["series"] = nlohmann::json::array();
  for (const auto& r : out.series) c["series"].push_back(sample_json(r));
  c["before"] = before ? frame_json(*before) : nlohmann::json(nullptr);
  c["at_max_roll"] = at_max_roll ? frame_json(*at_max_roll) : nlohmann::json(nullptr);
  c["snapshot_frames"] = snapshot_frames;
  return c;
}

// What the run hands to finish_hold_run: the frames, the particles, the loading's end, the time
// step and the checkpoints written.
HoldRunRecord run_record(HoldStart& s, const Scenario& sc, const HoldPose& pose_now, const BoxInserter& feed,
                         double spout_bottom, const CheckpointSchedule& schedule) {
  const dem::Simulation& sim = *sc.sim;
  HoldRunRecord rec;
  rec.before = std::move(s.before);
  rec.at_max_roll = std::move(s.at_max_roll);
  rec.after = grab(sim, pose_now);
  rec.final_particles = &sim.particles();
  rec.inserted = static_cast<std::int64_t>(feed.inserted());
  rec.lost = static_cast<std::int64_t>(sim.lost());
  rec.spout_bottom = spout_bottom;
  rec.time_step = sc.time_step;
  rec.checkpoints = schedule.summary();
  return rec;
}

}  // namespace

HoldOutcome run_hold(const HoldExperiment& e0, const RigOverrides& o, const HoldOptions& opt) {
  // The run's clocks (over all its sittings) and when it writes checkpoints.
  CheckpointSchedule schedule(kHoldCheckpointFormat, opt.checkpoint_every);
  HoldOutcome out;
  out.experiment = with_overrides(e0, o);
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  Progress progress(!opt.quiet);
  check_checkpoint_options(opt.out_dir, opt.checkpoint_every, opt.resume);
  const std::string as_run = to_toml(e, "");
  const std::vector<ResumeInput> inputs = experiment_resume_inputs(h.base, as_run);

  HoldStart start;
  start.spout_bottom = h.loading.clearance;
  if (opt.resume) read_hold_checkpoint(start, out, schedule, inputs, h, *opt.out_dir);
  const std::size_t first = start.first;
  std::optional<HoldFrame>& before = start.before;
  std::optional<HoldFrame>& at_max_roll = start.at_max_roll;

  std::optional<RunFolder> folder;
  open_run_folder(folder, opt.out_dir, opt.resume);

  // The walls' motion is a function of the absolute time and the roll's start: restored before
  // the engine state.
  auto roll_start = std::make_shared<double>(start.roll_start);
  Scenario sc = build_hold_scenario(h, e.threads, roll_start);
  dem::Simulation& sim = *sc.sim;
  auto pose_at = [&](double t) { return hold_pose(h, t - *roll_start); };

  BoxInserter feed(e.feed, e.particle, e.charge_particles(), sc.particle_material, e.seed);
  double spout_bottom = start.spout_bottom;
  follow_the_pile(feed, h, spout_bottom);
  analysis::SlipMonitor monitor(hold_slip_rule(h));
  if (start.ckpt) restore_from_checkpoint(sim, feed, monitor, *start.ckpt, out.series);

  if (folder) write_experiment_as_run(*folder, e, e0.base.source);
  std::unique_ptr<SnapshotSeries> series = open_snapshot_series(folder, opt.snapshots, start.ckpt ? &start.ckpt->seq : nullptr);

  std::string phase_name;
  analysis::DisplacementMonitor displaced;  // the rule-free curve, from the roll's start
  if (before) displaced = analysis::DisplacementMonitor(before->id, before->x, before->pose, h.slip.moved_distance);
  SequenceRunner runner(e, sc, &feed, progress);
  weigh_phases_by_cost(runner, h);
  SequenceHooks hooks;
  if (series) hooks.snapshot = [&](const dem::Simulation& s) { series->write(s.particles(), s.time()); };
  hooks.check = [&](const dem::Simulation& s) {
    const HoldPose pose = pose_at(s.time());
    out.series.push_back(take_sample(s, pose, phase_name, monitor, displaced, spout_bottom));
    if (!at_max_roll && s.time() - *roll_start >= h.roll.out_time - 1e-9) at_max_roll = grab(s, pose);
  };
  hooks.checkpoint = checkpoint_hook(schedule, folder, opt.out_dir, sim, [&](const PhaseProgress& pr) {
    return hold_checkpoint(pr, inputs, out, feed, spout_bottom, *roll_start, before, at_max_roll,
                           series ? series->frames() : 0);
  }, opt.after_checkpoint);

  for (std::size_t i = first; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    phase_name = ph.name;
    const bool resumed_phase = start.at && i == first;
    if (ph.name == h.roll.phase && !resumed_phase) {
      *roll_start = sim.time();  // the roll is offset to this phase's start
      out.roll_start = sim.time();
      before = grab(sim, pose_at(sim.time()));
      displaced = analysis::DisplacementMonitor(before->id, before->x, before->pose, h.slip.moved_distance);
    }
    PhaseRecord rec = runner.run_phase(i, hooks, resumed_phase ? &*start.at : nullptr);
    if (ph.until == "charge_in" && !feed.done()) out.status = "loading_incomplete";
    out.phases.push_back(rec);
    if (ph.name == h.roll.phase) out.roll_end = sim.time();
  }
  HoldRunRecord rec = run_record(start, sc, pose_at(sim.time()), feed, spout_bottom, schedule);
  if (opt.keep_final_state) out.final_state = sim.save_state();
  remove_checkpoint(folder, opt.out_dir);
  finish_hold_run(out, monitor, rec, opt, folder ? &*folder : nullptr, std::move(series), schedule.run_start());
  return out;
}

namespace {

// What the run's end measures beside the outcome's fields: the failure surface and the pile's
// height at the roll's start.
struct HoldEndMeasures {
  analysis::FailureSurface fsurf;
  double pile_height = 0;
};

// Slip onset, centre of gravity, failure surface; the particle-steps and the status.
HoldEndMeasures measure_hold_end(HoldOutcome& out, const analysis::SlipMonitor& monitor, const HoldRunRecord& rec) {
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  const HoldFrame& after = rec.after;
  const HoldFrame& at_max = rec.at_max_roll ? *rec.at_max_roll : after;
  HoldEndMeasures m;
  out.onset = monitor.onset(out.roll_start);
  out.particles = after.x.size();
  const HoldFrame& b = rec.before ? *rec.before : after;
  out.cog_before = analysis::centre_of_gravity_in_hold(b.x, b.mass, b.pose);
  out.cog_max_roll = analysis::centre_of_gravity_in_hold(at_max.x, at_max.mass, at_max.pose);
  out.cog_after = analysis::centre_of_gravity_in_hold(after.x, after.mass, after.pose);
  m.fsurf = analysis::failure_surface(b.id, b.x, b.pose, after.id, after.x, after.pose, b.mass,
                                      h.slip.moved_distance, 4 * e.particle.diameter);
  out.moved_mass = m.fsurf.moved_mass;
  out.cargo_mass = m.fsurf.total_mass;
  for (const auto& r : out.phases) out.particle_steps += r.particle_steps;
  for (std::size_t i = 0; i < b.x.size(); ++i)
    m.pile_height = std::max(m.pile_height, analysis::to_hold_frame(b.pose, b.x[i]).z());

  if (!rec.before) out.status = "no_roll";
  else if (!out.onset.found) out.status = out.status == "ok" ? "no_slip_detected" : out.status;
  return m;
}

nlohmann::json charge_json(const HoldOutcome& out, const HoldRunRecord& rec, double pile_height) {
  const Experiment& e = out.experiment.base;
  const HoldLoading& L = out.experiment.loading;
  return {{"mass_kg", L.charge_mass},
          {"particles", e.charge_particles()},
          {"inserted", rec.inserted},
          {"in_hold_at_end", out.particles},
          {"lost", rec.lost},
          {"mass_rate_kg_s", L.mass_rate},
          {"mass_rate_t_h", L.mass_rate * 3.6},
          {"source", L.source},
          {"spout_bottom_final_m", rec.spout_bottom},
          {"pile_height_m", pile_height}};
}

nlohmann::json roll_json(const HoldOutcome& out) {
  const HoldExperiment& h = out.experiment;
  return {{"phase", h.roll.phase},
          {"profile", h.roll.profile},
          {"amplitude_deg", dem::rad2deg(h.roll.amplitude)},
          {"out_time_s", h.roll.out_time},
          {"back_time_s", h.roll.back_time},
          {"start_time_s", out.roll_start},
          {"axis", "parallel to y through x = " + std::to_string(h.geometry.roll_axis_x) +
                       " m, z = " + std::to_string(h.geometry.roll_axis_z) +
                       " m; positive = anticlockwise looking forward (starboard up)"}};
}

// The pre-registered slip onset, placed against the roll.
nlohmann::json slip_onset_json(const HoldOutcome& out) {
  const RollProfile& roll = out.experiment.roll;
  const double t_roll_end = out.roll_start + roll.out_time + roll.back_time;
  nlohmann::json onset = out.onset.to_json();
  if (out.onset.found) {
    onset["seconds_after_roll_start"] = out.onset.time - out.roll_start;
    onset["inside_roll"] = out.onset.time > out.roll_start && out.onset.time < t_roll_end;
    onset["during_roll_out"] = out.onset.time - out.roll_start < roll.out_time;
  }
  return onset;
}

// The fallback detector beside the pre-registered one (decision of 2026-12-22, after the first
// ladder run: results/hold/README.md); never replaces slip_onset.
nlohmann::json onset_above_baseline_json(const analysis::SlipMonitor& monitor, double roll_start, double t_out_end) {
  const analysis::SlipOnset fb = monitor.onset_above_baseline(roll_start, t_out_end);
  nlohmann::json f = fb.to_json();
  if (fb.found) f["seconds_after_roll_start"] = fb.time - roll_start;
  f["rule"] = "decided 2026-12-22 after the first ladder run (whose pre-registered onset was none): the spin-up "
              "ends at the first minimum, within the roll out, of the slipped mass's running mean over the rule's "
              "duration; onset = first later time at which the slipped mass exceeds that minimum + the rule's mass "
              "and stays above it for the rule's duration. Reported beside slip_onset, never instead of it.";
  return f;
}

// The slip onsets (pre-registered, its sensitivity, the fallback) and the rule: the summary's slip_* keys.
void write_slip_sections(nlohmann::json& j, const HoldOutcome& out, const analysis::SlipMonitor& monitor) {
  const HoldExperiment& h = out.experiment;
  j["slip_onset"] = slip_onset_json(out);
  nlohmann::json rj = monitor.rule().to_json();
  rj["mass_fraction_of_cargo"] = h.slip.mass_fraction;
  rj["sampled_every_s"] = h.base.at_rest.check_interval;
  j["slip_rule"] = rj;
  const double t_out_end = out.roll_start + h.roll.out_time;
  j["slip_onset_sensitivity"] = monitor.sensitivity(out.roll_start, t_out_end);
  j["slip_onset_above_baseline"] = onset_above_baseline_json(monitor, out.roll_start, t_out_end);
}

nlohmann::json failure_surface_json(const analysis::FailureSurface& fsurf, const HoldExperiment& h) {
  nlohmann::json boundary = nlohmann::json::array();
  for (std::size_t k = 0; k < fsurf.bin_x.size(); ++k) boundary.push_back({fsurf.bin_x[k], fsurf.boundary_z[k]});
  std::size_t nmoved = 0;
  for (const auto& p : fsurf.particles) nmoved += p.moved;
  return {
      {"rule", "moved = hold-frame displacement in the section (x, z) between the roll's start and the run's end > " +
                   csv_number(h.slip.moved_distance) + " m"},
      {"moved_particles", nmoved},
      {"moved_mass_kg", fsurf.moved_mass},
      {"moved_fraction", fsurf.total_mass > 0 ? fsurf.moved_mass / fsurf.total_mass : 0.0},
      {"boundary_x_z_m", boundary},
      {"boundary_rule", "lowest initial z of a moved particle in bins of " + csv_number(4 * h.base.particle.diameter) +
                            " m across x (hold frame)"}};
}

nlohmann::json centre_of_gravity_json(const HoldOutcome& out) {
  const Vec3 shift = out.cog_after - out.cog_before;
  return {{"frame", "hold (x athwartships, starboard +; z up from the tank top)"},
          {"before_m", vec_json(out.cog_before)},
          {"at_max_roll_m", vec_json(out.cog_max_roll)},
          {"after_m", vec_json(out.cog_after)},
          {"shift_m", vec_json(shift)},
          {"shift_magnitude_m", shift.norm()},
          {"shift_in_section_m", std::hypot(shift.x(), shift.z())},
          {"shift_at_max_roll_m", (out.cog_max_roll - out.cog_before).norm()},
          {"towards", shift.x() < 0 ? "port (the side that goes down in an anticlockwise roll)" : "starboard"}};
}

nlohmann::json paper_json() {
  return {{"slip_onset_roll_deg", 16.0},
          {"cog_shift_m", 1.3},
          {"pile_angle_of_repose_deg", "33 to 35"},
          {"case", "3,183,099 spheres of 50 mm (1000 t), whole Handy size hold, 16,000 t/h, settle 5 s, "
                   "20 deg in 5 s and back in 5 s, mu_s 0.7, mu_r 0.6 (section 4.2, 5.3)"}};
}

// The pile after loading (the roll's start, frame b): repose angles and the kinetic energy left.
nlohmann::json pile_after_loading_json(const HoldOutcome& out, const HoldFrame& b, bool rolled) {
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  std::vector<analysis::Vec3> xh(b.x.size());
  for (std::size_t i = 0; i < b.x.size(); ++i) xh[i] = analysis::to_hold_frame(b.pose, b.x[i]);
  const analysis::PileBox box{-0.5 * h.geometry.breadth, 0.5 * h.geometry.breadth, -0.5 * h.geometry.length,
                              0.5 * h.geometry.length, 0.0, h.geometry.hatch_z + 2.0};
  const double strip = std::max(1.0, 5 * e.particle.diameter);
  nlohmann::json pile = rolled ? analysis::measure_pile_angles(xh, std::vector<double>(xh.size(), e.particle.radius()),
                                                               box, strip)
                                     .to_json()
                               : nlohmann::json{{"repose_deg", nullptr}, {"reason", "no roll phase"}};
  pile["strip_half_width_m"] = strip;
  double ke = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : out.series)
    if (r.time >= out.roll_start - 1e-12) {
      ke = r.kinetic_energy;
      break;
    }
  pile["kinetic_energy_at_roll_start_J"] = std::isfinite(ke) ? nlohmann::json(ke) : nlohmann::json(nullptr);
  for (const auto& p : out.phases)
    if (p.name != h.roll.phase && p.until == "at_rest") pile["settle_end_reason"] = p.end_reason;
  return pile;
}

// Rule-free: the mass displaced more than one moved_distance relative to the hold since the
// roll's start, against the roll angle (timeseries.csv, displaced_mass_kg).
nlohmann::json rule_free_json(const HoldOutcome& out) {
  const HoldExperiment& h = out.experiment;
  std::vector<double> t, a, dm;
  for (const auto& r : out.series) {
    t.push_back(r.time);
    a.push_back(r.angle);
    dm.push_back(r.displaced_mass);
  }
  nlohmann::json at = nlohmann::json::object();
  for (double f : {0.01, 0.05, 0.10, 0.25}) {
    const double ang = analysis::angle_at_displaced_fraction(t, a, dm, out.cargo_mass, f, out.roll_start);
    std::ostringstream k;
    k << f;
    at[k.str()] = std::isfinite(ang) ? nlohmann::json(dem::rad2deg(ang)) : nlohmann::json(nullptr);
  }
  double at_max_fraction = 0;
  for (const auto& r : out.series)
    if (r.time <= out.roll_start + h.roll.out_time + 1e-9) at_max_fraction = r.displaced_mass;
  return {{"displaced_distance_m", h.slip.moved_distance},
          {"roll_angle_deg_at_displaced_fraction", at},
          {"displaced_fraction_at_max_roll", out.cargo_mass > 0 ? at_max_fraction / out.cargo_mass : 0.0},
          {"displaced_fraction_at_end",
           out.cargo_mass > 0 && !out.series.empty() ? out.series.back().displaced_mass / out.cargo_mass : 0.0},
          {"curves", "timeseries.csv: displaced_mass_kg and cog_x_m, cog_y_m, cog_z_m (hold frame) against roll_angle_deg"}};
}

// summary.json (the files written are added by write_hold_files).
void write_hold_summary(HoldOutcome& out, const analysis::SlipMonitor& monitor, const HoldRunRecord& rec,
                        const HoldOptions& opt, const HoldEndMeasures& m) {
  const HoldExperiment& h = out.experiment;
  const Experiment& e = h.base;
  const HoldFrame& b = rec.before ? *rec.before : rec.after;
  nlohmann::json& j = out.summary;
  j["cargoslip_version"] = version();
  j["experiment"] = {{"name", e.name}, {"kind", e.kind}, {"file", e.source.string()}};
  if (!rec.engine.is_null()) j["engine"] = rec.engine;
  j["case"] = h.describe_case();
  j["status"] = out.status;
  j["parameters"] = run_parameters_json(e);
  j["material"] = opt.material.is_null() ? nlohmann::json("experiment file") : opt.material;
  j["time_step"] = {{"dt_s", e.numerics.dt},
                    {"rayleigh_time_s", rec.time_step.rayleigh},
                    {"hertz_time_s", rec.time_step.hertz},
                    {"fraction_of_rayleigh", rec.time_step.fraction_rayleigh()}};
  j["seed"] = e.seed;
  j["threads"] = e.threads;
  j["charge"] = charge_json(out, rec, m.pile_height);
  j["roll"] = roll_json(out);
  j["phases"] = nlohmann::json::array();
  for (const auto& r : out.phases) j["phases"].push_back(r.to_json());
  write_slip_sections(j, out, monitor);
  j["failure_surface"] = failure_surface_json(m.fsurf, h);
  j["centre_of_gravity"] = centre_of_gravity_json(out);
  j["paper"] = paper_json();
  j["theory"] = opt.theory.is_null() ? nlohmann::json("not computed") : opt.theory;
  j["pile_after_loading"] = pile_after_loading_json(out, b, rec.before.has_value());
  j["rule_free"] = rule_free_json(out);
  j["wall_seconds"] = out.wall_seconds;
  j["particle_steps"] = out.particle_steps;
  j["particle_steps_per_s"] = out.wall_seconds > 0 ? out.particle_steps / out.wall_seconds : 0.0;
  // Both engines report the key; a run without checkpoints (LIGGGHTS, or none asked for) wrote none.
  j["checkpoints"] = rec.checkpoints.is_null()
                         ? nlohmann::json{{"written", 0}, {"every_s", nullptr}, {"resumes", 0}}
                         : rec.checkpoints;
}

std::string timeseries_csv(const std::vector<HoldSample>& series) {
  std::ostringstream os;
  os << "time_s,phase,roll_angle_deg,roll_rate_deg_s,particles,kinetic_energy_J,slipped_mass_kg,"
        "slipped_mass_speed_x0.5_kg,slipped_mass_speed_x2_kg,cog_x_m,cog_y_m,cog_z_m,spout_bottom_m,displaced_mass_kg\n";
  for (const auto& r : series)
    os << csv_number(r.time) << "," << r.phase << "," << csv_number(dem::rad2deg(r.angle)) << ","
       << csv_number(dem::rad2deg(r.rate)) << "," << r.particles << "," << csv_number(r.kinetic_energy) << ","
       << csv_number(r.slipped_mass) << "," << csv_number(r.slipped_mass_half) << ","
       << csv_number(r.slipped_mass_double) << "," << csv_number(r.cog_hold.x()) << "," << csv_number(r.cog_hold.y())
       << "," << csv_number(r.cog_hold.z()) << "," << csv_number(r.spout_bottom) << "," << csv_number(r.displaced_mass)
       << "\n";
  return os.str();
}

std::string section_csv(const analysis::FailureSurface& fsurf) {
  std::ostringstream os;
  os << "id,x_before_m,y_before_m,z_before_m,x_after_m,y_after_m,z_after_m,moved\n";
  for (const auto& p : fsurf.particles)
    os << p.id << "," << csv_number(p.before.x()) << "," << csv_number(p.before.y()) << "," << csv_number(p.before.z())
       << "," << csv_number(p.after.x()) << "," << csv_number(p.after.y()) << "," << csv_number(p.after.z()) << ","
       << (p.moved ? 1 : 0) << "\n";
  return os.str();
}

std::string hold_section_csv(const geometry::HoldDimensions& g) {
  std::ostringstream os;
  os << "x,z\n";
  for (const auto& q : geometry::hold_section(g)) os << q[0] << "," << q[1] << "\n";
  return os.str();
}

// The run folder's files (timeseries.csv, section.csv, hold_section.csv, final.h5, the closed
// snapshot series, summary.json, the plots), then the folder committed.
void write_hold_files(RunFolder& folder, HoldOutcome& out, const HoldRunRecord& rec,
                      const analysis::FailureSurface& fsurf, std::unique_ptr<SnapshotSeries> series, bool plots) {
  const fs::path d = folder.dir();
  nlohmann::json& j = out.summary;
  write_file_atomic(d / "timeseries.csv", timeseries_csv(out.series));
  write_file_atomic(d / "section.csv", section_csv(fsurf));
  write_file_atomic(d / "hold_section.csv", hold_section_csv(out.experiment.geometry));
  write_frame_file(d / "final.h5", *rec.final_particles, rec.after.time);
  j["files"] = {{"experiment", "experiment.toml"}, {"summary", "summary.json"}, {"timeseries", "timeseries.csv"},
                {"section", "section.csv"},       {"hold_section", "hold_section.csv"}, {"final", "final.h5"}};
  out.run_folder = close_run_folder(folder, j, rec.extra_files, std::move(series), plots, "plot_hold.py",
                                    {"roll_slip.png", "section.png"});
}

}  // namespace

void finish_hold_run(HoldOutcome& out, const analysis::SlipMonitor& monitor, const HoldRunRecord& rec,
                     const HoldOptions& opt, RunFolder* folder, std::unique_ptr<SnapshotSeries> series,
                     std::chrono::steady_clock::time_point t_wall0) {
  const HoldEndMeasures m = measure_hold_end(out, monitor, rec);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
  write_hold_summary(out, monitor, rec, opt, m);
  if (folder) write_hold_files(*folder, out, rec, m.fsurf, std::move(series), opt.plots);
}

}  // namespace cs::experiment
