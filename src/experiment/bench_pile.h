// cargoslip experiment: the pile benchmark of `cargoslip bench --scenario pile` (issue 31): the
// hold's loading in miniature. A conical pile of N spheres (50 mm, the hold's ore and walls, the
// hold's time step for that grain) at rest on a floor between four walls, and onto its apex the
// hold's stream: spheres appearing in a round region of radius 0.6 m, 1 m tall, whose bottom is
// 2 m above the apex, at (0, 0, -3) m/s and 16,000 t/h (shared/spec/cargo-hold.md), so they hit
// the pile at about 7.6 m/s. The settled pile is built once and cached (a state file named by N,
// seed, grain and settle time); the timed steps run from it, inserting the stream batch by batch
// as the hold does. What it measures is speed (particle-steps/s, list builds) and memory.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace cs::experiment {

struct BenchPileOptions {
  long particles = 20000;        // spheres in the pile
  int threads = 2;
  long steps = 1000;             // timed steps
  unsigned seed = 1;             // jitter of the loose lattice the pile starts from, and the stream's seed
  double diameter = 0.05;        // [m]
  double settle_time = 2.0;      // [s] simulated settling of the pile before it is cached
  std::string cache_dir = "runs/bench-cache";  // where the settled pile is kept ("" : never kept)
  std::string write_data;        // if set: the settled pile as a LIGGGHTS data file
};

struct BenchPileResult {
  BenchPileOptions options;
  double dt = 0;                        // [s] 1e-4 x d / 50 mm, the ladder's scaling
  double pile_radius = 0, pile_height = 0, box_half_width = 0;  // [m] the starting cone, the walls at +-
  double stream_bottom = 0;             // [m] the stream's region: z from here to + 1 m, radius 0.6 m
  // particles_start: the pile and the stream's grains when the timing starts; inserted: while timed
  std::size_t particles_start = 0, particles_end = 0, inserted = 0, pairs = 0, contacts = 0;
  std::int64_t neighbour_builds = 0;    // during the timed steps
  double particle_steps = 0;            // sum over the timed steps of the particles present
  double kinetic_energy_start = 0;      // [J] of the cached pile (how much at rest it is)
  double settle_seconds = 0;            // wall seconds of the settling (0 when the cache served it)
  bool from_cache = false;
  std::string cache_file;
  double wall_seconds = 0, cpu_seconds = 0;
  double particle_steps_per_second = 0;
  double resident_bytes = 0, accounted_bytes = 0;
  double list_build_seconds = 0;        // wall seconds of the timed steps' list builds
  std::string state_digest;             // of the end state (bench_common.h): same bits, same digest
  nlohmann::json to_json() const;
};

/// Build (or read from the cache) the settled pile, then time `steps` steps with the stream on.
/// InputError on a non-positive particle count, step count or diameter, or negative threads.
BenchPileResult run_bench_pile(const BenchPileOptions& o);

}  // namespace cs::experiment
