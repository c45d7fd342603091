// cargoslip bench: engine throughput on a settled bed of 50 mm ore spheres (issue 2's benchmark).
// Prints particle-steps/s as its last line. Not a test: speed lives here, never in assertions.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <ctime>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "common/error.h"
#include "common/files.h"
#include "dem/simulation.h"

namespace {

struct BenchOptions {
  long particles = 3183;
  int threads = 2;
  long steps = 2000;
  double settle_time = 1.0;
  unsigned seed = 1;
  bool json = false;
  std::string write_data;  // LIGGGHTS data file of the settled bed, for the side-by-side benchmark
};

// The settled bed as a LIGGGHTS read_data file (atom_style granular: id type diameter density x y z).
void write_liggghts_data(const std::string& path, const cs::dem::Simulation& sim, double W, double D, double H) {
  const auto& p = sim.particles();
  std::string out = "cargoslip bench bed\n\n" + std::to_string(p.size()) + " atoms\n2 atom types\n\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\nAtoms\n\n", -0.05, W + 0.05,
                -0.05, D + 0.05, -0.05, H);
  out += buf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu 1 %.17g 4800 %.17g %.17g %.17g\n", i + 1, 2 * p.radius[i], p.x[i].x(),
                  p.x[i].y(), p.x[i].z());
    out += buf;
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p.v[i].x(), p.v[i].y(),
                  p.v[i].z(), p.omega[i].x(), p.omega[i].y(), p.omega[i].z());
    out += buf;
  }
  cs::write_file_atomic(path, out);
}

void run_bench(const BenchOptions& o) {
  using namespace cs::dem;
  cs::require(o.particles > 0, "--particles", o.particles, "must be positive");
  cs::require(o.steps > 0, "--steps", o.steps, "must be positive");
  cs::require(o.threads >= 0, "--threads", o.threads, "must be >= 0");
  // The bed of the issue: 50 mm spheres, 4800 kg/m^3, Y 1e7, nu 0.3, e 0.3, mu_s 0.7, mu_r 0.6,
  // wall friction 0.3, rolling friction 0.6 at walls too; box 0.5 m deep (y), N/3183 m wide (x).
  MaterialTable mats;
  Material ore;
  ore.name = "ore";
  ore.friction = 0.7;
  ore.rolling_friction = 0.6;
  mats.add(ore);
  Material wall = ore;
  wall.name = "wall";
  mats.add(wall);
  mats.set_pair(0, 1, 0.3, 0.3, 0.6);
  const double r = 0.025, W = o.particles / 3183.0, D = 0.5;
  // Loose lattice, 1.05 d spacing, jittered: the bed height follows from N.
  const double a = 2 * r * 1.05;
  const int nx = std::max(1, static_cast<int>(std::floor((W - 2 * r) / a)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor((D - 2 * r) / a)) + 1);
  const int nz = static_cast<int>((o.particles + nx * ny - 1) / (nx * ny));
  Settings s;
  s.threads = o.threads;
  s.domain_lo = Vec3(-0.05, -0.05, -0.05);
  s.domain_hi = Vec3(W + 0.05, D + 0.05, a * nz + 0.2);
  s.dt = 5e-5;  // settling only; the timed part uses the paper's 1e-5
  WallGroup box;
  box.name = "box";
  box.material = 1;
  box.planes = {{Vec3::Zero(), Vec3::UnitX()}, {Vec3(W, 0, 0), -Vec3::UnitX()}, {Vec3::Zero(), Vec3::UnitY()},
                {Vec3(0, D, 0), -Vec3::UnitY()}, {Vec3::Zero(), Vec3::UnitZ()}};
  // The settling engine lives only until its state is taken, so that the resident memory
  // measured after the timed steps is that of one engine.
  EngineState st;
  double settle_wall = 0;
  {
  Simulation settle(s, mats);
  settle.add_wall_group(box);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> jit(-0.05 * r, 0.05 * r);
  long placed = 0;
  for (int k = 0; k < nz && placed < o.particles; ++k)
    for (int j = 0; j < ny && placed < o.particles; ++j)
      for (int i = 0; i < nx && placed < o.particles; ++i, ++placed)
        settle.add_particle(Vec3(r + i * a + jit(rng), r + j * a + jit(rng), r + k * a + jit(rng)), Vec3::Zero(),
                            Vec3::Zero(), r, 0);
  const auto t0 = std::chrono::steady_clock::now();
  settle.step(static_cast<long>(o.settle_time / s.dt));
  settle_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st = settle.save_state();
  }
  // Timed part at dt = 1e-5 from the settled state.
  s.dt = 1e-5;
  Simulation sim(s, mats);
  sim.add_wall_group(box);
  st.x_at_build.clear();  // a fresh list for the new engine
  st.skin_at_build.clear();
  st.contacts.clear();
  sim.load_state(st);
  st = EngineState{};
  if (!o.write_data.empty()) write_liggghts_data(o.write_data, sim, W, D, s.domain_hi.z());
  sim.step(1);
  auto cpu_now = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  const double c1 = cpu_now();
  const auto t1 = std::chrono::steady_clock::now();
  sim.step(o.steps);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  // CPU seconds of all threads: on a busy machine, N * steps / (cpu / threads) estimates what
  // the run would give with its cores to itself.
  const double cpu = cpu_now() - c1;
  const int nthreads = o.threads > 0 ? o.threads : 1;
  const double cpu_rate = static_cast<double>(sim.particles().size()) * o.steps / (cpu / nthreads);
  const double rate = static_cast<double>(sim.particles().size()) * o.steps / secs;
  const Stats stt = sim.stats();
  // Resident memory now (one engine, after the timed steps) against the engine's own accounting
  // (what `cargoslip hold --dry-run` multiplies out for the full hold).
  double resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    long size_pages = 0, resident_pages = 0;
    if (std::fscanf(f, "%ld %ld", &size_pages, &resident_pages) == 2)
      resident = static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE));
    std::fclose(f);
  }
  const double accounted = static_cast<double>(sim.particles().size()) * Simulation::bytes_per_particle(nthreads) +
                           static_cast<double>(sim.pair_count()) * Simulation::bytes_per_pair();
  if (o.json) {
    nlohmann::json j = {{"particles", sim.particles().size()}, {"threads", o.threads}, {"steps", o.steps},
                        {"dt", 1e-5}, {"wall_seconds", secs}, {"settle_seconds", settle_wall},
                        {"pairs", sim.pair_count()}, {"contacts", sim.contact_count()},
                        {"neighbour_builds", sim.neighbour_builds()}, {"kinetic_energy", stt.kinetic_energy},
                        {"cpu_seconds", cpu}, {"particle_steps_per_cpu_second_per_thread", cpu_rate / nthreads},
                        {"particle_steps_per_second", rate}, {"resident_bytes", resident},
                        {"accounted_bytes", accounted}};
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("bed: %zu spheres, box %.3f x %.3f m, %zu contacts, %zu neighbour pairs, KE %.3g J\n",
              sim.particles().size(), W, D, sim.contact_count(), sim.pair_count(), stt.kinetic_energy);
  std::printf("settle: %.2f s simulated in %.2f s wall; timed: %ld steps at dt = 1e-5 on %d threads in %.3f s\n",
              o.settle_time, settle_wall, o.steps, o.threads, secs);
  std::printf("cpu: %.3f s over %d threads: %.4g particle-steps per cpu-second per thread\n", cpu, nthreads,
              cpu_rate / nthreads);
  std::printf("memory: %.4g B resident (whole process), %.4g B accounted by the engine (particles + pairs)\n",
              resident, accounted);
  std::printf("particle-steps/s: %.4g\n", rate);
}

}  // namespace

CS_REGISTER_COMMAND(90, [](CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* sub = app.add_subcommand("bench", "Engine throughput on a settled bed (prints particle-steps/s)");
  sub->add_option("--particles", o->particles, "number of 50 mm spheres")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads")->capture_default_str();
  sub->add_option("--steps", o->steps, "timed steps at dt = 1e-5")->capture_default_str();
  sub->add_option("--settle-time", o->settle_time, "simulated settling time [s] before timing")->capture_default_str();
  sub->add_option("--seed", o->seed, "jitter seed")->capture_default_str();
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->add_option("--write-liggghts-data", o->write_data, "also write the settled bed as a LIGGGHTS data file");
  sub->callback([o] { run_bench(*o); });
});
