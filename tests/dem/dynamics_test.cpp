// Engine dynamics against analytic answers (issue 2, acceptance 2-7).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"

using namespace cs::dem;

namespace {

double restitution_pair(double e) {
  MaterialTable t = test::table(e, 0.5, 0.0);
  Simulation sim(test::box_settings(1e-6, Vec3::Zero()), t);
  const double r = 0.025, v = 1.0;
  sim.add_particle(Vec3(-0.03, 0, 1), Vec3(v, 0, 0), Vec3::Zero(), r, 0);
  sim.add_particle(Vec3(0.03, 0, 1), Vec3(-v, 0, 0), Vec3::Zero(), r, 0);
  for (int k = 0; k < 200 && sim.particles().x[1].x() - sim.particles().x[0].x() < 0.2; ++k) sim.step(100);
  return (sim.particles().v[1].x() - sim.particles().v[0].x()) / (2 * v);
}

double restitution_wall(double e) {
  MaterialTable t = test::table(e, 0.5, 0.0);
  Simulation sim(test::box_settings(1e-6, Vec3::Zero()), t);
  sim.add_wall_group(test::floor_plane());
  const double r = 0.025, v = 1.0;
  sim.add_particle(Vec3(0, 0, r + 0.005), Vec3(0, 0, -v), Vec3::Zero(), r, 0);
  for (int k = 0; k < 200 && sim.particles().x[0].z() < r + 0.01; ++k) sim.step(100);
  return sim.particles().v[0].z() / v;
}

}  // namespace

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, HeadOnParticlePair) {
  const double e = GetParam();
  EXPECT_NEAR(restitution_pair(e), e, 0.02 * e);
}

TEST_P(Restitution, HeadOnParticleWall) {
  const double e = GetParam();
  EXPECT_NEAR(restitution_wall(e), e, 0.02 * e);
}

INSTANTIATE_TEST_SUITE_P(Issue2, Restitution, ::testing::Values(0.3, 0.5, 0.9));

TEST(Resting, StaticOverlapIsHertz) {
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  Simulation sim(test::box_settings(1e-5), t);
  sim.add_wall_group(test::floor_plane());
  const double r = 0.025;
  sim.add_particle(Vec3(0, 0, r), Vec3::Zero(), Vec3::Zero(), r, 0);
  sim.step(50000);  // 0.5 s: the bounce has died out
  const auto& p = sim.particles();
  const double W = p.mass[0] * 9.81;
  const double d_expected = test::hertz_static_overlap(W, t.pair(0, 1).Ystar, r);
  const double d = r - p.x[0].z();
  EXPECT_NEAR(d, d_expected, 0.01 * d_expected);
  EXPECT_LT(std::fabs(p.v[0].z()), 1e-4);
}

TEST(Rolling, SlideToRollAtFiveSevenths) {
  const double mu = 0.3, v0 = 2.0, g = 9.81, r = 0.025;
  MaterialTable t = test::table(0.3, mu, 0.0);
  Simulation sim(test::box_settings(1e-5), t);
  sim.add_wall_group(test::floor_plane());
  // Start at the static overlap so no bounce disturbs the slide.
  const double m = 4800 * 4.0 / 3.0 * kPi * r * r * r;
  const double d0 = test::hertz_static_overlap(m * g, t.pair(0, 1).Ystar, r);
  sim.add_particle(Vec3(-1.5, 0, r - d0), Vec3(v0, 0, 0), Vec3::Zero(), r, 0);
  double t_roll = -1;
  const double cr = r - 0.5 * d0;  // LIGGGHTS' contact radius
  for (int k = 0; k < 40000; ++k) {
    sim.step(1);
    const auto& p = sim.particles();
    const double slip = p.v[0].x() - cr * p.omega[0].y();
    if (t_roll < 0 && std::fabs(slip) < 1e-3 * v0) t_roll = sim.time();
  }
  EXPECT_NEAR(sim.particles().v[0].x(), 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  const double t_expected = 2.0 * v0 / (7.0 * mu * g);
  EXPECT_NEAR(t_roll, t_expected, 0.02 * t_expected);
}

namespace {
// A sphere on an incline: the plane z = 0 with gravity tilted by theta about y.
struct InclineRun {
  double displacement, displacement_half, speed, accel_late;
};
InclineRun incline(double theta_deg, double mu_s, double mu_r, double seconds) {
  const double th = deg2rad(theta_deg), g = 9.81, r = 0.025;
  MaterialTable t = test::table(0.3, mu_s, mu_r);
  Settings s = test::box_settings(1e-5, Vec3(g * std::sin(th), 0, -g * std::cos(th)));
  s.domain_lo = Vec3(-5, -1, -1);
  s.domain_hi = Vec3(20, 1, 1);
  Simulation sim(s, t);
  sim.add_wall_group(test::floor_plane());
  const double m = 4800 * 4.0 / 3.0 * kPi * r * r * r;
  const double d0 = test::hertz_static_overlap(m * g * std::cos(th), t.pair(0, 1).Ystar, r);
  sim.add_particle(Vec3(0, 0, r - d0), Vec3::Zero(), Vec3::Zero(), r, 0);
  const int n = static_cast<int>(seconds / 1e-5);
  sim.step(n / 2);
  const double v1 = sim.particles().v[0].x(), t1 = sim.time(), x1 = sim.particles().x[0].x();
  sim.step(n - n / 2);
  const double v2 = sim.particles().v[0].x(), t2 = sim.time();
  return {sim.particles().x[0].x(), x1, v2, (v2 - v1) / (t2 - t1)};
}
}  // namespace

TEST(Rolling, InclineHeldByRollingFriction) {
  // tan(20 deg) = 0.364 < mu_r = 0.5 < mu_s: the sphere stays put.
  // Only the elastic deflection of the tangential and rolling springs (~0.1 mm) is allowed,
  // and it must have stopped growing: no rolling between 0.5 s and 1 s.
  auto r = incline(20, 0.8, 0.5, 1.0);
  EXPECT_LT(std::fabs(r.displacement), 5e-4);
  EXPECT_LT(std::fabs(r.displacement - r.displacement_half), 1e-5);
  EXPECT_LT(std::fabs(r.speed), 1e-4);
  // Free rolling over the same second would have gone 0.5 * 5/7 g sin(20 deg) = 1.2 m.
}

TEST(Rolling, InclineAcceleratesAtFiveSeventhsReduced) {
  // tan(20 deg) = 0.364 > mu_r = 0.1: a = 5/7 g (sin theta - mu_r cos theta).
  const double th = deg2rad(20), mu_r = 0.1;
  auto r = incline(20, 0.8, mu_r, 1.0);
  const double a = 5.0 / 7.0 * 9.81 * (std::sin(th) - mu_r * std::cos(th));
  EXPECT_NEAR(r.accel_late, a, 0.03 * a);
}

namespace {
// A floor plane turned about the y axis through the origin at `rate` [rad/s] from t = 0.2 s (angle
// -rate (t - 0.2)), and a sphere of radius r resting on it at the origin with its static overlap.
void sphere_on_a_turning_floor(Simulation& sim, const MaterialTable& t, double r, double g, double rate) {
  WallGroup plane = test::floor_plane();
  plane.motion.axis_point = Vec3::Zero();
  plane.motion.axis = Vec3::UnitY();
  plane.motion.angle = [rate](double tt) { return tt < 0.2 ? 0.0 : -rate * (tt - 0.2); };
  plane.motion.angular_rate = [rate](double tt) { return tt < 0.2 ? 0.0 : -rate; };
  sim.add_wall_group(plane);
  const double m = 4800 * 4.0 / 3.0 * kPi * r * r * r;
  const double d0 = test::hertz_static_overlap(m * g, t.pair(0, 1).Ystar, r);
  sim.add_particle(Vec3(0, 0, r - d0), Vec3::Zero(), Vec3::Zero(), r, 0);
}
}  // namespace

TEST(Rolling, TiltedPlaneStartsRollingAtAtanMuR) {
  // A plane tilted slowly about an axis through the sphere's contact point: the sphere starts
  // to roll at theta = atan(mu_r) (mu_r < mu_s).
  const double mu_r = 0.2, mu_s = 0.6, r = 0.025, g = 9.81, rate = deg2rad(2.0);
  MaterialTable t = test::table(0.3, mu_s, mu_r);
  Settings s = test::box_settings(5e-5);
  Simulation sim(s, t);
  // Rotation about +y by -theta lifts the -x side: the sphere rolls towards +x... either way.
  sphere_on_a_turning_floor(sim, t, r, g, rate);
  double onset = -1;
  while (sim.time() < 8.0 && onset < 0) {
    sim.step(20);
    const double th = sim.time() < 0.2 ? 0.0 : rate * (sim.time() - 0.2);
    // Speed of the centre relative to the plane's material point under it.
    const Vec3 vrel = sim.particles().v[0] - sim.wall_velocity(0, sim.particles().x[0]);
    // Ignore the transient of the sudden start of the tilt (the first 2 degrees).
    if (rad2deg(th) > 2.0 && vrel.norm() > 1e-3) onset = rad2deg(th);
  }
  EXPECT_NEAR(onset, rad2deg(std::atan(mu_r)), 0.5);
}

TEST(Rolling, AGrainOnATurningWallTurnsWithItOnlyWhenTheWallsSpinIsSubtracted) {
  // A plane turned slowly (0.05 rad/s, 1.1 deg in all: far below tan^-1 mu_r) about an axis through
  // the resting sphere's contact point. The sphere's contact with the plane is a rolling contact
  // whose two bodies turn at different rates unless the sphere turns with the plane. With the
  // wall's spin subtracted (rolling_at_walls = "relative-spin") the rolling spring winds with the
  // plane's turn and carries the sphere round with it: its spin ends within 10 % of the plane's.
  // As LIGGGHTS 3.8 takes it (the particle's own spin), the spring sees no relative rotation
  // while the sphere is still, and the sphere stays still: its spin under 10 % of the plane's.
  const double mu_r = 0.6, mu_s = 0.6, r = 0.025, g = 9.81, rate = 0.05;
  for (bool subtracted : {false, true}) {
    MaterialTable t = test::table(0.3, mu_s, mu_r);
    t.set_wall_spin_subtracted(subtracted);
    Settings s = test::box_settings(5e-5);
    Simulation sim(s, t);
    sphere_on_a_turning_floor(sim, t, r, g, rate);
    while (sim.time() < 0.6) sim.step(20);
    const double spin = sim.particles().omega[0].y(), wall = -rate;
    if (subtracted)
      EXPECT_NEAR(spin, wall, 0.1 * rate) << "relative spin";
    else
      EXPECT_NEAR(spin, 0.0, 0.1 * rate) << "particle spin (LIGGGHTS 3.8)";
    EXPECT_EQ(t.wall_spin_subtracted(), subtracted);
  }
}

TEST(Energy, ElasticFrictionlessGasInABox) {
  // e = 1, mu = 0: total energy (kinetic + rotational + elastic) within 0.1% over 1e5 steps.
  MaterialTable t = test::table(1.0, 0.0, 0.0);
  Settings s = test::box_settings(1e-5, Vec3::Zero());
  s.domain_lo = Vec3(-0.1, -0.1, -0.1);
  s.domain_hi = Vec3(0.6, 0.6, 0.6);
  Simulation sim(s, t);
  WallGroup box;
  box.name = "box";
  box.material = 1;
  for (int a = 0; a < 3; ++a) {
    Vec3 n = Vec3::Zero();
    n[a] = 1;
    box.planes.push_back({Vec3::Zero(), n});
    box.planes.push_back({Vec3::Constant(0.5), -n});
  }
  sim.add_wall_group(box);
  std::uint64_t seed = 12345;
  auto rnd = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        sim.add_particle(Vec3(0.06 + 0.12 * i, 0.06 + 0.12 * j, 0.06 + 0.12 * k),
                         Vec3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 2.0, Vec3::Zero(), 0.025, 0);
  auto energy = [&]() {
    const auto& p = sim.particles();
    double E = sim.stats().kinetic_energy;
    const double Ys = t.pair(0, 0).Ystar;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double d = p.radius[i] + p.radius[j] - (p.x[i] - p.x[j]).norm();
        if (d > 0) E += 8.0 / 15.0 * Ys * std::sqrt(p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j])) * std::pow(d, 2.5);
      }
      for (int a = 0; a < 3; ++a)
        for (double wall : {0.0, 0.5}) {
          const double d = p.radius[i] - std::fabs(p.x[i][a] - wall);
          if (d > 0) E += 8.0 / 15.0 * t.pair(0, 1).Ystar * std::sqrt(p.radius[i]) * std::pow(d, 2.5);
        }
    }
    return E;
  };
  const double E0 = energy();
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    sim.step(1000);
    worst = std::max(worst, std::fabs(energy() - E0) / E0);
  }
  EXPECT_EQ(sim.lost(), 0);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(sim.neighbour_builds(), 1);  // the list was rebuilt: the test exercises history carry-over
}
