// Triangle walls, periodic boundaries, determinism and bad input (issue 2, acceptance 8-11).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "helpers.h"
#include "io/stl.h"

using namespace cs::dem;
namespace fs = std::filesystem;

TEST(Mesh, RollingAcrossASharedEdgeKeepsTheNormalForceContinuous) {
  // A square floor made of two triangles sharing the diagonal x = y; the sphere rolls across it.
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  Simulation sim(test::box_settings(1e-5), t);
  WallGroup g;
  g.name = "mesh floor";
  g.material = 1;
  g.add_polygon({Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)});
  ASSERT_EQ(g.triangles.size(), 2u);
  sim.add_wall_group(g);
  const double r = 0.025;
  const double m = 4800 * 4.0 / 3.0 * kPi * r * r * r;
  const double d0 = test::hertz_static_overlap(m * 9.81, t.pair(0, 1).Ystar, r);
  // Rolling without slip along +x at y = -0.3 (crosses the diagonal at x = -0.3).
  const double v = 0.5;
  sim.add_particle(Vec3(-0.6, -0.3, r - d0), Vec3(v, 0, 0), Vec3(0, v / (r - d0 / 2), 0), r, 0);
  sim.step(20000);  // settle the small bounce: 0.2 s
  double fmin = 1e9, fmax = -1e9;
  bool crossed = false;
  while (sim.particles().x[0].x() < 0.2) {
    sim.step(10);
    const double Fn = sim.particles().f[0].z() + m * 9.81;  // wall force = total - weight
    fmin = std::min(fmin, Fn);
    fmax = std::max(fmax, Fn);
    crossed |= sim.particles().x[0].x() > -0.3;
  }
  EXPECT_TRUE(crossed);
  const double W = m * 9.81;
  EXPECT_LT((fmax - fmin) / W, 0.01) << "min " << fmin << " max " << fmax << " weight " << W;
  EXPECT_NEAR(0.5 * (fmax + fmin), W, 0.01 * W);
}

namespace {
std::vector<WallTriangle> box_triangles(double L) {
  // 12 triangles of the cube [0, L]^3.
  std::vector<Vec3> c;
  for (int k = 0; k < 8; ++k) c.push_back(Vec3(k & 1 ? L : 0, k & 2 ? L : 0, k & 4 ? L : 0));
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  std::vector<WallTriangle> tris;
  for (auto& f : faces) {
    tris.push_back({c[f[0]], c[f[1]], c[f[2]], 0});
    tris.push_back({c[f[0]], c[f[2]], c[f[3]], 0});
  }
  return tris;
}

std::vector<Vec3> bounce_in_box(bool mesh, const fs::path& stl) {
  MaterialTable t = test::table(0.5, 0.3, 0.1);
  Settings s = test::box_settings(1e-5);
  s.domain_lo = Vec3(-0.1, -0.1, -0.1);
  s.domain_hi = Vec3(0.5, 0.5, 0.5);
  Simulation sim(s, t);
  WallGroup g;
  g.name = "box";
  g.material = 1;
  const double L = 0.4;
  if (mesh) {
    g.add_mesh(cs::io::read_stl(stl));
  } else {
    for (int a = 0; a < 3; ++a) {
      Vec3 n = Vec3::Zero();
      n[a] = 1;
      g.planes.push_back({Vec3::Zero(), n});
      g.planes.push_back({Vec3::Constant(L), -n});
    }
  }
  sim.add_wall_group(g);
  sim.add_particle(Vec3(0.2, 0.15, 0.3), Vec3(1.3, 0.7, -0.4), Vec3(3, -2, 1), 0.025, 0);
  std::vector<Vec3> traj;
  for (int k = 0; k < 100; ++k) {
    sim.step(1000);
    traj.push_back(sim.particles().x[0]);
  }
  return traj;
}
}  // namespace

TEST(Mesh, StlBoxGivesTheSameTrajectoryAsSixPlanes) {
  const fs::path stl = fs::temp_directory_path() / "cargoslip_box_test.stl";
  cs::io::write_stl(stl, box_triangles(0.4));
  const auto planes = bounce_in_box(false, stl);
  const auto mesh = bounce_in_box(true, stl);
  double worst = 0;
  for (std::size_t k = 0; k < planes.size(); ++k) worst = std::max(worst, (planes[k] - mesh[k]).norm());
  EXPECT_LT(worst, 1e-6) << "the mesh box and the plane box diverge by " << worst << " m";
  // The particle did hit walls (the trajectory is not a free flight).
  EXPECT_GT((planes.back() - Vec3(0.2, 0.15, 0.3)).norm(), 0.01);
  fs::remove(stl);
}

TEST(Periodic, ParticlesInteractAcrossTheBoundary) {
  // Two spheres either side of the periodic x boundary approach each other through it:
  // e = 1 head-on equal masses swap velocities.
  MaterialTable t = test::table(1.0, 0.0, 0.0);
  Settings s = test::box_settings(1e-6, Vec3::Zero());
  s.domain_lo = Vec3(0, 0, 0);
  s.domain_hi = Vec3(1, 1, 1);
  s.periodic = {true, false, false};
  Simulation sim(s, t);
  sim.add_particle(Vec3(0.04, 0.5, 0.5), Vec3(-1, 0, 0), Vec3::Zero(), 0.025, 0);
  sim.add_particle(Vec3(0.96, 0.5, 0.5), Vec3(1, 0, 0), Vec3::Zero(), 0.025, 0);
  sim.step(60000);
  const auto& p = sim.particles();
  EXPECT_EQ(sim.lost(), 0);
  EXPECT_NEAR(p.v[0].x(), 1.0, 1e-3);
  EXPECT_NEAR(p.v[1].x(), -1.0, 1e-3);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(p.x[i].x(), 0.0);
    EXPECT_LT(p.x[i].x(), 1.0);
  }
}

namespace {
std::vector<Vec3> random_bed(int threads, std::uint64_t seed) {
  MaterialTable t = test::table(0.3, 0.7, 0.6);
  Settings s = test::box_settings(1e-5);
  s.domain_lo = Vec3(-0.05, -0.05, -0.05);
  s.domain_hi = Vec3(0.55, 0.35, 1.0);
  s.threads = threads;
  s.sort_every = 3;
  Simulation sim(s, t);
  WallGroup box;
  box.name = "box";
  box.material = 1;
  box.planes = {{Vec3::Zero(), Vec3::UnitX()}, {Vec3(0.5, 0, 0), -Vec3::UnitX()},
                {Vec3::Zero(), Vec3::UnitY()}, {Vec3(0, 0.3, 0), -Vec3::UnitY()},
                {Vec3::Zero(), Vec3::UnitZ()}};
  sim.add_wall_group(box);
  auto rnd = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 8; ++k)
        sim.add_particle(Vec3(0.03 + 0.055 * i + 0.004 * rnd(), 0.03 + 0.055 * j + 0.004 * rnd(), 0.03 + 0.06 * k),
                         Vec3(rnd() - 0.5, rnd() - 0.5, 0), Vec3::Zero(), 0.025, 0);
  sim.step(5000);
  std::vector<Vec3> out(sim.particles().size());
  for (std::size_t i = 0; i < out.size(); ++i) out[sim.particles().id[i]] = sim.particles().x[i];
  return out;
}
}  // namespace

TEST(Determinism, SameSeedSameThreadsBitIdentical) {
  const auto a = random_bed(2, 7), b = random_bed(2, 7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a[i][c], b[i][c]) << "particle " << i;
  const auto c1 = random_bed(1, 7), c2 = random_bed(1, 7);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(c1[i][c], c2[i][c]) << "particle " << i << " (1 thread)";
  // A different seed gives a different bed (the test can fail).
  const auto d = random_bed(2, 8);
  EXPECT_NE(a[0].x(), d[0].x());
}

TEST(BadInput, MaterialsAndTimeStep) {
  auto msg = [](auto&& f) {
    try {
      f();
    } catch (const cs::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MaterialTable t;
  Material m = test::ore();
  m.youngs_modulus = -1e7;
  EXPECT_NE(msg([&] { t.add(m); }).find("youngs_modulus = -1e+07"), std::string::npos);
  m = test::ore();
  m.poisson_ratio = 0.5;
  EXPECT_NE(msg([&] { t.add(m); }).find("poisson_ratio = 0.5"), std::string::npos);
  m = test::ore();
  m.restitution = 0.0;
  EXPECT_NE(msg([&] { t.add(m); }).find("restitution = 0"), std::string::npos);
  m.restitution = 1.2;
  EXPECT_NE(msg([&] { t.add(m); }).find("restitution = 1.2"), std::string::npos);
  m = test::ore();
  m.friction = -0.1;
  EXPECT_NE(msg([&] { t.add(m); }).find("friction = -0.1"), std::string::npos);
  // dt above the limit (Rayleigh time of a 50 mm ore sphere is about 3e-3 s).
  MaterialTable ok = test::table(0.3, 0.5, 0.0);
  Simulation sim(test::box_settings(2e-3), ok);
  sim.add_particle(Vec3(0, 0, 1), Vec3::Zero(), Vec3::Zero(), 0.025, 0);
  EXPECT_NE(msg([&] { sim.step(1); }).find("dt = 0.002"), std::string::npos);
  EXPECT_NE(msg([&] { Simulation s2(test::box_settings(-1e-5), ok); }).find("dt = -1e-05"), std::string::npos);
}

TEST(BadInput, MissingOrCorruptStl) {
  auto msg = [](const fs::path& p) {
    try {
      cs::io::read_stl(p);
    } catch (const cs::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const fs::path missing = fs::temp_directory_path() / "cargoslip_no_such.stl";
  EXPECT_NE(msg(missing).find("cargoslip_no_such.stl"), std::string::npos);
  const fs::path bad = fs::temp_directory_path() / "cargoslip_corrupt.stl";
  {
    std::ofstream(bad) << "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0\n";
  }
  EXPECT_NE(msg(bad).find("cargoslip_corrupt.stl"), std::string::npos);
  {
    std::ofstream out(bad, std::ios::binary);
    std::string header(80, ' ');
    out << header;
    std::uint32_t n = 10;
    out.write(reinterpret_cast<char*>(&n), 4);
    out << "short";
  }
  EXPECT_NE(msg(bad).find("truncated"), std::string::npos);
  fs::remove(bad);
}

namespace {
// Spheres thrown at a floor at 4 m/s from staggered heights (one sphere per 10 cm, no pair
// contacts), each at the largest share of the skin the engine allows: a wall is listed for a
// particle when its gap is below s_i + skin/2, so a floor first seen farther away than skin must
// still be listed before the sphere reaches it. Returns the worst relative error of the rebound
// speed against e (Hertz-Mindlin's restitution does not depend on the speed).
double worst_rebound_error(bool mesh, double e) {
  Settings s = test::box_settings(5e-5, Vec3::Zero());
  s.skin_steps = 400;
  s.skin_cap = 8;
  Simulation sim(s, test::table(e, 0.5, 0.0));
  if (mesh) {
    WallGroup g;
    g.name = "floor";
    g.material = 1;
    g.add_polygon({Vec3(-1.5, -1.5, 0), Vec3(1.5, -1.5, 0), Vec3(1.5, 1.5, 0), Vec3(-1.5, 1.5, 0)});
    sim.add_wall_group(g);
  } else {
    sim.add_wall_group(test::floor_plane());
  }
  const double r = 0.025, v = 4.0;
  const int n = 24;
  for (int q = 0; q < n; ++q)
    sim.add_particle(Vec3(-1.2 + 0.1 * q, 0, r + 0.004 + 0.0025 * q), Vec3(0, 0, -v), Vec3::Zero(), r, 0);
  sim.step(1);
  EXPECT_EQ(sim.fast_particles(), static_cast<std::size_t>(n));  // the case under test
  sim.step(600);  // 30 ms: every sphere has hit the floor and left it
  double worst = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    EXPECT_GT(sim.particles().x[i].z(), r) << "particle " << sim.particles().id[i];
    worst = std::max(worst, std::abs(sim.particles().v[i].z() / v - e) / e);
  }
  return worst;
}
}  // namespace

TEST(Walls, FastSpheresSeeTheFloorInTimeAtTheLargestSkinShare) {
  EXPECT_LT(worst_rebound_error(false, 0.5), 0.05);
  EXPECT_LT(worst_rebound_error(true, 0.5), 0.05);
}
