// cargoslip experiment: projected cost of a hold experiment (see hold_cost.h).
#include "experiment/hold_cost.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "dem/simulation.h"
#include "experiment/insertion.h"
#include "experiment/sequence.h"

namespace cs::experiment {
using dem::Vec3;

nlohmann::json ThroughputBench::to_json() const {
  return {{"particle_steps_per_s", particle_steps_per_s},
          {"pairs_per_particle", pairs_per_particle},
          {"particles", particles},
          {"steps", steps},
          {"threads", threads},
          {"wall_seconds", wall_seconds},
          {"source", source}};
}

ThroughputBench measure_throughput(const HoldExperiment& h, int threads, std::size_t n, long steps) {
  const Experiment& e = h.base;
  dem::MaterialTable mats;
  dem::Material ore = e.particle_material;
  mats.add(ore);
  dem::Material wall = e.wall_material;
  mats.add(wall);
  mats.set_pair(0, 1, e.wall_material.restitution, e.wall_material.friction, e.particle_material.rolling_friction);
  const double r = e.particle.radius(), d = 2 * r;
  // A box 12 diameters square; spheres placed at random (packing fraction 0.25) fall and settle
  // into a random bed, like a poured pile (a lattice would give too few neighbour pairs).
  const double W = 12 * d;
  const double Hfill = static_cast<double>(n) * (dem::kPi / 6 * d * d * d) / (0.25 * W * W);
  dem::Settings s;
  s.threads = threads;
  s.domain_lo = Vec3(-d, -d, -d);
  s.domain_hi = Vec3(W + d, W + d, Hfill + 4 * d);
  s.skin = e.numerics.skin;
  s.gravity = e.numerics.gravity;
  const double tr = dem::rayleigh_time(r, e.particle.density, ore.youngs_modulus, ore.poisson_ratio);
  s.dt = 0.1 * tr;  // settling only
  dem::WallGroup box;
  box.name = "box";
  box.material = 1;
  box.planes = {{Vec3::Zero(), Vec3::UnitX()}, {Vec3(W, 0, 0), -Vec3::UnitX()}, {Vec3::Zero(), Vec3::UnitY()},
                {Vec3(0, W, 0), -Vec3::UnitY()}, {Vec3::Zero(), Vec3::UnitZ()}};
  dem::Simulation settle(s, mats);
  settle.add_wall_group(box);
  std::mt19937_64 rng(1);
  const auto pos = place_spheres(Box{Vec3::Zero(), Vec3(W, W, Hfill)}, r, n, {}, {}, 10000, rng);
  for (const Vec3& x : pos) settle.add_particle(x, Vec3::Zero(), Vec3::Zero(), r, 0);
  // Fall height Hfill: about sqrt(2 H / g) to land, then as long again to come to rest.
  settle.step(static_cast<std::int64_t>(std::ceil((2 * std::sqrt(2 * Hfill / 9.81) + 0.2) / s.dt)));
  s.dt = e.numerics.dt;
  s.allow_unsafe_dt = e.numerics.allow_unsafe_dt;
  dem::Simulation sim(s, mats);
  sim.add_wall_group(box);
  dem::EngineState st = settle.save_state();
  st.x_at_build.clear();
  st.skin_at_build.clear();
  st.contacts.clear();
  sim.load_state(st);
  sim.step(1);
  // Three timed repeats; the fastest is the least disturbed by other work on a shared machine.
  double secs = 0;
  const long per = std::max(1L, steps / 3);
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step(per);
    const double dt_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rep == 0 || dt_wall < secs) secs = dt_wall;
  }
  steps = per;
  ThroughputBench b;
  b.particles = sim.particles().size();
  b.steps = steps;
  b.threads = threads;
  b.wall_seconds = secs;
  b.particle_steps_per_s = secs > 0 ? static_cast<double>(b.particles) * steps / secs : 0;
  b.pairs_per_particle = b.particles ? static_cast<double>(sim.pair_count()) / b.particles : 0;
  b.source = "measured in-process now: " + std::to_string(b.particles) + " settled spheres of " +
             std::to_string(d * 1e3) + " mm, fastest of 3 x " + std::to_string(steps) + " steps at dt = " +
             std::to_string(e.numerics.dt) + " s on " + std::to_string(threads) +
             " threads (this machine, shared with other work)";
  return b;
}

HoldCost estimate_hold_cost(const HoldExperiment& h, const ThroughputBench& bench) {
  const Experiment& e = h.base;
  HoldCost c;
  c.bench = bench;
  c.particles = e.charge_particles();
  if (bench.pairs_per_particle > 0) {
    c.pairs_per_particle = bench.pairs_per_particle;
    c.pairs_source = "measured on the bench's settled bed at numerics.skin";
  } else {
    c.pairs_per_particle = 7;
    c.pairs_source = "assumed (~7 per particle within the skin)";
  }
  c.bytes_per_particle = static_cast<double>(dem::Simulation::bytes_per_particle());
  c.bytes_per_pair = static_cast<double>(dem::Simulation::bytes_per_pair());
  c.particle_bytes = c.particles * c.bytes_per_particle;
  c.pair_bytes = c.particles * c.pairs_per_particle * c.bytes_per_pair;
  c.memory_bytes = c.particle_bytes + c.pair_bytes;

  // Particle-steps: the loading phase counts the particles in batch by batch (as the sequence
  // inserts them); every other phase runs at the full count for its max_time (an upper bound for
  // at_rest phases).
  const double dt = e.numerics.dt;
  c.phases = nlohmann::json::array();
  BoxInserter feed(e.feed, e.particle, c.particles, 0, e.seed);
  const std::int64_t batch_steps = steps_in(e.feed.batch_period, dt);
  for (const auto& ph : e.phases) {
    const std::int64_t max_steps = steps_in(ph.max_time, dt);
    double ps = 0;
    std::int64_t steps = 0;
    std::string how;
    if (ph.until == "charge_in") {
      const std::int64_t nb = feed.batches_needed();
      for (std::int64_t k = 0; k < nb && steps < max_steps; ++k) {
        const std::int64_t n = std::min(batch_steps, max_steps - steps);
        ps += static_cast<double>(feed.target_after_batch(k)) * n;
        steps += n;
      }
      const std::int64_t extra = std::min<std::int64_t>(max_steps - steps, std::llround(ph.extra_time / dt));
      ps += static_cast<double>(c.particles) * extra;
      steps += extra;
      how = "particle count growing batch by batch (" + std::to_string(nb) + " batches)";
    } else {
      steps = max_steps;
      ps = static_cast<double>(c.particles) * steps;
      how = ph.until == "at_rest" ? "full count for max_time (upper bound)" : "full count for max_time";
    }
    c.particle_steps += ps;
    c.phases.push_back({{"name", ph.name}, {"steps", steps}, {"particle_steps", ps}, {"counted", how}});
  }
  c.hours_here = bench.particle_steps_per_s > 0 ? c.particle_steps / bench.particle_steps_per_s / 3600 : 0;
  return c;
}

nlohmann::json HoldCost::to_json() const {
  const double gib = 1024.0 * 1024.0 * 1024.0;
  return {{"particles", particles},
          {"memory_bytes", memory_bytes},
          {"memory_GiB", memory_bytes / gib},
          {"memory_under_4_GiB", memory_bytes < 4 * gib},
          {"memory_by_part",
           {{"particles_bytes", particle_bytes},
            {"bytes_per_particle", bytes_per_particle},
            {"pairs_bytes", pair_bytes},
            {"bytes_per_pair", bytes_per_pair},
            {"pairs_per_particle", pairs_per_particle},
            {"pairs_per_particle_source", pairs_source},
            {"memory_bytes_with_7_pairs_per_particle", particles * (bytes_per_particle + 7 * bytes_per_pair)}}},
          {"particle_steps", particle_steps},
          {"phases", phases},
          {"throughput", bench.to_json()},
          {"hours_here", hours_here}};
}

nlohmann::json liggghts_cluster_cost(const HoldExperiment& x, const HoldCost& c, double rate) {
  const double core_hours = c.particle_steps / rate / 3600;
  nlohmann::json wall = nlohmann::json::object(), eff = nlohmann::json::object();
  for (const auto& [n, e] : kClusterRanks) {
    wall[std::to_string(n)] = core_hours / (n * e);
    eff[std::to_string(n)] = e;
  }
  // Dumps: 11 columns of about 14 characters = ~160 bytes per particle and frame; samples every
  // at_rest.check_interval (all phases, or the roll phase only), snapshots every snapshot_interval.
  const auto& e = x.base;
  double total_time = 0, roll_time = 0;
  for (const auto& ph : e.phases) {
    total_time += ph.max_time;
    if (ph.name == x.roll.phase) roll_time = ph.max_time;
  }
  const double frame_bytes = 160.0 * static_cast<double>(c.particles);
  // LIGGGHTS 3.8 has only its own rolling law (deck.cpp's write_material_section refuses the others).
  const bool runs_on_liggghts = !e.rolling_torque_in_tangent_plane && !e.wall_spin_subtracted;
  return {{"core_hours", core_hours},
          {"rate_particle_steps_per_s_per_core", rate},
          {"rate_source", rate == kLiggghtsRatePerCore
                              ? "results/benchmarks.md: LIGGGHTS 3.8 on 1 rank of this machine, settled 3,183-sphere "
                                "bed, 4.75e6 particle-steps per CPU-second (4.84e6, 5.17e6 in earlier sittings)"
                              : "given by --liggghts-rate"},
          {"particle_steps", c.particle_steps},
          {"wall_hours_by_ranks", wall},
          {"parallel_efficiency_assumed", eff},
          {"efficiency_note",
           "assumed, not measured (a 2-core machine here): strong scaling of LIGGGHTS at >= 12,000 particles per "
           "rank; the loading phase concentrates particles under the stream, so a static decomposition is "
           "imbalanced then (worse than assumed while the pile is small)"},
          {"sample_dump_bytes_all_phases", frame_bytes * total_time / e.at_rest.check_interval},
          {"sample_dump_bytes_roll_only", frame_bytes * roll_time / e.at_rest.check_interval},
          {"snapshot_dump_bytes", frame_bytes * total_time / e.snapshot_interval},
          {"dump_note", "about 160 bytes per particle and frame (11 text columns); use --samples roll on a cluster"},
          {"runs_on_liggghts", runs_on_liggghts},
          {"runs_on_liggghts_note",
           !runs_on_liggghts
               ? "this file's rolling law (materials.rolling_torque_frame / rolling_at_walls) is not LIGGGHTS "
                 "3.8's, so LIGGGHTS cannot run it: the figures are what the same particle-steps would cost there"
               : "yes"}};
}

}  // namespace cs::experiment
