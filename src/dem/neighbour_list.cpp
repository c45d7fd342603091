// cargoslip DEM: the Verlet neighbour list (see neighbour_list.h).
#include "dem/neighbour_list.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "common/error.h"
#include "dem/settings.h"

namespace cs::dem {

namespace {

inline std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}

/// The pair search of one list build: particle i's partners among the binned particles.
struct PairScan {
  const std::vector<Vec3>& xs;
  const std::vector<double>& radius;
  const SkinShares& skins;
  const CellGrid& grid;
  const DomainBox& box;
  double skin, rmax;
  bool any_periodic;

  /// The distinct cells within `reach` cells of cell k, in increasing index (periodic wrap may
  /// alias when there are few cells); returns how many.
  /// Without periodic axes, a cell is skipped when its box lies at least `cutoff` from xi (no
  /// particle in it can be listed with i; the scan's result is the same, it only looks at fewer
  /// cells: a fast particle's 5 x 5 x 5 cells hold its reach's sphere in about half of them).
  [[gnu::always_inline]] int cells_around(const Vec3& xi, const int* k, const int* reach, double cutoff,
                                          int* cells) const {
    int ncells = 0;
    if (!any_periodic) {
      // The gap from xi to the cells dk away along each axis, in cells: u is xi's place in its own
      // cell (a particle clamped into an edge cell lies beyond that cell's outer face, so a gap
      // to its near face still bounds the distance). The bound is loosened by 1e-9 of the cutoff
      // against rounding: a cell kept in doubt is only scanned.
      double gap2[3][5];
      for (int a = 0; a < 3; ++a) {
        const double u = (xi[a] - grid.lo(a)) / grid.cell_size(a) - k[a];
        for (int dk = -reach[a]; dk <= reach[a]; ++dk) {
          const double g = dk > 0 ? dk - u : dk < 0 ? u - dk - 1 : 0.0;
          const double gm = std::max(0.0, g) * grid.cell_size(a);
          gap2[a][dk + 2] = gm * gm;
        }
      }
      const double cut2 = cutoff * cutoff * (1 + 1e-9);
      // In increasing cell index order already (z, then y, then x), no aliasing.
      for (int z = std::max(0, k[2] - reach[2]); z <= std::min(grid.cells(2) - 1, k[2] + reach[2]); ++z) {
        const double gz = gap2[2][z - k[2] + 2];
        if (gz >= cut2) continue;
        for (int y = std::max(0, k[1] - reach[1]); y <= std::min(grid.cells(1) - 1, k[1] + reach[1]); ++y) {
          const double gyz = gz + gap2[1][y - k[1] + 2];
          if (gyz >= cut2) continue;
          for (int x = std::max(0, k[0] - reach[0]); x <= std::min(grid.cells(0) - 1, k[0] + reach[0]); ++x)
            if (gyz + gap2[0][x - k[0] + 2] < cut2) cells[ncells++] = grid.index(x, y, z);
        }
      }
      return ncells;
    }
    for (int dz = -reach[2]; dz <= reach[2]; ++dz)
      for (int dy = -reach[1]; dy <= reach[1]; ++dy)
        for (int dx = -reach[0]; dx <= reach[0]; ++dx) {
          int q[3] = {k[0] + dx, k[1] + dy, k[2] + dz};
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            if (q[a] < 0 || q[a] >= grid.cells(a)) {
              if (box.periodic[a]) q[a] = ((q[a] % grid.cells(a)) + grid.cells(a)) % grid.cells(a);
              else ok = false;
            }
          }
          if (!ok) continue;
          const int c = grid.index(q[0], q[1], q[2]);
          bool dup = false;
          for (int m = 0; m < ncells; ++m) dup |= cells[m] == c;
          if (!dup) cells[ncells++] = c;
        }
    std::sort(cells, cells + ncells);
    return ncells;
  }

  /// A particle at the base share: its partners j > i at the base share (a fast j is found by
  /// j's own scan). Returns how many were appended to J.
  [[gnu::always_inline]] std::uint32_t slow(std::size_t i, const int* cells, int ncells,
                                            BigVector<std::uint32_t>& J) const {
    const std::vector<std::uint32_t>& order = grid.order();
    const double ri = radius[i];
    std::uint32_t cnt = 0;
    for (int m = 0; m < ncells; ++m) {
      const int c = cells[m];
      // A cell's particles are listed in increasing index (the counting sort), and this half of
      // the list keeps j > i only: skip a cell whose last particle is <= i, and go straight to
      // the first j > i in the others.
      const std::uint32_t e = grid.start(c + 1);
      std::uint32_t s = grid.start(c);
      if (s == e || order[e - 1] <= i) continue;
      while (order[s] <= i) ++s;
      for (; s < e; ++s) {
        const std::uint32_t j = order[s];
        if (skins.fast[j]) continue;
        const double cut = ri + radius[j] + skin;
        const Vec3 dij = any_periodic ? box.minimum_image(xs[i] - xs[j]) : Vec3(xs[i] - xs[j]);
        if (dij.squaredNorm() < cut * cut) {
          J.push_back(j);
          ++cnt;
        }
      }
    }
    return cnt;
  }

  /// A fast particle lists its pairs with every particle at the base share and with the fast
  /// ones after it (so each pair once); its row may hold j < i.
  [[gnu::always_inline]] std::uint32_t fast(std::size_t i, const int* cells, int ncells,
                                            BigVector<std::uint32_t>& J) const {
    const std::vector<std::uint32_t>& order = grid.order();
    const double ri = radius[i];
    const double si = skins.share[i];
    std::uint32_t cnt = 0;
    for (int m = 0; m < ncells; ++m) {
      const int c = cells[m];
      for (std::uint32_t s = grid.start(c), e = grid.start(c + 1); s < e; ++s) {
        const std::uint32_t j = order[s];
        if (j == i || (skins.fast[j] && j < i)) continue;
        const double cut = ri + radius[j] + (si + skins.share[j]);
        const Vec3 dij = any_periodic ? box.minimum_image(xs[i] - xs[j]) : Vec3(xs[i] - xs[j]);
        if (dij.squaredNorm() < cut * cut) {
          J.push_back(j);
          ++cnt;
        }
      }
    }
    return cnt;
  }

  /// Particle i's pairs appended to J, sorted by j; returns how many.
  [[gnu::always_inline]] std::uint32_t pairs_of(std::size_t i, BigVector<std::uint32_t>& J) const {
    int k[3];
    grid.coords(xs[i], k);
    const bool is_fast = skins.fast[i];
    // A pair of two particles at the base share s0 lies within one cell; a pair with a fast
    // particle (s_i > s0) is found by the fast one's scan, within two cells.
    int reach[3] = {1, 1, 1};
    if (is_fast)
      for (int a = 0; a < 3; ++a)
        reach[a] = std::min(
            2, static_cast<int>(std::ceil((radius[i] + rmax + skins.share[i] + skins.largest) / grid.cell_size(a))));
    int cells[125];
    // The largest gap at which i can be listed with anyone: r_i + r_max + s_i + s_max (a slow
    // particle lists only slow ones: r_i + r_max + skin).
    const double cutoff = is_fast ? radius[i] + rmax + skins.share[i] + skins.largest : radius[i] + rmax + skin;
    const int ncells = cells_around(xs[i], k, reach, cutoff, cells);
    const std::uint32_t cnt = is_fast ? fast(i, cells, ncells, J) : slow(i, cells, ncells, J);
    // Keep each row sorted by j so memory is walked in order.
    std::sort(J.end() - cnt, J.end());
    return cnt;
  }
};

}  // namespace

// ---------------------------------------------------------------- skins
void SkinShares::assign(const std::vector<Vec3>& v, double skin, double rmax, const Settings& settings,
                        const CellGrid& grid, const DomainBox& box) {
  // s_i = clamp(|v_i| dt skin_steps, s0, s_cap), s0 = skin/2: a particle at speed |v_i| crosses
  // its share in skin_steps steps. s_cap keeps a fast particle's reach r_i + r_j + s_i + s_j
  // within two cells (the list's scan) and, on a periodic axis, within half the box (one image).
  const std::size_t n = v.size();
  const double s0 = 0.5 * skin;
  double s_cap = s0 * std::max(1.0, settings.skin_cap);
  for (int a = 0; a < 3; ++a) {
    s_cap = std::min(s_cap, grid.cell_size(a) - rmax);  // 2 rmax + 2 s_cap <= 2 cells
    if (box.periodic[a]) s_cap = std::min(s_cap, 0.25 * box.length[a] - rmax);
  }
  s_cap = std::max(s_cap, s0);
  const double per_speed = settings.dt * std::max(0, settings.skin_steps);
  share.resize(n);
  inv_share2.resize(n);
  fast.resize(n);
  largest = s0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::clamp(v[i].norm() * per_speed, s0, s_cap);
    share[i] = s;
    inv_share2[i] = 1.0 / (s * s);
    fast[i] = s > s0;
    largest = std::max(largest, s);
  }
}

void SkinShares::restore(const std::vector<double>& saved, std::size_t n, double skin) {
  // A state without them: skin/2 for every particle, the one skin of the engines before the
  // per-particle skin.
  if (!saved.empty())
    require(saved.size() == n, "restart state skin_at_build", saved.size(), "does not match the particle count");
  share = saved.empty() ? std::vector<double>(n, 0.5 * skin) : saved;
  inv_share2.resize(n);
  fast.resize(n);
  largest = 0.5 * skin;
  for (std::size_t i = 0; i < n; ++i) {
    require(share[i] >= 0.5 * skin && std::isfinite(share[i]), "restart state skin_at_build", share[i],
            "must be at least half the skin");
    inv_share2[i] = 1.0 / (share[i] * share[i]);
    fast[i] = share[i] > 0.5 * skin;
    largest = std::max(largest, share[i]);
  }
}

std::size_t SkinShares::fast_count() const {
  std::size_t c = 0;
  for (std::uint8_t f : fast) c += f;
  return c;
}

// ---------------------------------------------------------------- set-up
void NeighbourList::configure(const Particles& p, const Settings& settings, const DomainBox& box, bool reset_skin) {
  largest_radius = 0;
  for (double r : p.radius) largest_radius = std::max(largest_radius, r);
  const double rmax = largest_radius;
  if (reset_skin || skin <= 0) skin = settings.skin > 0 ? settings.skin : (rmax > 0 ? 0.5 * rmax : 1e-3);
  keep_old_list_bytes = settings.keep_old_list_bytes;
  grid.configure(box, 2 * rmax + skin);
}

void NeighbourList::check_periodic_length(const DomainBox& box) const {
  const double cutoff = 2 * largest_radius + skin;
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a])
      require(box.length[a] >= 2 * cutoff, "periodic domain length on axis " + std::to_string(a), box.length[a],
              "must be at least twice the neighbour cutoff");
}

void NeighbourList::sort_by_cell(Particles& p) {
  const std::size_t n = p.size();
  grid.bin(p.x);
  const std::vector<std::uint32_t>& order = grid.order();
  p.permute(order);
  std::vector<std::uint32_t> prev(n);
  for (std::size_t k = 0; k < n; ++k) prev[k] = prev_index[order[k]];
  prev_index.swap(prev);
}

void NeighbourList::particles_removed(const std::vector<char>& flag) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < flag.size(); ++r)
    if (!flag[r]) prev_index[w++] = prev_index[r];
  prev_index.resize(w);
}

void NeighbourList::clear(std::size_t n, std::vector<SavedContact> contacts) {
  prev_index.assign(n, kNone);
  pairs.row.clear();
  pairs.second.clear();
  pairs.history.clear();
  pairs.live.clear();
  saved = std::move(contacts);
}

// ---------------------------------------------------------------- build
void NeighbourList::build(const std::vector<Vec3>& xs, const ListInputs& in, WallContacts& walls, int threads) {
  const Particles& p = in.particles;
  const std::size_t n = p.size();
  grid.bin(xs);
  // The old lists (for history transfer), indexed by the previous build's indices; freed after
  // the transfer (neighbour_list.h).
  old_row_.swap(pairs.row);
  old_second_.swap(pairs.second);
  old_history_.swap(pairs.history);
  list_pairs_and_walls(xs, in, walls, threads);
  transfer_histories(p, threads);
  // The previous build's lists are kept for the next build's reuse unless they are large
  // (Settings::keep_old_list_bytes).
  const double old_bytes = static_cast<double>(old_second_.capacity()) * sizeof(std::uint32_t) +
                           static_cast<double>(old_history_.capacity()) * sizeof(ContactHistory);
  if (old_bytes > keep_old_list_bytes) {
    BigVector<std::uint32_t>().swap(old_second_);
    BigVector<ContactHistory>().swap(old_history_);
  }
  // Wall contact slots follow their particle.
  if (!saved.empty()) {
    walls.restore_slots(saved, p.id);
    saved.clear();
  } else {
    walls.carry_slots(prev_index, kNone);
  }

  build_ids = p.id;
  prev_index.resize(n);
  for (std::size_t i = 0; i < n; ++i) prev_index[i] = static_cast<std::uint32_t>(i);
  shares.balance(threads, pairs, walls, p.radius, xs, in.box);
}

void NeighbourList::list_pairs_and_walls(const std::vector<Vec3>& xs, const ListInputs& in, WallContacts& walls,
                                         int threads) {
  const std::size_t n = in.particles.size();
  const int T = threads;
  thread_pairs_.resize(T);
  thread_walls_.resize(T);
  pairs.row.assign(n + 1, 0);
  walls.row.assign(n + 1, 0);
  std::vector<std::size_t> chunk_pairs(T + 1, 0), chunk_walls(T + 1, 0);
  const PairScan scan{xs, in.particles.radius, skins, grid, in.box, skin, largest_radius, in.box.any_periodic()};
  // The particles split between the threads by the scan's cost: a fast particle scans up to
  // 5 x 5 x 5 cells, one at the base share 3 x 3 x 3 (half of them for its j > i). The rows are
  // put together in particle order whatever the split, so the list is the same for any split.
  std::vector<std::size_t>& split = scan_split_;
  {
    std::size_t fast = 0;
    for (std::size_t i = 0; i < n; ++i) fast += skins.fast[i];
    const double total = static_cast<double>(n) + kFastScanCost * static_cast<double>(fast);
    split.assign(T + 1, n);
    split[0] = 0;
    double acc = 0;
    int t = 1;
    for (std::size_t i = 0; i < n && t < T; ++i) {
      acc += 1.0 + kFastScanCost * skins.fast[i];
      while (t < T && acc >= total * t / T) split[t++] = i + 1;
    }
  }
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
    const bool planned = nth == T;
    const std::size_t lo = planned ? split[t] : n * t / nth, hi = planned ? split[t + 1] : n * (t + 1) / nth;
    auto& J = thread_pairs_[t];
    auto& Wc = thread_walls_[t];
    J.clear();
    Wc.clear();
    for (std::size_t i = lo; i < hi; ++i) {
      pairs.row[i + 1] = scan.pairs_of(i, J);
      // Wall candidates: a wall's gap below s_i + s0 (ri + skin for a particle at the base share:
      // s0 + s0 is skin exactly).
      const double wall_reach = in.particles.radius[i] + (skins.share[i] + 0.5 * skin);
      walls.row[i + 1] = WallContacts::find_candidates(xs[i], wall_reach, in.walls, in.moved, Wc);
    }
    chunk_pairs[t + 1] = J.size();
    chunk_walls[t + 1] = Wc.size();
#pragma omp barrier
#pragma omp single
    {
      for (int q = 0; q < nth; ++q) {
        chunk_pairs[q + 1] += chunk_pairs[q];
        chunk_walls[q + 1] += chunk_walls[q];
      }
      for (std::size_t i = 0; i < n; ++i) {
        pairs.row[i + 1] += pairs.row[i];
        walls.row[i + 1] += walls.row[i];
      }
      pairs.first.resize(chunk_pairs[nth]);
      pairs.second.resize(chunk_pairs[nth]);
      pairs.history.resize(chunk_pairs[nth]);
      pairs.live.resize(chunk_pairs[nth]);
      walls.keys.resize(chunk_walls[nth]);
    }
    std::copy(J.begin(), J.end(), pairs.second.begin() + chunk_pairs[t]);
    std::copy(Wc.begin(), Wc.end(), walls.keys.begin() + chunk_walls[t]);
  }
}

void NeighbourList::transfer_histories(const Particles& p, int threads) {
  const std::size_t n = p.size();
  const std::size_t old_n = old_row_.empty() ? 0 : old_row_.size() - 1;
  const std::vector<std::uint32_t>& old_row = old_row_;
  const BigVector<std::uint32_t>& old_j = old_second_;
  const BigVector<ContactHistory>& old_h = old_history_;
  // Saved contacts (restart): by particle ids.
  std::unordered_map<std::uint64_t, const SavedContact*> by_ids;
  const bool from_saved = !saved.empty();
  if (from_saved) {
    by_ids.reserve(saved.size() * 2);
    for (const auto& c : saved) by_ids[pair_key(c.a, c.b)] = &c;
  }
  // The old pair sits in row a (same orientation) or row b (flipped: the history is relative to
  // the first particle). Rows are sorted by j.
  auto find_old = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    const auto first = old_j.begin() + old_row[a], last = old_j.begin() + old_row[a + 1];
    const auto it = std::lower_bound(first, last, b);
    return it != last && *it == b ? it - old_j.begin() : -1;
  };
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = pairs.row[i]; k < pairs.row[i + 1]; ++k) {
      pairs.first[k] = static_cast<std::uint32_t>(i);
      const std::uint32_t j = pairs.second[k];
      ContactHistory h;
      if (from_saved) {
        auto it = by_ids.find(pair_key(p.id[i], p.id[j]));
        if (it != by_ids.end()) h = it->second->h;
        else if ((it = by_ids.find(pair_key(p.id[j], p.id[i]))) != by_ids.end()) {
          h = it->second->h;
          h.flip();
        }
      } else {
        const std::uint32_t oi = prev_index[i], oj = prev_index[j];
        if (oi != kNone && oj != kNone && oi < old_n && oj < old_n) {
          if (const std::int64_t q = find_old(oi, oj); q >= 0) {
            h = old_h[q];
          } else if (const std::int64_t r = find_old(oj, oi); r >= 0) {
            h = old_h[r];
            h.flip();
          }
        }
      }
      pairs.history[k] = h;
      pairs.live[k] = !h.is_zero();
    }
  }
}

// ---------------------------------------------------------------- thread balance
void ThreadShares::balance(int T, const PairList& pairs, const WallContacts& walls, const std::vector<double>& radius,
                           const std::vector<Vec3>& xs, const DomainBox& box) {
  // Relative costs measured with callgrind on a settled bed: a listed pair that is not touching
  // ~1, a touching pair ~6; a particle's sum over the accumulators ~1, each wall candidate ~4.
  const std::size_t n = radius.size(), np = pairs.size();
  if (T == 1) {  // one thread: everything is its share
    pair_split = {0, np};
    particle_split = {0, n};
    touched_lo.assign(1, 0);
    touched_hi.assign(1, n);
    return;
  }
  // The weights are whole numbers, so their sums are exact in any order: the chunks' sums are
  // taken in parallel and the split points found in the one chunk that holds each of them, the
  // same points as one pass from the front would find.
  auto split = [T](std::vector<std::size_t>& out, std::size_t count, auto weight) {
    out.assign(T + 1, count);
    out[0] = 0;
    constexpr std::size_t kChunk = 4096;
    const std::size_t nchunks = (count + kChunk - 1) / kChunk;
    std::vector<std::int64_t> chunk_sum(nchunks + 1, 0);
#pragma omp parallel for schedule(static) num_threads(T)
    for (std::size_t c = 0; c < nchunks; ++c) {
      std::int64_t s = 0;
      for (std::size_t k = c * kChunk, e = std::min(count, (c + 1) * kChunk); k < e; ++k) s += weight(k);
      chunk_sum[c + 1] = s;
    }
    for (std::size_t c = 0; c < nchunks; ++c) chunk_sum[c + 1] += chunk_sum[c];
    const double total = static_cast<double>(chunk_sum[nchunks]);
    int t = 1;
    for (std::size_t c = 0; c < nchunks && t < T; ++c) {
      if (static_cast<double>(chunk_sum[c + 1]) < total * t / T) continue;  // no split point in this chunk
      double acc = static_cast<double>(chunk_sum[c]);
      for (std::size_t k = c * kChunk, e = std::min(count, (c + 1) * kChunk); k < e && t < T; ++k) {
        acc += static_cast<double>(weight(k));
        while (t < T && acc >= total * t / T) out[t++] = k + 1;
      }
    }
  };
  split(pair_split, np, [&](std::size_t k) -> std::int64_t {
    const std::uint32_t i = pairs.first[k], j = pairs.second[k];
    const double rs = radius[i] + radius[j];
    return box.minimum_image(xs[i] - xs[j]).squaredNorm() < rs * rs ? 6 : 1;
  });
  split(particle_split, n, [&](std::size_t i) -> std::int64_t { return 1 + 4 * static_cast<std::int64_t>(walls.row[i + 1] - walls.row[i]); });
  // The particles each thread's pairs touch (rows ascend, so the first is its first row's i; a
  // fast particle's row may reach below its i).
  touched_lo.assign(T, 0);
  touched_hi.assign(T, 0);
  for (int t = 0; t < T; ++t) {
    const std::size_t k_lo = pair_split[t], k_hi = pair_split[t + 1];
    if (k_lo >= k_hi) continue;
    std::uint32_t lo = pairs.first[k_lo], hi = pairs.first[k_hi - 1];
#pragma omp parallel for schedule(static) num_threads(T) reduction(min : lo) reduction(max : hi)
    for (std::size_t k = k_lo; k < k_hi; ++k) {
      lo = std::min(lo, pairs.second[k]);
      hi = std::max(hi, pairs.second[k]);
    }
    touched_lo[t] = lo;
    touched_hi[t] = static_cast<std::size_t>(hi) + 1;
  }
}

}  // namespace cs::dem
