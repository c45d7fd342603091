// cargoslip DEM: the Verlet neighbour list. At a build the particles are binned into a cell
// grid (cell_grid.h), every particle gets its share of the skin by its speed (SkinShares), and
// the pairs whose gap is below the sum of their shares are listed once each (a half list, CSR by
// first particle, each row sorted by second particle), with the contact histories carried over
// from the previous build (or from a saved state) and the wall candidates of every particle
// (wall_contacts.h). The pairs and particles are then split between the threads by their
// expected cost (ThreadShares).
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "dem/cell_grid.h"
#include "dem/contact_model.h"
#include "dem/domain_box.h"
#include "dem/engine_state.h"
#include "dem/huge_pages.h"
#include "dem/particles.h"
#include "dem/wall_contacts.h"
#include "dem/wall_motion.h"
#include "dem/walls.h"

namespace cs::dem {

struct Settings;

/// Each particle's share s_i of the skin at the last build (Settings::skin_steps).
struct SkinShares {
  std::vector<double> share;           // s_i
  std::vector<double> inv_share2;      // 1 / s_i^2
  std::vector<std::uint8_t> fast;      // s_i > skin/2
  double largest = 0;                  // the largest s_i

  /// s_i = clamp(|v_i| dt skin_steps, skin/2, cap), the cap keeping a fast particle's reach within
  /// two cells and, on a periodic axis, within half the box.
  void assign(const std::vector<Vec3>& v, double skin, double rmax, const Settings& s, const CellGrid& grid,
              const DomainBox& box);
  /// The shares of a saved build (empty: skin/2 for every particle); checked.
  void restore(const std::vector<double>& saved, std::size_t n, double skin);
  std::size_t fast_count() const;
};

/// The listed pairs: pair k = (first[k], second[k]); the pairs of particle i are
/// [row[i], row[i + 1]).
struct PairList {
  std::vector<std::uint32_t> row;
  BigVector<std::uint32_t> first, second;
  BigVector<ContactHistory> history;
  BigVector<std::uint8_t> live;  // 1 where history may be non-zero
  std::size_t size() const { return second.size(); }
};

/// Each thread's share of the pairs [pair_split[t], pair_split[t+1]) and of the particles (sum and
/// walls), balanced at every build by the expected cost (a pair in contact or a particle near a
/// wall costs more than a pair or particle merely listed). A function of the state and the thread
/// count only, so the same thread count gives the same bits.
struct ThreadShares {
  std::vector<std::size_t> pair_split, particle_split;
  // The particle range each thread's pairs write: [touched_lo[t], touched_hi[t]).
  std::vector<std::size_t> touched_lo, touched_hi;

  void balance(int threads, const PairList& pairs, const WallContacts& walls, const std::vector<double>& radius,
               const std::vector<Vec3>& xs, const DomainBox& box);
};

/// What a list build reads.
struct ListInputs {
  const Particles& particles;
  const DomainBox& box;
  const std::vector<WallGroup>& walls;
  const MovedWalls& moved;
};

class NeighbourList {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  double skin = 0;            // the Verlet skin [m] (fixed at the first build)
  double largest_radius = 0;  // at the last build (or load)
  CellGrid grid;
  SkinShares skins;
  std::vector<Vec3> x_at_build;  // positions at the last build
  PairList pairs;
  std::vector<std::uint32_t> prev_index;   // each particle's index at the last build (or kNone)
  std::vector<std::int64_t> build_ids;     // particle ids in the last build's order
  std::vector<SavedContact> saved;         // from a saved state, consumed by the next build
  ThreadShares shares;

  /// The largest radius, the skin (set once, unless `reset_skin`) and the cell grid for them.
  void configure(const Particles& p, const Settings& s, const DomainBox& box, bool reset_skin);
  /// Throws InputError unless every periodic axis is at least twice the neighbour cutoff long.
  void check_periodic_length(const DomainBox& box) const;
  /// Sorts the particles by cell (memory order follows space); prev_index follows.
  void sort_by_cell(Particles& p);
  /// Builds the list from positions xs (the particles' own, or a saved build's), its histories,
  /// the wall candidates and slots, and the thread shares.
  void build(const std::vector<Vec3>& xs, const ListInputs& in, WallContacts& walls, int threads);

  void particle_added() { prev_index.push_back(kNone); }
  void particles_removed(const std::vector<char>& flag);
  /// After a load: nothing listed, nothing to carry over but the saved contacts.
  void clear(std::size_t n, std::vector<SavedContact> contacts);

 private:
  void list_pairs_and_walls(const std::vector<Vec3>& xs, const ListInputs& in, WallContacts& walls, int threads);
  void transfer_histories(const Particles& p, int threads);

  double keep_old_list_bytes = 0;  // Settings::keep_old_list_bytes (set by configure)
  // The previous build's lists, for the history transfer: kept for reuse by the next build, or
  // freed once the transfer is done where they hold more than keep_old_list_bytes.
  std::vector<std::uint32_t> old_row_;
  BigVector<std::uint32_t> old_second_;
  BigVector<ContactHistory> old_history_;
  // Per-thread scratch for the list build (no allocation in steady state).
  std::vector<BigVector<std::uint32_t>> thread_pairs_;
  std::vector<std::vector<std::int64_t>> thread_walls_;
  std::vector<std::size_t> scan_split_;  // the threads' particle ranges of the pair scan
  // A fast particle's scan against one at the base share (measured on the 20,000-sphere pile
  // under the stream, `cargoslip bench --scenario pile`).
  static constexpr double kFastScanCost = 2.0;
};

}  // namespace cs::dem
