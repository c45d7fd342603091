// cargoslip experiment: scenario building and the phase sequence (see sequence.h).
#include "experiment/sequence.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <stdexcept>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "geometry/rig_walls.h"

namespace cs::experiment {

nlohmann::json PhasePoint::to_json() const {
  return {{"time_s", time},
          {"particles", particles},
          {"kinetic_energy_J", kinetic_energy},
          {"mean_speed_m_s", mean_speed},
          {"max_speed_m_s", max_speed}};
}

nlohmann::json PhaseRecord::to_json() const {
  nlohmann::json j{{"name", name},         {"until", until},
                   {"end_reason", end_reason}, {"start", start.to_json()},
                   {"end", end.to_json()}, {"steps", steps},
                   {"particle_steps", particle_steps}, {"wall_seconds", wall_seconds},
                   {"neighbour_builds", neighbour_builds}, {"neighbour_build_seconds", neighbour_build_seconds}, {"pairs_end", pairs_end}};
  if (charge_in_time >= 0) j["charge_in_time_s"] = charge_in_time;
  return j;
}

PhasePoint point_from_json(const nlohmann::json& j) {
  return {j.at("time_s").get<double>(), j.at("particles").get<std::size_t>(), j.at("kinetic_energy_J").get<double>(),
          j.at("mean_speed_m_s").get<double>(), j.at("max_speed_m_s").get<double>()};
}

PhaseRecord PhaseRecord::from_json(const nlohmann::json& j) {
  PhaseRecord r;
  r.name = j.at("name").get<std::string>();
  r.until = j.at("until").get<std::string>();
  r.end_reason = j.at("end_reason").get<std::string>();
  r.start = point_from_json(j.at("start"));
  r.end = point_from_json(j.at("end"));
  r.steps = j.at("steps").get<std::int64_t>();
  r.particle_steps = j.at("particle_steps").get<double>();
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.neighbour_builds = j.at("neighbour_builds").get<std::int64_t>();
  r.neighbour_build_seconds = j.at("neighbour_build_seconds").get<double>();
  r.pairs_end = j.at("pairs_end").get<std::size_t>();
  r.charge_in_time = j.value("charge_in_time_s", -1.0);
  return r;
}

nlohmann::json PhaseProgress::to_json() const {
  return {{"index", index},
          {"record", rec.to_json()},
          {"start_step", start_step},
          {"start_builds", start_builds},
          {"build_seconds", build_seconds},
          {"particle_steps", particle_steps},
          {"wall_seconds", wall_seconds},
          {"done_step", done_step},
          {"last_snapshot_step", last_snapshot_step}};
}

PhaseProgress PhaseProgress::from_json(const nlohmann::json& j) {
  PhaseProgress p;
  p.index = j.at("index").get<std::size_t>();
  p.rec = PhaseRecord::from_json(j.at("record"));
  p.start_step = j.at("start_step").get<std::int64_t>();
  p.start_builds = j.at("start_builds").get<std::int64_t>();
  p.build_seconds = j.at("build_seconds").get<double>();
  p.particle_steps = j.at("particle_steps").get<double>();
  p.wall_seconds = j.at("wall_seconds").get<double>();
  p.done_step = j.at("done_step").get<std::int64_t>();
  p.last_snapshot_step = j.at("last_snapshot_step").get<std::int64_t>();
  return p;
}

namespace {
std::atomic<bool> g_stop{false};
}
void request_stop() { g_stop.store(true); }
bool stop_requested() { return g_stop.load(); }
void clear_stop_request() { g_stop.store(false); }
void stop_on_signals() {
  std::signal(SIGINT, [](int) { request_stop(); });
  std::signal(SIGTERM, [](int) { request_stop(); });
}

std::int64_t steps_in(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

nlohmann::json run_parameters_json(const Experiment& e) {
  return {{"mu_s", e.particle_material.friction},
          {"mu_r", e.particle_material.rolling_friction},
          {"restitution", e.particle_material.restitution},
          {"wall_restitution", e.wall_material.restitution},
          {"wall_friction", e.wall_material.friction},
          {"wall_rolling_friction",
           e.wall_rolling_from_particle ? e.particle_material.rolling_friction : e.wall_material.rolling_friction},
          {"youngs_modulus_Pa", e.particle_material.youngs_modulus},
          {"poisson_ratio", e.particle_material.poisson_ratio},
          {"density_kg_m3", e.particle.density},
          {"diameter_m", e.particle.diameter},
          {"dt_s", e.numerics.dt}};
}

dem::TimeStepReport checked_time_step(const Experiment& e, const dem::Settings& s) {
  dem::TimeStepReport r;
  r.dt = s.dt;
  r.rayleigh = dem::rayleigh_time(e.particle.radius(), e.particle.density, e.particle_material.youngs_modulus,
                                  e.particle_material.poisson_ratio);
  r.impact_speed = 7.0;
  r.hertz = dem::hertz_contact_time(e.particle.radius(), e.particle.density, e.particle_material.youngs_modulus,
                                    e.particle_material.poisson_ratio, r.impact_speed);
  if (!s.allow_unsafe_dt)
    require(r.fraction_rayleigh() <= s.max_dt_fraction, "numerics.dt", s.dt,
            "exceeds " + std::to_string(s.max_dt_fraction) + " of the Rayleigh time " + std::to_string(r.rayleigh) +
                " s (set numerics.allow_unsafe_dt = true to force it)");
  return r;
}

Scenario engine_scenario(const Experiment& e, int threads, std::array<bool, 3> periodic) {
  dem::Settings s;
  s.dt = e.numerics.dt;
  s.gravity = e.numerics.gravity;
  s.domain_lo = e.domain.lo;
  s.domain_hi = e.domain.hi;
  s.skin = e.numerics.skin;
  s.threads = threads;
  s.allow_unsafe_dt = e.numerics.allow_unsafe_dt;
  s.periodic = periodic;
  dem::MaterialTable mats;
  mats.set_rolling_torque_in_tangent_plane(e.rolling_torque_in_tangent_plane);
  mats.set_wall_spin_subtracted(e.wall_spin_subtracted);
  Scenario sc;
  sc.particle_material = mats.add(e.particle_material);
  sc.wall_material = mats.add(e.wall_material);
  const double wall_mu_r =
      e.wall_rolling_from_particle ? e.particle_material.rolling_friction : e.wall_material.rolling_friction;
  mats.set_pair(sc.particle_material, sc.wall_material, e.wall_material.restitution, e.wall_material.friction,
                wall_mu_r);
  sc.sim = std::make_unique<dem::Simulation>(s, mats);
  sc.time_step = checked_time_step(e, s);
  return sc;
}

Scenario build_scenario(const Experiment& e, int threads) {
  Scenario sc = engine_scenario(e, threads, {false, false, false});
  auto walls = geometry::build_rig_walls(e.rig, sc.wall_material);
  sc.wall_groups["walls"] = sc.sim->add_wall_group(walls.walls);
  sc.wall_groups["gate"] = sc.sim->add_wall_group(walls.gate);
  return sc;
}

SequenceRunner::SequenceRunner(const Experiment& e, Scenario& sc, BoxInserter* feed, Progress& progress)
    : e_(e), sc_(sc), feed_(feed), progress_(progress) {}

PhasePoint SequenceRunner::point() const {
  const dem::Stats st = sc_.sim->stats();
  return {sc_.sim->time(), st.particles, st.kinetic_energy, st.mean_speed, st.max_speed};
}

namespace {

// A phase's record so far and where its counters started (its first step, the neighbour builds
// and their seconds), for the record's differences at its end.
struct PhaseStart {
  PhaseRecord rec;
  std::int64_t s0 = 0, b0 = 0;
  double bs0 = 0;
};

// A fresh phase: its walls removed, its start point, the start event.
PhaseStart start_phase(const PhaseSpec& ph, Scenario& sc, const SequenceRunner& runner, Progress& progress) {
  dem::Simulation& sim = *sc.sim;
  PhaseStart st;
  PhaseRecord& rec = st.rec;
  rec.name = ph.name;
  rec.until = ph.until;
  for (const auto& w : ph.remove_walls) sim.set_wall_active(sc.wall_groups.at(w), false);
  rec.start = runner.point();
  std::ostringstream os;
  os << "[" << ph.name << "] start: t = " << rec.start.time << " s, particles = " << rec.start.particles
     << ", KE = " << rec.start.kinetic_energy << " J";
  progress.event(os.str());
  st.s0 = sim.step_count();
  st.b0 = sim.neighbour_builds();
  st.bs0 = sim.neighbour_build_seconds();
  return st;
}

// A phase resumed from the checkpoint hook's point: its record and counters as saved.
PhaseStart resume_phase(const PhaseSpec& ph, std::size_t index, const PhaseProgress& resume,
                        const dem::Simulation& sim, std::int64_t& last_snapshot_step, Progress& progress) {
  if (resume.index != index) throw std::logic_error("resume: checkpoint of another phase");
  PhaseStart st;
  st.rec = resume.rec;
  st.s0 = resume.start_step;
  st.b0 = resume.start_builds;
  st.bs0 = sim.neighbour_build_seconds() - resume.build_seconds;
  last_snapshot_step = resume.last_snapshot_step;
  std::ostringstream os;
  os << "[" << ph.name << "] resumed: t = " << sim.time() << " s, particles = " << sim.particles().size();
  progress.event(os.str());
  return st;
}

// The steps of a phase's limits and between its events.
struct PhaseSteps {
  std::int64_t max, min, check, snap, batch, extra;
};

PhaseSteps phase_steps(const Experiment& e, const PhaseSpec& ph) {
  const double dt = e.numerics.dt;
  return {steps_in(ph.max_time, dt),
          std::llround(ph.min_time / dt),
          steps_in(e.at_rest.check_interval, dt),
          steps_in(e.snapshot_interval, dt),
          steps_in(e.feed.batch_period, dt),
          std::llround(ph.extra_time / dt)};
}

// The phase's share done after k of its max steps; while feeding, by the fill: the cost of a step
// grows with the particles in, so the work done by fill fraction f is about f^2 of the whole fill's.
double phase_fraction(std::int64_t k, std::int64_t max_steps, const BoxInserter* feeding) {
  double fraction = static_cast<double>(k) / max_steps;
  if (feeding && feeding->total()) {
    const double f = double(feeding->inserted()) / feeding->total();
    fraction = f * f;
  }
  return std::min(1.0, fraction);
}

// The whole run's share done with phase `index` at `fraction` (with the phases' weights; -1
// without them).
double run_fraction(const std::vector<double>& weights, std::size_t phases, std::size_t index, double fraction) {
  double run_fraction = -1;
  if (weights.size() == phases) {
    double total = 0, before = 0;
    for (std::size_t j = 0; j < weights.size(); ++j) {
      total += weights[j];
      if (j < index) before += weights[j];
    }
    if (total > 0) run_fraction = std::min(1.0, (before + weights[index] * fraction) / total);
  }
  return run_fraction;
}

// The next step with an event (a check, a snapshot, a batch, the end of the charge's extra time)
// or the phase's last; done_step < 0 while the charge is not in.
std::int64_t next_event_step(std::int64_t s, std::int64_t s0, const PhaseSteps& n, bool feeding, bool batches_left,
                             std::int64_t done_step) {
  const std::int64_t k = s - s0;
  std::int64_t next = s0 + n.max;
  next = std::min(next, s0 + (k / n.check + 1) * n.check);
  next = std::min(next, (s / n.snap + 1) * n.snap);
  if (feeding && batches_left) next = std::min(next, s0 + (k / n.batch + 1) * n.batch);
  if (feeding && done_step >= 0) next = std::min(next, std::max(s + 1, done_step + n.extra));
  return next;
}

// The record's end: its end point, the counters' differences, the pairs listed, the particle-steps
// and wall seconds; then the end event.
void end_phase(PhaseRecord& rec, const PhaseSpec& ph, const PhaseStart& st, const PhasePoint& end,
               const dem::Simulation& sim, double psteps, std::chrono::steady_clock::time_point t_wall0,
               Progress& progress) {
  rec.end = end;
  rec.steps = sim.step_count() - st.s0;
  rec.neighbour_builds = sim.neighbour_builds() - st.b0;
  rec.neighbour_build_seconds = sim.neighbour_build_seconds() - st.bs0;
  rec.pairs_end = sim.pair_count();
  rec.particle_steps = psteps;
  rec.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
  std::ostringstream os;
  os << "[" << ph.name << "] end (" << rec.end_reason << "): t = " << rec.end.time << " s, particles = "
     << rec.end.particles << ", KE = " << rec.end.kinetic_energy << " J, " << rec.wall_seconds << " s wall";
  progress.event(os.str());
}

}  // namespace

PhaseRecord SequenceRunner::run_phase(std::size_t index, const SequenceHooks& hooks, const PhaseProgress* resume) {
  const PhaseSpec& ph = e_.phases.at(index);
  dem::Simulation& sim = *sc_.sim;
  // A resumed phase counts its wall time from the checkpoint's total.
  const auto t_wall0 = std::chrono::steady_clock::now() -
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(resume ? resume->wall_seconds : 0.0));
  PhaseStart st = resume ? resume_phase(ph, index, *resume, sim, last_snapshot_step_, progress_)
                         : start_phase(ph, sc_, *this, progress_);
  PhaseRecord& rec = st.rec;
  const std::int64_t s0 = st.s0;
  const PhaseSteps n = phase_steps(e_, ph);
  const bool feeding = ph.until == "charge_in";
  if (feeding && !feed_) throw std::logic_error("phase " + ph.name + ": no feed");
  std::int64_t done_step = -1;  // charge_in: the step at which the last batch went in
  if (resume) done_step = resume->done_step;
  else if (feeding && feed_->done()) done_step = s0;

  auto take_snapshot = [&](std::int64_t s) {
    if (hooks.snapshot && s % n.snap == 0 && s != last_snapshot_step_ && sim.particles().size() > 0) {
      hooks.snapshot(sim);
      last_snapshot_step_ = s;
    }
  };
  double psteps = resume ? resume->particle_steps : 0;
  // A resumed phase starts where the checkpoint hook was called: this step's events are done.
  bool events_done = resume != nullptr;
  for (;;) {
    const std::int64_t s = sim.step_count(), k = s - s0;
    if (!events_done) {
      if (feeding && !feed_->done() && k % n.batch == 0) {
        feed_->insert_batch(sim, k / n.batch);
        if (feed_->done()) {
          done_step = s;
          rec.charge_in_time = sim.time();
        }
      }
      take_snapshot(s);
      // End rules.
      if (feeding && done_step >= 0 && s >= done_step + n.extra) {
        rec.end_reason = "charge_in";
        break;
      }
      if (k % n.check == 0 && k > 0) {
        const dem::Stats stats = sim.stats();
        if (hooks.check) hooks.check(sim);
        const double fraction = phase_fraction(k, n.max, feeding ? feed_ : nullptr);
        progress_.update(ph.name, sim.time(), stats.particles, stats.kinetic_energy, fraction, false,
                         run_fraction(weights_, e_.phases.size(), index, fraction));
        if (ph.until == "at_rest" && k >= n.min && stats.mean_speed < e_.at_rest.mean_speed &&
            stats.max_speed < e_.at_rest.max_speed) {
          rec.end_reason = "at_rest";
          break;
        }
        if (k < n.max && hooks.checkpoint) {
          PhaseProgress pr;
          pr.index = index;
          pr.rec = rec;
          pr.start_step = s0;
          pr.start_builds = st.b0;
          pr.build_seconds = sim.neighbour_build_seconds() - st.bs0;
          pr.particle_steps = psteps;
          pr.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
          pr.done_step = done_step;
          pr.last_snapshot_step = last_snapshot_step_;
          hooks.checkpoint(pr);
        }
      }
      if (k >= n.max) {
        rec.end_reason = ph.until == "time" ? "time" : "max_time";
        break;
      }
    }
    events_done = false;
    // Step to the next event.
    const std::int64_t next = next_event_step(s, s0, n, feeding, feeding && !feed_->done(), done_step);
    if (g_stop.load()) throw std::runtime_error("interrupted at t = " + std::to_string(sim.time()) + " s");
    const std::int64_t steps = std::max<std::int64_t>(1, next - s);
    psteps += static_cast<double>(steps) * static_cast<double>(sim.particles().size());
    sim.step(steps);
  }
  end_phase(rec, ph, st, point(), sim, psteps, t_wall0, progress_);
  return rec;
}

}  // namespace cs::experiment
