// save_state / load_state continue a run bit for bit, contact history included.
#include <gtest/gtest.h>

#include <memory>

#include "helpers.h"

using namespace cs::dem;

namespace {
void build(Simulation& sim) {
  WallGroup box;
  box.name = "box";
  box.material = 1;
  box.planes = {{Vec3::Zero(), Vec3::UnitX()}, {Vec3(0.4, 0, 0), -Vec3::UnitX()}, {Vec3::Zero(), Vec3::UnitY()},
                {Vec3(0, 0.3, 0), -Vec3::UnitY()}};
  box.add_polygon({Vec3(0, 0, 0), Vec3(0.4, 0, 0), Vec3(0.4, 0.3, 0), Vec3(0, 0.3, 0)});  // triangle floor
  sim.add_wall_group(box);
}
Settings settings() {
  Settings s = test::box_settings(2e-5);
  s.domain_lo = Vec3(-0.05, -0.05, -0.05);
  s.domain_hi = Vec3(0.45, 0.35, 0.8);
  s.threads = 2;
  s.sort_every = 2;
  return s;
}
void fill(Simulation& sim) {
  std::uint64_t seed = 99;
  auto rnd = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 6; ++k)
        sim.add_particle(Vec3(0.03 + 0.055 * i + 0.004 * rnd(), 0.03 + 0.055 * j + 0.004 * rnd(), 0.03 + 0.06 * k),
                         Vec3(rnd() - 0.5, rnd() - 0.5, 0), Vec3::Zero(), 0.025, 0);
}
// The box filled and stepped 3000 steps: particles in contact with each other and the walls.
std::unique_ptr<Simulation> settled_bed(const MaterialTable& t) {
  auto a = std::make_unique<Simulation>(settings(), t);
  build(*a);
  fill(*a);
  a->step(3000);
  return a;
}

// A fresh engine with the same walls, continuing from `mid`.
std::unique_ptr<Simulation> loaded(const MaterialTable& t, const EngineState& mid) {
  auto b = std::make_unique<Simulation>(settings(), t);
  build(*b);
  b->load_state(mid);
  return b;
}

// Same particles, same order, positions and spins equal to the last bit.
void expect_same_particles(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    ASSERT_EQ(a.particles().id[i], b.particles().id[i]);
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(a.particles().x[i][c], b.particles().x[i][c]) << "particle " << i;
      ASSERT_EQ(a.particles().omega[i][c], b.particles().omega[i][c]) << "particle " << i;
    }
  }
}

// `a` stepped on from `mid` (a state it saved just now) and a fresh engine loaded from `mid`,
// stepped alike: the same particles to the last bit, after the same list builds.
void expect_continuation_bit_for_bit(const MaterialTable& t, Simulation& a, const EngineState& mid) {
  a.step(3000);
  auto b = loaded(t, mid);
  b->step(3000);
  expect_same_particles(a, *b);
  EXPECT_EQ(a.neighbour_builds(), b->neighbour_builds());
}
}  // namespace

TEST(Restart, SavedStateContinuesBitForBit) {
  MaterialTable t = test::table(0.3, 0.7, 0.6);
  auto bed = settled_bed(t);
  Simulation& a = *bed;
  const EngineState mid = a.save_state();
  ASSERT_FALSE(mid.contacts.empty());
  expect_continuation_bit_for_bit(t, a, mid);
}

TEST(Restart, DroppingTheHistoryChangesTheRun) {
  // The history matters (so the bit-identity above is a real check).
  MaterialTable t = test::table(0.3, 0.7, 0.6);
  auto bed = settled_bed(t);
  Simulation& a = *bed;
  EngineState mid = a.save_state();
  a.step(3000);
  mid.contacts.clear();
  auto run_b = loaded(t, mid);
  Simulation& b = *run_b;
  b.step(3000);
  double diff = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i) diff += (a.particles().x[i] - b.particles().x[i]).norm();
  EXPECT_GT(diff, 0.0);
}

TEST(Restart, StateSavedRightAfterAnInsertionKeepsTheHistories) {
  // A particle added between steps makes the next step build its list afresh; a state saved at
  // that moment (a checkpoint that falls on an insertion) must still carry the contact histories
  // of the pairs listed so far, and continue bit for bit.
  MaterialTable t = test::table(0.3, 0.7, 0.6);
  auto bed = settled_bed(t);
  Simulation& a = *bed;
  a.add_particle(Vec3(0.2, 0.15, 0.6), Vec3::Zero(), Vec3::Zero(), 0.025, 0);
  const EngineState mid = a.save_state();
  ASSERT_TRUE(mid.x_at_build.empty());  // the case under test: the list is due for a build
  ASSERT_FALSE(mid.contacts.empty());
  // Saved again straight after a load (before any step), the histories are still there.
  EXPECT_EQ(loaded(t, mid)->save_state().contacts.size(), mid.contacts.size());
  expect_continuation_bit_for_bit(t, a, mid);
}

TEST(Restart, FastParticlesKeepTheirSkinSharesThroughARestart) {
  // Particles thrown at the bed get a larger share of the skin at a build (Settings::skin_steps);
  // a state saved between builds carries those shares, and the continued run reproduces the list
  // and the run bit for bit.
  MaterialTable t = test::table(0.3, 0.7, 0.6);
  auto bed = settled_bed(t);
  Simulation& a = *bed;
  for (int q = 0; q < 12; ++q)
    a.add_particle(Vec3(0.05 + 0.03 * q, 0.15, 0.55), Vec3(0, 0, -9.0), Vec3::Zero(), 0.02, 0);
  a.step(40);
  ASSERT_GT(a.fast_particles(), 0u);
  const EngineState mid = a.save_state();
  ASSERT_FALSE(mid.x_at_build.empty());  // saved between builds: the saved list is rebuilt as it was
  ASSERT_EQ(mid.skin_at_build.size(), mid.particles.size());
  expect_continuation_bit_for_bit(t, a, mid);
}
