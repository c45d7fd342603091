// cargoslip engine tests: the Verlet neighbour list misses no contact. A polydisperse cloud falls
// onto a floor and piles up, with random velocities large enough that the list is rebuilt (and the
// particles re-sorted by cell) many times; at every step the touching pairs the engine sees through
// its list are counted and compared with a brute-force count over all pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "helpers.h"

using namespace cs::dem;

namespace {

struct Count {
  std::size_t contacts = 0;  // touching pairs
  std::size_t seam = 0;      // of which touching only through a periodic side
};

// Touching pairs by brute force over all i < j (minimum image on the periodic axes).
Count brute_force_contacts(const Particles& p, const Settings& s) {
  Count c;
  const Vec3 len = s.domain_hi - s.domain_lo;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec3 direct = p.x[i] - p.x[j];
      Vec3 d = direct;
      for (int a = 0; a < 3; ++a)
        if (s.periodic[a]) d[a] -= len[a] * std::round(d[a] / len[a]);
      const double rs2 = (p.radius[i] + p.radius[j]) * (p.radius[i] + p.radius[j]);
      const bool touch = d.squaredNorm() < rs2;
      c.contacts += touch;
      c.seam += touch && direct.squaredNorm() >= rs2;
    }
  return c;
}

// `stream`: the upper half of the lattice thrown down at 4-8 m/s onto the lower half at rest, so
// that at each build some particles get a skin share above skin/2 (Settings::skin_steps) and some
// the base share: the pairs between the two kinds are found by the fast particle's wider scan.
void check_list_complete(bool periodic_x, int threads, bool stream = false) {
  Settings s = test::box_settings(5e-5);
  s.domain_lo = Vec3(-0.3, -0.3, -0.05);
  s.domain_hi = Vec3(0.3, 0.3, 1.0);
  s.periodic[0] = periodic_x;
  s.threads = threads;
  s.sort_every = 3;  // re-sort often: the list build must not rely on a recent sort
  // The stream's particles at the largest share the engine allows (a pair's reach two cells)
  // from ~1.8 m/s up, so that many pairs are listed, and close, beyond one cell.
  if (stream) {
    s.skin_steps = 400;
    s.skin_cap = 8;
  }
  Simulation sim(s, test::table(0.3, 0.5, 0.1));
  sim.add_wall_group(test::floor_plane(0.0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  // A jittered lattice 50 mm apart, 10 layers, radii 16-24 mm, speeds up to ~2 m/s; with the
  // periodic side it spans the whole width, so pairs touch across the seam from the start.
  const int nx = periodic_x ? 12 : 8;
  const double x0 = periodic_x ? -0.275 : -0.2;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < 8; ++iy)
      for (int iz = 0; iz < 10; ++iz) {
        const Vec3 x(x0 + 0.05 * ix + 0.001 * u(rng), -0.2 + 0.05 * iy + 0.001 * u(rng),
                     0.03 + 0.05 * iz + 0.001 * u(rng));
        const double r = 0.02 + 0.004 * u(rng);
        Vec3 v(1.5 * u(rng), 1.5 * u(rng), 2.0 * u(rng));
        if (stream) v = iz < 5 ? Vec3::Zero() : Vec3(0.5 * u(rng), 0.5 * u(rng), -6.0 + 2.0 * u(rng));
        sim.add_particle(x, v, Vec3::Zero(), r, 0);
      }
  std::size_t max_contacts = 0, seam = 0, builds_with_both = 0;
  for (int step = 0; step < 4000; ++step) {
    const std::int64_t builds = sim.neighbour_builds();
    sim.step();
    if (sim.neighbour_builds() != builds && sim.fast_particles() > 0 &&
        sim.fast_particles() < sim.particles().size())
      ++builds_with_both;
    const std::size_t listed = sim.contact_count();
    const Count all = brute_force_contacts(sim.particles(), s);
    ASSERT_EQ(listed, all.contacts) << "step " << step << ": the list misses " << all.contacts - listed
                                    << " touching pairs";
    max_contacts = std::max(max_contacts, all.contacts);
    seam += all.seam;
  }
  // The test means something only if the list was rebuilt and re-sorted many times with many
  // contacts.
  EXPECT_GT(sim.neighbour_builds(), 30);
  EXPECT_GT(max_contacts, 200u);
  if (periodic_x) EXPECT_GT(seam, 1000u);
  if (stream) EXPECT_GT(builds_with_both, 10u);  // fast and base-share particles in one list
}

}  // namespace

TEST(NeighbourList, MissesNoContactInAFallingPile) { check_list_complete(false, 1); }

TEST(NeighbourList, MissesNoContactAcrossAPeriodicSideOnTwoThreads) { check_list_complete(true, 2); }

TEST(NeighbourList, MissesNoContactWhereAFastStreamHitsAPileAtRest) { check_list_complete(false, 1, true); }

TEST(NeighbourList, MissesNoContactWhereAFastStreamHitsAPileAcrossAPeriodicSide) {
  check_list_complete(true, 2, true);
}

// The list holds exactly the pairs whose gap is below s_i + s_j, each particle's share of the skin
// from its speed at the build (Settings::skin_steps): the cells the scan skips as too far (a cell
// box at least r_i + r_max + s_i + s_max from x_i) hide no listed pair. Radii 20-26 mm on a
// jittered 57 mm lattice, so that many gaps sit close to the cutoffs; half the particles fast.
TEST(NeighbourList, ListsExactlyThePairsWithinTheirSkinShares) {
  Settings s = test::box_settings(1e-4);
  s.gravity = Vec3::Zero();
  s.domain_lo = Vec3(-0.3, -0.3, -0.3);
  s.domain_hi = Vec3(0.3, 0.3, 0.3);
  s.skin = 0.01;         // s0 = 5 mm
  s.skin_steps = 200;    // s_i = |v_i| x 0.02 s, clamped to [s0, 3 s0] (the cell is 62 mm: no tighter cap)
  s.skin_cap = 3;
  Simulation sim(s, test::table(0.3, 0.5, 0.1));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  for (int ix = 0; ix < 9; ++ix)
    for (int iy = 0; iy < 9; ++iy)
      for (int iz = 0; iz < 9; ++iz) {
        const Vec3 x(-0.23 + 0.057 * ix + 0.004 * u(rng), -0.23 + 0.057 * iy + 0.004 * u(rng),
                     -0.23 + 0.057 * iz + 0.004 * u(rng));
        const double r = 0.023 + 0.003 * u(rng);
        const Vec3 v = (u01(rng) < 0.5 ? 0.1 : 0.8) * Vec3(u(rng), u(rng), u(rng));
        sim.add_particle(x, v, Vec3::Zero(), r, 0);
      }
  const Particles p0 = sim.particles();  // the state the first build lists
  sim.step(1);
  ASSERT_EQ(sim.neighbour_builds(), 1);
  const double s0 = 0.5 * s.skin;
  auto share = [&](std::size_t i) { return std::clamp(p0.v[i].norm() * s.dt * s.skin_steps, s0, 3 * s0); };
  std::size_t expected = 0, near_cutoff = 0, fast = 0;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    fast += share(i) > s0;
    for (std::size_t j = i + 1; j < p0.size(); ++j) {
      const double gap = (p0.x[i] - p0.x[j]).norm() - p0.radius[i] - p0.radius[j];
      const double reach = share(i) + share(j);
      expected += gap < reach;
      near_cutoff += std::fabs(gap - reach) < 2e-3;
    }
  }
  EXPECT_EQ(sim.pair_count(), expected);
  EXPECT_EQ(sim.fast_particles(), fast);
  // The test means something only if many gaps lie within 2 mm of their cutoff and both kinds
  // of particle are there.
  EXPECT_GT(near_cutoff, 200u);
  EXPECT_GT(expected, 1000u);
  EXPECT_GT(fast, 100u);
  EXPECT_LT(fast, p0.size() - 100);
}
