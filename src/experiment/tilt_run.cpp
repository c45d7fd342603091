// cargoslip experiment: the tilting-box run (see tilt_run.h).
#include "experiment/tilt_run.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/pile_shape.h"
#include "analysis/tilt_slide.h"
#include "common/error.h"
#include "common/files.h"
#include "common/hash.h"
#include "common/progress.h"
#include "common/version.h"
#include "experiment/checkpoint.h"
#include "experiment/insertion.h"
#include "experiment/run_files.h"
#include "experiment/tilt_report.h"
#include "geometry/tilt_box_walls.h"

namespace cs::experiment {
namespace fs = std::filesystem;
using analysis::HoldPose;
using analysis::Vec3;

TiltExperiment with_overrides(const TiltExperiment& e, const RigOverrides& o) {
  TiltExperiment x = e;
  x.base = with_overrides(e.base, o);
  return x;
}

HoldPose tilt_pose(const TiltExperiment& x, double tau) {
  HoldPose p;
  p.angle = x.tilt.angle(tau);
  p.rate = x.tilt.angular_rate(tau);
  p.axis_point = Vec3::Zero();  // the hinge: the box's lower edge along y through x = z = 0
  p.axis = -Vec3::UnitY();      // positive raises the end x = length
  return p;
}

Scenario build_tilt_scenario(const TiltExperiment& x, int threads, std::shared_ptr<double> tilt_start) {
  Scenario sc = engine_scenario(x.base, threads, {false, false, false});
  dem::WallGroup g = geometry::build_tilt_box_walls(x.box, sc.wall_material);
  // One rigid body turning about the hinge; gravity stays fixed in the world. The motion is a
  // function of absolute time, offset to the tilt's start (set when the tilt phase begins).
  g.motion.axis_point = dem::Vec3::Zero();
  g.motion.axis = -dem::Vec3::UnitY();
  const TiltProfile prof = x.tilt;
  g.motion.angle = [tilt_start, prof](double t) { return prof.angle(t - *tilt_start); };
  g.motion.angular_rate = [tilt_start, prof](double t) { return prof.angular_rate(t - *tilt_start); };
  sc.wall_groups["box"] = sc.sim->add_wall_group(g);
  return sc;
}

TiltSample tilt_sample(const dem::Particles& p, double time, double kinetic_energy, const TiltExperiment& x,
                       const HoldPose& pose, const std::string& phase, analysis::SlipMonitor& sampler,
                       const analysis::DisplacementMonitor& displaced) {
  TiltSample r;
  r.time = time;
  r.angle = pose.angle;
  r.rate = pose.rate;
  r.phase = phase;
  r.particles = p.size();
  r.in_box = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (geometry::inside_box(x.box, analysis::to_hold_frame(pose, p.x[i]), x.base.particle.diameter)) ++r.in_box;
  r.kinetic_energy = kinetic_energy;
  r.moving_mass = sampler.add(time, p.x, p.v, p.mass, pose);
  r.moving_mass_half = sampler.mass(0).back();
  r.moving_mass_double = sampler.mass(2).back();
  if (displaced.active()) r.displaced_mass = displaced.displaced_mass(p.id, p.x, p.mass, pose);
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.kinetic_energy_box += 0.5 * p.mass[i] * analysis::velocity_relative_to_hold(pose, p.x[i], p.v[i]).squaredNorm();
    r.max_spin = std::max(r.max_spin, p.omega[i].norm());
  }
  return r;
}

TiltProfileSample tilt_profile(const dem::Particles& p, double time, const TiltExperiment& x, const HoldPose& pose) {
  std::vector<Vec3> xb(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) xb[i] = analysis::to_hold_frame(pose, p.x[i]);
  const analysis::Region region{0, x.box.length, 0, x.box.width, 0, x.box.height + x.box.length};
  return {time, pose.angle, analysis::box_surface_profile(xb, p.radius, region)};
}

bool tilt_profile_due(const TiltExperiment& x, std::size_t taken, double angle) {
  const double next = static_cast<double>(taken) * x.slide.profile_every;
  return next <= x.tilt.max_tilt + 1e-12 && angle >= next - 1e-12;
}

namespace {

constexpr const char* kTiltCheckpointFormat = "cargoslip-tilt-checkpoint";

// The level of the bed under the pour: the volume of the grains below the pour's region and slower
// than fill.bed_speed (not falling), spread over the box's floor at fill.bed_packing. It counts a
// grain at the top of a bounce as the bed it is part of (the highest slow grain would be that one).
double bed_level(const dem::Particles& p, const TiltExperiment& x, double region_bottom) {
  const double v2 = x.fill.bed_speed * x.fill.bed_speed;
  double volume = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i].z() < region_bottom && p.v[i].squaredNorm() < v2)
      volume += 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i];
  return volume / (x.fill.bed_packing * x.box.length * x.box.width);
}

// The pour's region follows the bed: its bottom kept fill.clearance above the bed's level, never
// above fill.max_region_bottom (the box is level while it fills).
void follow_the_bed(BoxInserter& feed, const TiltExperiment& x, double& region_bottom) {
  feed.region_update = [&feed = feed, &x = x, &region_bottom = region_bottom](const dem::Simulation& s) {
    const double level = bed_level(s.particles(), x, region_bottom);
    region_bottom = std::max(region_bottom, std::min(level + x.fill.clearance, x.fill.max_region_bottom));
    Box b = feed.region();
    b.lo.z() = region_bottom;
    b.hi.z() = region_bottom + x.fill.region_height;
    return b;
  };
}

// Strike off (Appendix 2, 2.1: the box filled and struck level): every grain whose centre lies
// above the rim is removed. The box is level (before the tilt), so the rim is at z = box.height.
std::size_t strike_off(dem::Simulation& sim, const TiltExperiment& x) {
  const auto& p = sim.particles();
  std::vector<char> flag(p.size(), 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i].z() > x.box.height) flag[i] = 1, ++n;
  if (n) sim.remove_particles(flag);
  return n;
}

TiltFrame grab(const dem::Simulation& s) {
  return {s.time(), s.stats().kinetic_energy, s.particles().id, s.particles().x, s.particles().mass};
}

}  // namespace

// ---------------------------------------------------------------- checkpoints
namespace {

nlohmann::json sample_json(const TiltSample& r) {
  return {r.time,       r.angle,           r.rate,        r.phase,          r.particles,         r.in_box,
          r.kinetic_energy, r.moving_mass_half, r.moving_mass, r.moving_mass_double, r.displaced_mass,
          r.kinetic_energy_box, r.max_spin};
}

TiltSample sample_from_json(const nlohmann::json& a) {
  TiltSample r;
  r.time = a.at(0).get<double>();
  r.angle = a.at(1).get<double>();
  r.rate = a.at(2).get<double>();
  r.phase = a.at(3).get<std::string>();
  r.particles = a.at(4).get<std::size_t>();
  r.in_box = a.at(5).get<std::size_t>();
  r.kinetic_energy = a.at(6).get<double>();
  r.moving_mass_half = a.at(7).get<double>();
  r.moving_mass = a.at(8).get<double>();
  r.moving_mass_double = a.at(9).get<double>();
  r.displaced_mass = a.at(10).get<double>();
  r.kinetic_energy_box = a.at(11).get<double>();
  r.max_spin = a.at(12).get<double>();
  return r;
}

nlohmann::json profile_json(const TiltProfileSample& s) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : s.bins) bins.push_back({b.x, b.z, b.z_top, b.columns});
  return {{"time", s.time}, {"angle", s.angle}, {"bins", bins}};
}

TiltProfileSample profile_from_json(const nlohmann::json& j) {
  TiltProfileSample s;
  s.time = j.at("time").get<double>();
  s.angle = j.at("angle").get<double>();
  for (const auto& b : j.at("bins"))
    s.bins.push_back({b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>(), b.at(3).get<int>()});
  return s;
}

nlohmann::json frame_json(const TiltFrame& f) {
  return {{"time", f.time}, {"kinetic_energy", f.kinetic_energy}, {"id", f.id}, {"x", flat_positions(f.x)},
          {"mass", f.mass}};
}

TiltFrame frame_from_json(const nlohmann::json& j, const std::string& where) {
  TiltFrame f;
  f.time = j.at("time").get<double>();
  f.kinetic_energy = j.at("kinetic_energy").get<double>();
  f.id = j.at("id").get<std::vector<std::int64_t>>();
  const auto x = j.at("x").get<std::vector<double>>();
  f.mass = j.at("mass").get<std::vector<double>>();
  if (x.size() != 3 * f.id.size() || f.mass.size() != f.id.size())
    throw InputError("--resume " + where + ": the saved frame's arrays differ in length");
  f.x = positions_from_flat(x);
  return f;
}

// Where the run starts: at the beginning, or (--resume) at a checkpoint with what it saved above
// the engine.
struct TiltStart {
  std::optional<CheckpointFile> ckpt;
  std::optional<PhaseProgress> at;
  std::size_t first = 0;
  double tilt_start = std::numeric_limits<double>::infinity();
  double region_bottom = 0;
  std::optional<TiltFrame> before;
};

// The moments the run keeps above the engine, saved in a checkpoint.
struct TiltState {
  TiltOutcome& out;
  double& region_bottom;
  std::shared_ptr<double> tilt_start;
  std::optional<TiltFrame>& before;
};

nlohmann::json tilt_checkpoint(const PhaseProgress& pr, const std::vector<ResumeInput>& inputs, const TiltState& st,
                               const BoxInserter& feed, std::size_t snapshot_frames) {
  const TiltOutcome& out = st.out;
  nlohmann::json c = sequence_state_head(pr, inputs, out.phases, feed);
  c["region_bottom_m"] = st.region_bottom;
  c["tilt_start_s"] = std::isfinite(*st.tilt_start) ? nlohmann::json(*st.tilt_start) : nlohmann::json(nullptr);
  c["status"] = out.status;
  c["struck_off"] = out.struck_off;
  c["series"] = nlohmann::json::array();
  for (const auto& r : out.series) c["series"].push_back(sample_json(r));
  c["profiles"] = nlohmann::json::array();
  for (const auto& p : out.profiles) c["profiles"].push_back(profile_json(p));
  c["before"] = st.before ? frame_json(*st.before) : nlohmann::json(nullptr);
  c["snapshot_frames"] = snapshot_frames;
  return c;
}

// A resumed run: the checkpoint's engine state and everything above the engine, read (and the
// inputs checked) before anything is written.
void read_tilt_checkpoint(TiltStart& s, TiltOutcome& out, CheckpointSchedule& schedule,
                          const std::vector<ResumeInput>& inputs, const TiltExperiment& x, const fs::path& out_dir) {
  s.ckpt = read_checkpoint(out_dir, kTiltCheckpointFormat, "tilt");
  const nlohmann::json& c = s.ckpt->seq;
  const std::string& where = s.ckpt->where;
  read_checkpoint_fields(where, [&] {
    read_sequence_state_head(c, where, inputs, s.at, out.phases);
    s.first = s.at->index;
    for (const auto& r : c.at("series")) out.series.push_back(sample_from_json(r));
    for (const auto& p : c.at("profiles")) out.profiles.push_back(profile_from_json(p));
    if (!c.at("tilt_start_s").is_null()) s.tilt_start = c.at("tilt_start_s").get<double>();
    out.status = c.at("status").get<std::string>();
    out.struck_off = c.at("struck_off").get<std::size_t>();
    s.region_bottom = c.at("region_bottom_m").get<double>();
    if (!c.at("before").is_null()) s.before = frame_from_json(c.at("before"), where);
    read_sequence_state_tail(c, schedule);
  });
  if (s.at->index >= x.base.phases.size())
    throw InputError("--resume " + where + ": the checkpoint's phase is not in phases.sequence");
}

}  // namespace

// ---------------------------------------------------------------- the run
namespace {

// A resumed run's engine and feed as the checkpoint left them.
void restore_from_checkpoint(dem::Simulation& sim, BoxInserter& feed, const CheckpointFile& ckpt) {
  sim.load_state(ckpt.state);
  restore_feed(feed, ckpt.seq, ckpt.where);
}

// The progress line's time left is the whole run's: each phase weighed by its particle-steps at
// most (the fill at half the charge on average).
void weigh_phases(SequenceRunner& runner, const TiltExperiment& x) {
  std::vector<double> w;
  const double n = static_cast<double>(x.base.charge_particles());
  for (const auto& p : x.base.phases) w.push_back((p.until == "charge_in" ? 0.5 : 1.0) * n * p.max_time);
  runner.set_phase_weights(std::move(w));
}

// The actions at a phase's start (a fresh phase, not a resumed one): the strike-off, and at the
// tilt's start the reference frame, its profile and the displacement monitor.
void start_phase_actions(const PhaseSpec& ph, dem::Simulation& sim, const TiltExperiment& x, TiltState& st,
                         analysis::DisplacementMonitor& displaced) {
  if (ph.name == x.fill.strike_phase) {
    st.out.struck_off = strike_off(sim, x);
    if (st.out.struck_off == 0 && st.out.status == "ok") st.out.status = "box_not_full";
  }
  if (ph.name == x.tilt.phase) {
    *st.tilt_start = sim.time();
    st.before = grab(sim);
    displaced = analysis::DisplacementMonitor(st.before->id, st.before->x, tilt_pose(x, 0), x.slide.moved_distance);
    st.out.profiles.push_back(tilt_profile(sim.particles(), sim.time(), x, tilt_pose(x, 0)));
  }
}

// At each check: a sample, and a profile at every slide.profile_every of tilt.
void on_check(const dem::Simulation& s, const TiltExperiment& x, TiltState& st, const std::string& phase,
              analysis::SlipMonitor& sampler, const analysis::DisplacementMonitor& displaced) {
  const HoldPose pose = tilt_pose(x, s.time() - *st.tilt_start);
  st.out.series.push_back(
      tilt_sample(s.particles(), s.time(), s.stats().kinetic_energy, x, pose, phase, sampler, displaced));
  if (!std::isfinite(*st.tilt_start)) return;
  if (tilt_profile_due(x, st.out.profiles.size(), pose.angle))
    st.out.profiles.push_back(tilt_profile(s.particles(), s.time(), x, pose));
}

}  // namespace

TiltOutcome run_tilt(const TiltExperiment& e0, const RigOverrides& o, const TiltOptions& opt) {
  CheckpointSchedule schedule(kTiltCheckpointFormat, opt.checkpoint_every);
  TiltOutcome out;
  out.experiment = with_overrides(e0, o);
  const TiltExperiment& x = out.experiment;
  const Experiment& e = x.base;
  Progress progress(!opt.quiet);
  check_checkpoint_options(opt.out_dir, opt.checkpoint_every, opt.resume);
  const std::vector<ResumeInput> inputs = experiment_resume_inputs(x.base, to_toml(e, ""));

  TiltStart start;
  start.region_bottom = x.fill.clearance;
  if (opt.resume) read_tilt_checkpoint(start, out, schedule, inputs, x, *opt.out_dir);
  std::optional<RunFolder> folder;
  open_run_folder(folder, opt.out_dir, opt.resume);

  // The walls' motion reads the tilt's start: restored before the engine state.
  auto tilt_start = std::make_shared<double>(start.tilt_start);
  Scenario sc = build_tilt_scenario(x, e.threads, tilt_start);
  dem::Simulation& sim = *sc.sim;
  BoxInserter feed(e.feed, e.particle, e.charge_particles(), sc.particle_material, e.seed);
  double region_bottom = start.region_bottom;
  follow_the_bed(feed, x, region_bottom);
  if (start.ckpt) restore_from_checkpoint(sim, feed, *start.ckpt);
  TiltState st{out, region_bottom, tilt_start, start.before};
  analysis::SlipMonitor sampler(analysis::SlipRule{x.slide.speed, 0, x.slide.duration});
  analysis::DisplacementMonitor displaced;
  if (st.before) displaced = analysis::DisplacementMonitor(st.before->id, st.before->x, tilt_pose(x, 0), x.slide.moved_distance);

  if (folder) write_experiment_as_run(*folder, e, e0.base.source);
  std::unique_ptr<SnapshotSeries> series = open_snapshot_series(folder, opt.snapshots, start.ckpt ? &start.ckpt->seq : nullptr);
  std::string phase_name;
  SequenceRunner runner(e, sc, &feed, progress);
  weigh_phases(runner, x);
  SequenceHooks hooks;
  if (series) hooks.snapshot = [&](const dem::Simulation& s) { series->write(s.particles(), s.time()); };
  hooks.check = [&](const dem::Simulation& s) { on_check(s, x, st, phase_name, sampler, displaced); };
  hooks.checkpoint = checkpoint_hook(schedule, folder, opt.out_dir, sim, [&](const PhaseProgress& pr) {
    return tilt_checkpoint(pr, inputs, st, feed, series ? series->frames() : 0);
  }, opt.after_checkpoint);

  for (std::size_t i = start.first; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    phase_name = ph.name;
    const bool resumed_phase = start.at && i == start.first;
    if (!resumed_phase) start_phase_actions(ph, sim, x, st, displaced);
    PhaseRecord rec = runner.run_phase(i, hooks, resumed_phase ? &*start.at : nullptr);
    if (ph.until == "charge_in" && !feed.done()) out.status = "fill_incomplete";
    out.phases.push_back(rec);
  }
  if (opt.keep_final_state) out.final_state = sim.save_state();
  remove_checkpoint(folder, opt.out_dir);
  TiltRunRecord rec{st.before, &sim.particles(), sim.time(), static_cast<std::int64_t>(feed.inserted()),
                    static_cast<std::int64_t>(sim.lost()), sc.time_step, schedule.summary(), *tilt_start};
  finish_tilt_run(out, rec, opt, folder ? &*folder : nullptr, std::move(series), schedule.run_start());
  return out;
}

}  // namespace cs::experiment
