// cargoslip DEM: the engine's settings (time step, gravity, domain and periodic axes, the
// neighbour list's skin, threads).
#pragma once
#include <array>

#include "dem/vec.h"

namespace cs::dem {

struct Settings {
  double dt = 1e-5;                      // [s]
  Vec3 gravity = Vec3(0, 0, -9.81);      // [m/s^2]
  Vec3 domain_lo = Vec3(-1, -1, -1);     // particles leaving a non-periodic side are removed
  Vec3 domain_hi = Vec3(1, 1, 1);        //   (and counted in lost())
  std::array<bool, 3> periodic{false, false, false};
  double skin = -1;                      // Verlet skin [m]; < 0: 0.25 x the largest diameter
  // Per-particle skin. At each list build a particle gets its own share s_i of the skin, by its
  // speed: s_i = clamp(|v_i| dt skin_steps, skin/2, skin_cap x skin/2). A pair is listed when its
  // gap is below s_i + s_j and a wall when below s_i + skin/2; the list is rebuilt once a particle
  // has moved s_i (or a wall so far that a wall contact could be missed). A falling stream then
  // no longer sets the build rate for a pile at rest. skin_steps = 0 or skin_cap = 1: one skin.
  // (On the default rig's fill, 2,500 kg, one thread: 13,765 builds with one skin; 5,521 at
  // 50 steps and a cap of 4; 3,004 at 200 and 6, the default; measured 2026-12-19 for commit 4bb4009.)
  int skin_steps = 200;
  double skin_cap = 6.0;
  bool forbid_attraction = false;        // clamp Fn >= 0
  int threads = 0;                       // 0: OpenMP default
  int sort_every = 20;                   // sort particles by cell every N neighbour rebuilds
  // The previous list build's pair arrays (52 B a listed pair) are kept between builds, so the
  // next build reuses their memory, unless they hold more than this; then they are freed after
  // each build and a pair holds 61 B between builds rather than 113 B. Kept, a 200,000-sphere
  // pile ran 5 % faster than freed (2026-12-22, results/benchmarks.md); at 3.2 million spheres
  // freeing saves some 0.8 GB.
  double keep_old_list_bytes = 512.0 * (1 << 20);
  double max_dt_fraction = 0.25;         // refuse dt above this fraction of the Rayleigh time
  bool allow_unsafe_dt = false;          // explicit override of that check
};

}  // namespace cs::dem
