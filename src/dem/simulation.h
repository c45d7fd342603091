// cargoslip DEM: the engine. Steps spheres with velocity Verlet (LIGGGHTS' nve/sphere) under
// gravity, Hertz-Mindlin-EPSD2 contacts (contact_model.h) between particles and with walls,
// a cell-grid Verlet neighbour list with a skin (neighbour_list.h), periodic boundaries on any
// axis, OpenMP.
//
// Parallel without locks or atomics: each thread accumulates the forces of its static share
// of the pairs into its own arrays; the arrays are summed per particle in thread order, and
// each particle computes its own wall contacts (wall_contacts.h). Same thread count, same bits.
//
// The pieces: settings.h (Settings), time_step.h (time-step limits), domain_box.h (periodic
// helpers), cell_grid.h, neighbour_list.h (skins, Verlet list, history transfer, thread
// balance), wall_motion.h (the walls moved to the current time), wall_contacts.h (wall
// candidates, contacts and their histories), engine_state.h (save and restart, in
// engine_state.cpp); simulation.cpp keeps the step: the force pass and the integration.
//
// Knows nothing about rigs, holds, angles or optimisers.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/contact_model.h"
#include "dem/domain_box.h"
#include "dem/engine_state.h"
#include "dem/material.h"
#include "dem/neighbour_list.h"
#include "dem/particles.h"
#include "dem/settings.h"
#include "dem/time_step.h"
#include "dem/wall_contacts.h"
#include "dem/wall_motion.h"
#include "dem/walls.h"

namespace cs::dem {

struct PairBatch;

struct Stats {
  std::size_t particles = 0;
  double kinetic_energy = 0;   // translational + rotational [J]
  double mean_speed = 0, max_speed = 0;
  double mass = 0;
};

class Simulation {
 public:
  Simulation(const Settings& s, const MaterialTable& materials);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const Settings& settings() const { return settings_; }
  const MaterialTable& materials() const { return materials_; }
  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }

  /// Add a sphere (validated). Returns its id.
  std::int64_t add_particle(const Vec3& x, const Vec3& v, const Vec3& omega, double radius, int material);
  /// Remove particles by flag (index order); drops their contacts.
  void remove_particles(const std::vector<char>& flag);

  int add_wall_group(const WallGroup& g);
  WallGroup& wall_group(int k) { return walls_.at(k); }
  int wall_group_count() const { return static_cast<int>(walls_.size()); }
  int find_wall_group(const std::string& name) const;
  void set_wall_active(int k, bool active);

  /// Check dt against the stability limit (throws InputError naming dt unless allowed).
  TimeStepReport check_time_step(double impact_speed = 5.0) const;

  void step(std::int64_t n = 1);
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  std::int64_t lost() const { return lost_; }
  std::int64_t neighbour_builds() const { return builds_; }
  /// Wall-clock seconds spent building neighbour lists (engine diagnostics).
  double neighbour_build_seconds() const { return build_seconds_; }
  std::size_t pair_count() const { return list_.pairs.first.size(); }
  /// Particles whose share of the skin at the last list build exceeds skin/2 (Settings::skin_steps).
  std::size_t fast_particles() const { return list_.skins.fast_count(); }
  std::size_t contact_count() const;
  Stats stats() const;

  /// Wall element key (stable over a run): group, element index (planes first, then triangles).
  static std::int64_t wall_key(int group, int element) { return wall_element_key(group, element); }

  EngineState save_state() const;
  /// Restore a saved state (the walls must have been added as when it was saved).
  void load_state(const EngineState& s);

  /// Current (moved) wall geometry, for output.
  const std::vector<WallPlane>& world_planes(int group) const { return moved_walls_.groups[group].planes; }
  const std::vector<WallTriangle>& world_triangles(int group) const { return moved_walls_.groups[group].triangles; }
  /// Velocity of the wall group's material point at p, at the current time.
  Vec3 wall_velocity(int group, const Vec3& p) const { return moved_walls_.velocity(group, p); }

  /// Bytes held per particle and per neighbour pair (for cost estimates).
  static std::size_t bytes_per_particle(int threads = 2);
  static std::size_t bytes_per_pair();

 private:
  /// What the force pass does with a particle once its force and torque are complete (the
  /// particle's own state only, so it needs no second pass over memory and no extra barrier).
  enum class AfterForces {
    kNothing,    // forces only
    kCloseKick,  // the closing half kick of velocity Verlet (the last step of a step() call)
    kKickDrift,  // closing half kick, next step's opening half kick, drift
  };
  /// The force pass's per-thread arrays (sized at every list build, never in the hot loop).
  struct ForceTorque {
    Vec3 f, m;
  };
  struct ForceAccumulators {
    // Per thread, per particle: the force and the torque side by side, so that a pair's scatter
    // to its second particle touches one cache line, not two.
    std::vector<std::vector<ForceTorque>> sums;
    // The particle range the current force pass zeroed in each thread's arrays.
    std::vector<std::size_t> used_lo, used_hi;
    // From the fused drift: each thread's largest (|x_i - x_i at build| / s_i)^2, and whether one
    // of its particles left the domain (combined after the force pass).
    std::vector<double> max_drift2;
    std::vector<char> left_domain;
    void prepare(int threads, std::size_t n);
  };
  /// After the last drift: is the list still good, and must particles be removed?
  struct DriftCheck {
    double max_drift2 = 0;    // the largest (|x_i - x_i at build| / s_i)^2
    bool left_domain = false;  // a particle left the domain on a non-periodic axis
  };

  void rebuild(bool sort_allowed = true);
  /// The neighbour list from positions xs (the particles' own, or a saved build's).
  void build_lists(const std::vector<Vec3>& xs);
  ListInputs list_inputs() const { return {particles_, box_, walls_, moved_walls_}; }
  WallContactInputs wall_inputs() const {
    return {particles_, walls_, moved_walls_, materials_, pair_coefficients_.data()};
  }

  void compute_forces(AfterForces after = AfterForces::kNothing);
  /// One thread's share of the pairs: their forces and torques into its accumulators.
  void pair_forces(std::size_t k_lo, std::size_t k_hi, ForceTorque* A);
  /// The total force and torque of particles [i_lo, i_hi): gravity, the threads' accumulators
  /// in thread order, the wall contacts.
  void particle_forces(std::size_t i_lo, std::size_t i_hi, int nth);
  /// The integration fused into the force pass, for particles [i_lo, i_hi).
  void integrate_share(AfterForces after, std::size_t i_lo, std::size_t i_hi, double& maxq, bool& out);
  static void flush_pairs(PairBatch& batch, double dt, bool forbid_attraction, ForceTorque* A,
                          BigVector<ContactHistory>& history);
  void flush_walls(WallBatch& batch);
  /// Opening half kick and drift of every particle (the first step of a step() call).
  void kick_drift();
  template <bool Periodic>
  void kick_drift_one(std::size_t i, int kicks, double& maxq, bool& out);
  void remove_out_of_domain();

  // Set-up.
  Settings settings_;
  MaterialTable materials_;
  std::vector<const PairCoefficients*> pair_coefficients_;  // &materials_.pair(a, b) at [a * materials + b]
  DomainBox box_;
  int threads_ = 1;
  // What is simulated.
  Particles particles_;
  std::vector<WallGroup> walls_;  // in their body frames
  MovedWalls moved_walls_;        // where they are now
  // Run counters.
  double time_ = 0;
  std::int64_t step_ = 0, next_id_ = 0, builds_ = 0, lost_ = 0;
  double build_seconds_ = 0;
  // The neighbour list, the wall contacts and the force pass's arrays.
  NeighbourList list_;
  WallContacts wall_contacts_;
  ForceAccumulators accumulators_;
  DriftCheck drift_;
  double wall_time_at_build_ = 0;  // simulated time of the last list build (wall motion)
  // What the next step() must do first.
  bool need_build_ = true;
  bool reconstruct_ = false;  // the next list build reproduces the saved one (load_state)
  bool dt_checked_ = false;
  bool forces_valid_ = false;
};

}  // namespace cs::dem
