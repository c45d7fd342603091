// cargoslip DEM: particle-wall contacts. At each neighbour-list build every particle gets its
// wall candidates (the planes and triangles within its reach); at each force pass the candidates
// a particle touches become its contacts, each with a history kept in the particle's wall slots
// (by wall element key, from one force pass to the next), and go to the contact law a batch at a
// time (WallBatch, pair_batch.h).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "dem/contact_model.h"
#include "dem/material.h"
#include "dem/particles.h"
#include "dem/wall_motion.h"
#include "dem/walls.h"

namespace cs::dem {

struct WallBatch;
struct SavedContact;

/// Wall element key (stable over a run): group, element index (planes first, then triangles).
inline std::int64_t wall_element_key(int group, int element) { return (std::int64_t(group) << 32) | element; }

/// The contact history of one particle-wall contact, by its wall element key.
struct WallContact {
  std::int64_t key = -1;  // wall element key, -1 = empty
  ContactHistory h;
};

constexpr int kWallSlots = 6;     // wall contacts whose history a particle keeps, at most
constexpr int kMaxWallHits = 16;  // wall contacts of one particle at one step, at most
using WallSlots = std::array<WallContact, kWallSlots>;

/// What the contact search of one particle reads.
struct WallContactInputs {
  const Particles& particles;
  const std::vector<WallGroup>& walls;
  const MovedWalls& moved;
  const MaterialTable& materials;
  const PairCoefficients* const* pair_table;  // &materials.pair(a, b) at [a * materials.size() + b]
};

struct WallContacts {
  // Wall candidates per particle (from the last list build): [row[i], row[i + 1]) in keys.
  std::vector<std::uint32_t> row;
  std::vector<std::int64_t> keys;
  // The contacts of the last force pass and their histories, packed from the front, kept only for
  // the particles with candidates (a particle without has no wall contact while the list lasts):
  // particle i's are slots[slot_of[i]] (slot_of[i] = kNoSlots where it has none), in particle
  // order. (One WallSlots for every particle was 336 B each, most of them empty; carrying and
  // clearing them was 17 % of a list build on a 200,000-sphere pile.)
  static constexpr std::int32_t kNoSlots = -1;
  std::vector<std::int32_t> slot_of;
  std::vector<WallSlots> slots;

  bool has_candidates(std::size_t i) const { return row[i + 1] > row[i]; }
  /// Particle i's slots (it has candidates).
  WallSlots& slots_of(std::size_t i) { return slots[slot_of[i]]; }
  /// Calls f(i, slots) for every particle index i that keeps slots, in increasing i.
  template <class F>
  void for_each_slots(F&& f) const {
    for (std::size_t i = 0; i < slot_of.size(); ++i)
      if (slot_of[i] != kNoSlots) f(i, slots[slot_of[i]]);
  }

  /// Appends to `out` the keys of the active walls whose gap to the point x is below `reach`
  /// (the particle's radius plus its skin); returns how many.
  static std::uint32_t find_candidates(const Vec3& x, double reach, const std::vector<WallGroup>& walls,
                                       const MovedWalls& moved, std::vector<std::int64_t>& out);
  /// After the candidates of a build: the particles with candidates get slots, their own from
  /// the last build carried over (prev_index[i]: particle i's index then, or `none`), or empty.
  void carry_slots(const std::vector<std::uint32_t>& prev_index, std::uint32_t none);
  /// After the candidates of a build: the particles with candidates get slots from a saved
  /// state's wall contacts (b < 0), by particle id.
  void restore_slots(const std::vector<SavedContact>& saved, const std::vector<std::int64_t>& ids);
  /// No slots (after a load).
  void clear_slots() {
    slot_of.clear();
    slots.clear();
  }

  /// Finds particle i's wall contacts, their histories and the contact points' velocities, and
  /// adds them to the batch (at most kMaxWallHits); the slots' keys are set here, their histories
  /// when the batch is evaluated.
  void gather(std::size_t i, const WallContactInputs& in, WallBatch& batch);

 private:
  void gather_planes(std::size_t i, const WallContactInputs& in, WallBatch& batch);
  /// slot_of for the current candidates; returns how many particles have slots.
  std::size_t assign_slot_indices();

  std::vector<std::int32_t> old_slot_of_;  // the last build's, for the carry (memory reused)
  std::vector<WallSlots> old_slots_;
};

}  // namespace cs::dem
