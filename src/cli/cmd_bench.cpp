// cargoslip bench: engine throughput on a settled bed of 50 mm ore spheres (issue 2's benchmark;
// the scenario: experiment/bench_bed.h). Prints particle-steps/s as its last line. Not a test:
// speed lives here, never in assertions.
#include <cstdio>

#include "cli/command.h"
#include "common/error.h"
#include "experiment/bench_bed.h"
#include "experiment/bench_pile.h"

namespace {

void print_bench(const cs::experiment::BenchBedResult& r) {
  const auto& o = r.options;
  std::printf("bed: %zu spheres, box %.3f x %.3f m, %zu contacts, %zu neighbour pairs, KE %.3g J\n", r.particles,
              r.width, r.depth, r.contacts, r.pairs, r.kinetic_energy);
  std::printf("settle: %.2f s simulated in %.2f s wall; timed: %ld steps at dt = 1e-5 on %d threads in %.3f s\n",
              o.settle_time, r.settle_seconds, o.steps, o.threads, r.wall_seconds);
  std::printf("cpu: %.3f s over %d threads: %.4g particle-steps per cpu-second per thread\n", r.cpu_seconds,
              r.cpu_threads, r.particle_steps_per_cpu_second_per_thread);
  std::printf("memory: %.4g B resident (whole process), %.4g B accounted by the engine (particles + pairs)\n",
              r.resident_bytes, r.accounted_bytes);
  std::printf("list builds: %.3f s of the timed steps; end state digest %s\n", r.list_build_seconds,
              r.state_digest.c_str());
  std::printf("particle-steps/s: %.4g\n", r.particle_steps_per_second);
}

void print_pile(const cs::experiment::BenchPileResult& r) {
  const auto& o = r.options;
  std::printf("pile: %ld spheres of %.0f mm, cone %.2f m radius x %.2f m (box %.2f m square), KE at rest %.3g J%s\n",
              o.particles, 1e3 * o.diameter, r.pile_radius, r.pile_height, 2 * r.box_half_width, r.kinetic_energy_start,
              r.from_cache ? " (cached)" : "");
  if (!r.cache_file.empty()) std::printf("cache: %s\n", r.cache_file.c_str());
  std::printf("stream: 16,000 t/h through 0.6 m radius, 2 m above the apex at 3 m/s, running 0.6 s before the timing: "
              "%zu spheres at the start (pile + stream), %zu more in while timed\n",
              r.particles_start, r.inserted);
  std::printf("timed: %ld steps at dt = %.3g s on %d threads in %.3f s (cpu %.3f s); %lld list builds; %zu pairs, "
              "%zu contacts at the end\n",
              o.steps, r.dt, o.threads, r.wall_seconds, r.cpu_seconds, static_cast<long long>(r.neighbour_builds),
              r.pairs, r.contacts);
  std::printf("memory: %.4g B resident (whole process), %.4g B accounted by the engine (particles + pairs)\n",
              r.resident_bytes, r.accounted_bytes);
  std::printf("list builds: %.3f s of the timed steps; end state digest %s\n", r.list_build_seconds,
              r.state_digest.c_str());
  std::printf("particle-steps/s: %.4g\n", r.particle_steps_per_second);
}

}  // namespace

CS_REGISTER_COMMAND(90, [](CLI::App& app) {
  struct Opts {
    cs::experiment::BenchBedOptions bed;
    cs::experiment::BenchPileOptions pile;
    std::string scenario = "bed";
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto& b = o->bed;
  auto* sub = app.add_subcommand(
      "bench", "Engine throughput on a settled bed, or on a pile under the hold's stream (prints particle-steps/s)");
  sub->add_option("--scenario", o->scenario,
                  "bed: a settled bed at dt = 1e-5; pile: a conical pile at rest with the hold's stream falling on "
                  "its apex (dt and skin scaled with --diameter as the hold ladder's)")
      ->capture_default_str();
  auto* n_opt = sub->add_option("--particles", b.particles, "number of spheres (bed: 3183; pile: 20000)");
  sub->add_option("--threads", b.threads, "OpenMP threads")->capture_default_str();
  auto* s_opt = sub->add_option("--steps", b.steps, "timed steps (bed: 2000 at dt = 1e-5; pile: 1000)");
  auto* t_opt = sub->add_option("--settle-time", b.settle_time, "simulated settling time [s] before timing (bed: 1; pile: 2)");
  sub->add_option("--seed", b.seed, "jitter seed")->capture_default_str();
  sub->add_option("--diameter", o->pile.diameter, "pile: sphere diameter [m]")->capture_default_str();
  sub->add_option("--cache", o->pile.cache_dir, "pile: folder of the cached settled piles (\"\": none)")
      ->capture_default_str();
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->add_option("--write-liggghts-data", b.write_data, "also write the settled bed as a LIGGGHTS data file");
  sub->callback([o, n_opt, s_opt, t_opt] {
    cs::require(o->scenario == "bed" || o->scenario == "pile", "--scenario", o->scenario, "known: bed, pile");
    if (o->scenario == "bed") {
      const cs::experiment::BenchBedResult r = cs::experiment::run_bench_bed(o->bed);
      if (o->json)
        std::printf("%s\n", r.to_json().dump().c_str());
      else
        print_bench(r);
      return;
    }
    auto& p = o->pile;
    const auto& b = o->bed;
    if (*n_opt) p.particles = b.particles;
    if (*s_opt) p.steps = b.steps;
    if (*t_opt) p.settle_time = b.settle_time;
    p.threads = b.threads;
    p.seed = b.seed;
    p.write_data = b.write_data;
    const cs::experiment::BenchPileResult r = cs::experiment::run_bench_pile(p);
    if (o->json)
      std::printf("%s\n", r.to_json().dump().c_str());
    else
      print_pile(r);
  });
});
