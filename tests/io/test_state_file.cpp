// Restart state files: every field of an EngineState round-trips bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "common/error.h"
#include "common/files.h"
#include "io/particle_file.h"
#include "io/snapshot.h"
#include "io/state_file.h"
#include "io_test_util.h"

using namespace cs::io;
using cs::dem::EngineState;
using cs::dem::Vec3;
using cs::io::test::TempDir;

static bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
static bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}

static EngineState make_state() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  auto r3 = [&] { return Vec3(u(rng), u(rng) * 1e-9, u(rng) * 1e9); };
  EngineState s;
  s.time = 1.0 / 3.0;
  s.step = 33333;
  s.next_id = 1234567890123LL;
  for (int i = 0; i < 25; ++i) {
    s.particles.add(i * 3, r3(), r3(), r3(), 0.025 + 1e-4 * u(rng), 4800, i % 2);
    s.particles.f.back() = r3();
    s.particles.torque.back() = r3();
    s.x_at_build.push_back(r3());
    s.skin_at_build.push_back(0.00625 * (1 + std::abs(u(rng))));
  }
  s.particles.x[3] = Vec3(-0.0, std::numeric_limits<double>::denorm_min(), std::nextafter(1.0, 2.0));
  for (int k = 0; k < 40; ++k) {
    cs::dem::SavedContact c;
    c.a = k;
    c.b = k % 3 == 0 ? -(1 + cs::dem::Simulation::wall_key(2, k)) : k + 1;
    c.h.shear = r3();
    c.h.roll = r3();
    s.contacts.push_back(c);
  }
  s.wall_active = {1, 0, 1, 1};
  s.builds = 77;
  s.wall_time_at_build = 0.3;
  s.lost = 5;
  return s;
}

TEST(StateFile, RoundTripIsBitForBit) {
  TempDir d("state");
  const EngineState s = make_state();
  save_state(d / "r.state.h5", s);
  EXPECT_TRUE(is_state_file(d / "r.state.h5"));
  const EngineState t = load_state(d / "r.state.h5");
  EXPECT_TRUE(same_bits(s.time, t.time));
  EXPECT_EQ(s.step, t.step);
  EXPECT_EQ(s.next_id, t.next_id);
  EXPECT_EQ(s.builds, t.builds);
  EXPECT_TRUE(same_bits(s.wall_time_at_build, t.wall_time_at_build));
  EXPECT_EQ(s.lost, t.lost);
  const auto &p = s.particles, &q = t.particles;
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(same_bits(p.x[i], q.x[i]));
    EXPECT_TRUE(same_bits(p.v[i], q.v[i]));
    EXPECT_TRUE(same_bits(p.omega[i], q.omega[i]));
    EXPECT_TRUE(same_bits(p.f[i], q.f[i]));
    EXPECT_TRUE(same_bits(p.torque[i], q.torque[i]));
    EXPECT_TRUE(same_bits(p.radius[i], q.radius[i]));
    EXPECT_TRUE(same_bits(p.mass[i], q.mass[i]));
    EXPECT_TRUE(same_bits(p.inv_mass[i], q.inv_mass[i]));
    EXPECT_TRUE(same_bits(p.inv_inertia[i], q.inv_inertia[i]));
    EXPECT_TRUE(same_bits(s.x_at_build[i], t.x_at_build[i]));
    EXPECT_TRUE(same_bits(s.skin_at_build[i], t.skin_at_build[i]));
  }
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.material, q.material);
  ASSERT_EQ(s.contacts.size(), t.contacts.size());
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    EXPECT_EQ(s.contacts[k].a, t.contacts[k].a);
    EXPECT_EQ(s.contacts[k].b, t.contacts[k].b);
    EXPECT_TRUE(same_bits(s.contacts[k].h.shear, t.contacts[k].h.shear));
    EXPECT_TRUE(same_bits(s.contacts[k].h.roll, t.contacts[k].h.roll));
  }
  EXPECT_EQ(s.wall_active, t.wall_active);
  // A state file is also a particle file.
  auto f = read_particles(d / "r.state.h5");
  EXPECT_EQ(f.size(), 25u);
  EXPECT_EQ(f.time, s.time);
}

TEST(StateFile, EmptyStateAndForeignFiles) {
  TempDir d("state2");
  save_state(d / "e.h5", EngineState{});
  auto t = load_state(d / "e.h5");
  EXPECT_TRUE(t.particles.empty());
  EXPECT_TRUE(t.contacts.empty());
  EXPECT_THROW(load_state(d / "missing.h5"), cs::InputError);
  write_single(d / "snap.h5", cs::io::test::random_frame(3, 1, 0));
  EXPECT_FALSE(is_state_file(d / "snap.h5"));
  EXPECT_THROW(load_state(d / "snap.h5"), cs::InputError);
}
