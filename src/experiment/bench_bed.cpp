// cargoslip experiment: the benchmark bed of `cargoslip bench` (see bench_bed.h).
#include "experiment/bench_bed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "common/error.h"
#include "dem/simulation.h"
#include "experiment/bench_common.h"

namespace cs::experiment {
using dem::Vec3;

namespace {

// The bed of the issue: 50 mm spheres, 4800 kg/m^3, Y 1e7, nu 0.3, e 0.3, mu_s 0.7, mu_r 0.6,
// wall friction 0.3, rolling friction 0.6 at walls too; box 0.5 m deep (y), N/3183 m wide (x).
struct Bed {
  dem::MaterialTable mats;
  dem::Settings settings;  // at the settling step; the timed part uses BenchBedResult::kTimedDt
  dem::WallGroup box;
  double r = 0.025, width = 0, depth = 0.5;
  double spacing = 0;      // of the loose lattice the bed starts from (1.05 d)
  int nx = 0, ny = 0, nz = 0;
};

Bed make_bed(const BenchBedOptions& o) {
  Bed b;
  b.mats = ore_and_walls();
  b.width = o.particles / 3183.0;
  const double r = b.r, W = b.width, D = b.depth;
  // Loose lattice, 1.05 d spacing, jittered: the bed height follows from N.
  const double a = b.spacing = 2 * r * 1.05;
  b.nx = std::max(1, static_cast<int>(std::floor((W - 2 * r) / a)) + 1);
  b.ny = std::max(1, static_cast<int>(std::floor((D - 2 * r) / a)) + 1);
  b.nz = static_cast<int>((o.particles + b.nx * b.ny - 1) / (b.nx * b.ny));
  b.settings.threads = o.threads;
  b.settings.domain_lo = Vec3(-0.05, -0.05, -0.05);
  b.settings.domain_hi = Vec3(W + 0.05, D + 0.05, a * b.nz + 0.2);
  b.settings.dt = 5e-5;  // settling only; the timed part uses the paper's 1e-5
  b.box.name = "box";
  b.box.material = 1;
  b.box.planes = {{Vec3::Zero(), Vec3::UnitX()}, {Vec3(W, 0, 0), -Vec3::UnitX()}, {Vec3::Zero(), Vec3::UnitY()},
                  {Vec3(0, D, 0), -Vec3::UnitY()}, {Vec3::Zero(), Vec3::UnitZ()}};
  return b;
}

// The jittered lattice settled for o.settle_time; its state, and the wall seconds it took. The
// settling engine lives only until its state is taken, so that the resident memory measured after
// the timed steps is that of one engine.
dem::EngineState settle_bed(const BenchBedOptions& o, const Bed& b, double& settle_wall) {
  dem::Simulation settle(b.settings, b.mats);
  settle.add_wall_group(b.box);
  std::mt19937_64 rng(o.seed);
  const double r = b.r, a = b.spacing;
  std::uniform_real_distribution<double> jit(-0.05 * r, 0.05 * r);
  long placed = 0;
  for (int k = 0; k < b.nz && placed < o.particles; ++k)
    for (int j = 0; j < b.ny && placed < o.particles; ++j)
      for (int i = 0; i < b.nx && placed < o.particles; ++i, ++placed)
        settle.add_particle(Vec3(r + i * a + jit(rng), r + j * a + jit(rng), r + k * a + jit(rng)), Vec3::Zero(),
                            Vec3::Zero(), r, 0);
  const auto t0 = std::chrono::steady_clock::now();
  settle.step(static_cast<long>(o.settle_time / b.settings.dt));
  settle_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return settle.save_state();
}

}  // namespace

BenchBedResult run_bench_bed(const BenchBedOptions& o) {
  require(o.particles > 0, "--particles", o.particles, "must be positive");
  require(o.steps > 0, "--steps", o.steps, "must be positive");
  require(o.threads >= 0, "--threads", o.threads, "must be >= 0");
  const Bed b = make_bed(o);
  BenchBedResult out;
  out.options = o;
  out.width = b.width;
  out.depth = b.depth;
  dem::EngineState st = settle_bed(o, b, out.settle_seconds);
  // Timed part at dt = 1e-5 from the settled state.
  dem::Settings s = b.settings;
  s.dt = BenchBedResult::kTimedDt;
  dem::Simulation sim(s, b.mats);
  sim.add_wall_group(b.box);
  st.x_at_build.clear();  // a fresh list for the new engine
  st.skin_at_build.clear();
  st.contacts.clear();
  sim.load_state(st);
  st = dem::EngineState{};
  if (!o.write_data.empty())
    write_liggghts_data(o.write_data, sim, Vec3(-0.05, -0.05, -0.05), Vec3(b.width + 0.05, b.depth + 0.05, s.domain_hi.z()),
                        "cargoslip bench bed");
  sim.step(1);
  const double build_s0 = sim.neighbour_build_seconds();
  const double c1 = cpu_seconds_now();
  const auto t1 = std::chrono::steady_clock::now();
  sim.step(o.steps);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  // CPU seconds of all threads: on a busy machine, N * steps / (cpu / threads) estimates what
  // the run would give with its cores to itself.
  out.cpu_seconds = cpu_seconds_now() - c1;
  const int nthreads = out.cpu_threads = o.threads > 0 ? o.threads : 1;
  const double n = static_cast<double>(sim.particles().size());
  const double cpu_rate = n * o.steps / (out.cpu_seconds / nthreads);
  out.particle_steps_per_cpu_second_per_thread = cpu_rate / nthreads;
  out.particle_steps_per_second = n * o.steps / out.wall_seconds;
  out.particles = sim.particles().size();
  out.pairs = sim.pair_count();
  out.contacts = sim.contact_count();
  out.neighbour_builds = sim.neighbour_builds();
  out.kinetic_energy = sim.stats().kinetic_energy;
  out.list_build_seconds = sim.neighbour_build_seconds() - build_s0;
  out.state_digest = state_digest(sim);
  // Resident memory now (one engine, after the timed steps) against the engine's own accounting
  // (what `cargoslip hold --dry-run` multiplies out for the full hold).
  out.resident_bytes = resident_bytes_now();
  out.accounted_bytes = n * dem::Simulation::bytes_per_particle(nthreads) +
                        static_cast<double>(sim.pair_count()) * dem::Simulation::bytes_per_pair();
  return out;
}

nlohmann::json BenchBedResult::to_json() const {
  return {{"particles", particles},
          {"threads", options.threads},
          {"steps", options.steps},
          {"dt", kTimedDt},
          {"wall_seconds", wall_seconds},
          {"settle_seconds", settle_seconds},
          {"pairs", pairs},
          {"contacts", contacts},
          {"neighbour_builds", neighbour_builds},
          {"kinetic_energy", kinetic_energy},
          {"cpu_seconds", cpu_seconds},
          {"particle_steps_per_cpu_second_per_thread", particle_steps_per_cpu_second_per_thread},
          {"particle_steps_per_second", particle_steps_per_second},
          {"resident_bytes", resident_bytes},
          {"accounted_bytes", accounted_bytes},
          {"list_build_seconds", list_build_seconds},
          {"state_digest", state_digest}};
}

}  // namespace cs::experiment
