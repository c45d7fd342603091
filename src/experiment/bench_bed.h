// cargoslip experiment: the benchmark scenario of `cargoslip bench` (issue 2's benchmark): a bed of
// 50 mm ore spheres settled in a box 0.5 m deep and N/3183 m wide, then timed at the paper's
// dt = 1e-5 s. What it measures is speed (wall and CPU seconds, particle-steps/s) and memory
// (resident against the engine's own accounting); speed lives here, never in a test's assertion.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace cs::experiment {

struct BenchBedOptions {
  long particles = 3183;
  int threads = 2;
  long steps = 2000;        // timed steps at dt = 1e-5
  double settle_time = 1.0; // [s] simulated settling before the timed steps
  unsigned seed = 1;        // jitter of the loose lattice the bed starts from
  std::string write_data;   // if set: the settled bed as a LIGGGHTS data file (side-by-side benchmark)
};

struct BenchBedResult {
  BenchBedOptions options;
  double width = 0, depth = 0;  // the box [m]
  std::size_t particles = 0, pairs = 0, contacts = 0;
  std::int64_t neighbour_builds = 0;
  double kinetic_energy = 0;    // [J] after the timed steps
  double settle_seconds = 0;    // wall seconds of the settling
  double wall_seconds = 0;      // wall seconds of the timed steps
  double cpu_seconds = 0;       // CPU seconds of all threads over the timed steps
  int cpu_threads = 1;          // the threads the CPU rate is divided over (options.threads, at least 1)
  double particle_steps_per_second = 0;
  double particle_steps_per_cpu_second_per_thread = 0;
  double resident_bytes = 0;    // resident memory of the whole process after the timed steps
  double accounted_bytes = 0;   // the engine's accounting of particles and pairs (hold --dry-run's)
  double list_build_seconds = 0;  // wall seconds of the timed steps' list builds
  std::string state_digest;     // of the end state (bench_common.h): same bits, same digest
  static constexpr double kTimedDt = 1e-5;  // [s]
  /// The `cargoslip bench --json` object: particles, threads, steps, dt, wall_seconds, settle_seconds,
  /// pairs, contacts, neighbour_builds, kinetic_energy, cpu_seconds,
  /// particle_steps_per_cpu_second_per_thread, particle_steps_per_second, resident_bytes, accounted_bytes,
  /// list_build_seconds, state_digest.
  nlohmann::json to_json() const;
};

/// Build and settle the bed, then time `steps` steps (InputError on a non-positive particle or step
/// count or negative threads).
BenchBedResult run_bench_bed(const BenchBedOptions& o);

}  // namespace cs::experiment
