// cargoslip experiment: insertion of particles at random, non-overlapping positions in a box
// region at a given mass rate, in batches (every feed.batch_period the mass due so far, so
// the inserted mass after batch k is the whole particles in rate * (k+1) * period, capped at
// the charge). Seeded std::mt19937_64: the same seed gives the same positions. Candidates are
// checked against the batch and against the particles already present in the region.
#pragma once
#include <cstdint>
#include <functional>
#include <random>
#include <nlohmann/json.hpp>
#include <vector>

#include "dem/simulation.h"
#include "experiment/experiment.h"

namespace cs::experiment {

/// Place `n` spheres of `radius` wholly inside `region`, not overlapping each other nor the
/// spheres `existing` (centres, radii). InputError naming feed.region if a sphere cannot be
/// placed in `max_attempts` tries.
std::vector<dem::Vec3> place_spheres(const Box& region, double radius, std::size_t n,
                                     const std::vector<dem::Vec3>& existing_x, const std::vector<double>& existing_r,
                                     std::int64_t max_attempts, std::mt19937_64& rng,
                                     const std::function<bool(const dem::Vec3&)>& accept = {});

class BoxInserter {
 public:
  BoxInserter(const FeedSpec& feed, const ParticleSpec& particle, std::size_t total_particles, int material,
              std::uint64_t seed);
  /// Particles that should have been inserted after batch k (k = 0, 1, ...).
  std::size_t target_after_batch(std::int64_t k) const;
  /// Insert batch k into the simulation; returns the number inserted.
  std::size_t insert_batch(dem::Simulation& sim, std::int64_t k);
  std::size_t inserted() const { return inserted_; }
  std::size_t total() const { return total_; }
  bool done() const { return inserted_ >= total_; }
  /// For a restart after the fill: the charge is already in.
  void mark_done() { inserted_ = total_; }
  /// The feed's own state (particles inserted, the generator's state as text), for a checkpoint
  /// in mid-fill; restore() puts it back so the next batch is the one the continuous run inserts.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);
  std::int64_t batches_needed() const;  // batches until the charge is in
  /// Optional: called before each batch to move the region (e.g. a spout kept above the pile).
  std::function<Box(const dem::Simulation&)> region_update;
  /// Optional: candidate centres must also pass this test (e.g. inside a round stream).
  std::function<bool(const dem::Vec3&)> accept;
  const Box& region() const { return feed_.region; }

 private:
  FeedSpec feed_;
  ParticleSpec particle_;
  std::size_t total_, inserted_ = 0;
  int material_;
  std::mt19937_64 rng_;
};

}  // namespace cs::experiment
