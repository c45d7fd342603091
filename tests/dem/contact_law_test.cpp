// Contact law against analytic values: effective constants, Hertz force vs overlap, particle
// pairs and walls (issue 2, acceptance 1).
#include <gtest/gtest.h>

#include <vector>

#include "dem/contact_model.h"
#include "helpers.h"

using namespace cs::dem;

TEST(Material, CheckValuesOfTheIssue) {
  // Y = 1e7 Pa, nu = 0.3, e = 0.3: Y* = 5.49e6 Pa, G* = 1.13e6 Pa, beta = -0.358.
  EXPECT_NEAR(effective_youngs(1e7, 0.3, 1e7, 0.3), 5.49e6, 0.005e6);
  EXPECT_NEAR(effective_shear(1e7, 0.3, 1e7, 0.3), 1.13e6, 0.005e6);
  EXPECT_NEAR(beta_from_restitution(0.3), -0.358, 0.0005);
  EXPECT_DOUBLE_EQ(beta_from_restitution(1.0), 0.0);
}

TEST(HertzNormal, ForceAgainstOverlapNoVelocity) {
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  const PairCoefficients& c = t.pair(0, 0);
  for (double d : {1e-5, 1e-4, 1e-3}) {
    ContactKinematics k{Vec3::UnitZ(), d, 0.0125, 0.157, Vec3::Zero(), Vec3::Zero()};
    ContactHistory h;
    auto r = ContactModel::evaluate(k, c.law, 1e-5, false, h);
    const double expected = 4.0 / 3.0 * c.Ystar * std::sqrt(0.0125) * std::pow(d, 1.5);
    EXPECT_NEAR(r.normal_force, expected, 1e-12 * expected);
    EXPECT_NEAR(r.force.z(), expected, 1e-12 * expected);
  }
}

TEST(HertzNormal, DampingIsTheLiggghtsFormula) {
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  const PairCoefficients& c = t.pair(0, 0);
  const double d = 1e-4, R = 0.0125, m = 0.157, vn = -0.5;
  ContactKinematics k{Vec3::UnitZ(), d, R, m, Vec3(0, 0, vn), Vec3::Zero()};
  ContactHistory h;
  auto r = ContactModel::evaluate(k, c.law, 1e-5, false, h);
  const double Sn = 2 * c.Ystar * std::sqrt(R * d);
  const double gn = -2 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(Sn * m);
  EXPECT_NEAR(r.normal_force, 4.0 / 3.0 * c.Ystar * std::sqrt(R * d) * d - gn * vn, 1e-9);
}

TEST(HertzNormal, ParticlePairInEngine) {
  // Two spheres held at a fixed overlap (no gravity, one step at tiny dt): F = 4/3 Y* sqrt(R* d) d.
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  Settings s = test::box_settings(1e-9, Vec3::Zero());
  Simulation sim(s, t);
  const double r = 0.025, d = 2e-4;
  sim.add_particle(Vec3(0, 0, 1), Vec3::Zero(), Vec3::Zero(), r, 0);
  sim.add_particle(Vec3(2 * r - d, 0, 1), Vec3::Zero(), Vec3::Zero(), r, 0);
  sim.step(1);
  const double Fexp = 4.0 / 3.0 * t.pair(0, 0).Ystar * std::sqrt(r / 2 * d) * d;
  EXPECT_NEAR(-sim.particles().f[0].x(), Fexp, 1e-6 * Fexp);
  EXPECT_NEAR(sim.particles().f[1].x(), Fexp, 1e-6 * Fexp);
}

TEST(HertzNormal, ParticleWallInEngine) {
  // Wall contact: R* = R, and Y* mixes the particle with the wall's own material.
  MaterialTable t;
  t.add(test::ore());
  Material w = test::ore();
  w.name = "steel";
  w.youngs_modulus = 2e11;
  t.add(w);
  t.set_pair(0, 1, 0.3, 0.3, 0.0);
  Settings s = test::box_settings(1e-9, Vec3::Zero());
  Simulation sim(s, t);
  sim.add_wall_group(test::floor_plane());
  const double r = 0.025, d = 2e-4;
  sim.add_particle(Vec3(0, 0, r - d), Vec3::Zero(), Vec3::Zero(), r, 0);
  sim.step(1);
  const double Ys = effective_youngs(1e7, 0.3, 2e11, 0.3);
  const double Fexp = 4.0 / 3.0 * Ys * std::sqrt(r * d) * d;
  EXPECT_NEAR(sim.particles().f[0].z(), Fexp, 1e-6 * Fexp);
}

TEST(Tangential, CoulombTruncationAndReset) {
  MaterialTable t = test::table(0.3, 0.4, 0.0);
  const PairCoefficients& c = t.pair(0, 0);
  ContactKinematics k{Vec3::UnitZ(), 1e-4, 0.0125, 0.157, Vec3(1.0, 0, 0), Vec3::Zero()};
  ContactHistory h;
  ContactResult r{};
  for (int s = 0; s < 2000; ++s) r = ContactModel::evaluate(k, c.law, 1e-5, false, h);
  // Sliding: |Ft| = mu Fn and the stored displacement matches it.
  EXPECT_NEAR(r.tangential.norm(), 0.4 * r.normal_force, 1e-9 * r.normal_force);
  const double kt = 8 * c.Gstar * std::sqrt(0.0125 * 1e-4);
  EXPECT_NEAR(kt * h.shear.norm(), 0.4 * r.normal_force, 1e-9 * r.normal_force);
  EXPECT_LT(r.tangential.x(), 0);  // opposes the sliding
}

TEST(Rolling, Epsd2LimitAndSign) {
  MaterialTable t = test::table(0.3, 0.5, 0.6);
  const PairCoefficients& c = t.pair(0, 0);
  ContactKinematics k{Vec3::UnitZ(), 1e-4, 0.0125, 0.157, Vec3::Zero(), Vec3(5, 0, 3)};
  ContactHistory h;
  ContactResult r{};
  for (int s = 0; s < 5000; ++s) r = ContactModel::evaluate(k, c.law, 1e-5, false, h);
  EXPECT_NEAR(r.roll_torque.norm(), 0.6 * 0.0125 * r.normal_force, 1e-9);
  EXPECT_LT(r.roll_torque.x(), 0);              // opposes the relative rotation
  EXPECT_NEAR(r.roll_torque.z(), 0.0, 1e-15);   // the torsion part is removed
}

TEST(Rolling, Epsd2StoredTorqueTwistsAboutATurnedNormalUnlessTurnedIntoTheTangentPlane) {
  // Saturate the stored torque with the normal along z and the relative rotation along x, then
  // turn the normal 30 deg about y and hold the grains still (w_rel = 0). As LIGGGHTS 3.8 keeps
  // it, the stored torque (along x) now has a part sin 30 |M| along the new normal: a twist about
  // the contact that nothing resists. Turned into the new tangent plane first, it has none, and
  // its tangential part is the same as before.
  for (bool tangent : {false, true}) {
    MaterialTable t = test::table(0.3, 0.5, 0.6);
    t.set_rolling_torque_in_tangent_plane(tangent);
    const PairCoefficients& c = t.pair(0, 0);
    ContactKinematics k{Vec3::UnitZ(), 1e-4, 0.0125, 0.157, Vec3::Zero(), Vec3(5, 0, 0)};
    ContactHistory h;
    ContactResult r{};
    for (int s = 0; s < 5000; ++s) r = ContactModel::evaluate(k, c.law, 1e-5, false, h);
    const double M = r.roll_torque.norm();
    ASSERT_NEAR(M, 0.6 * 0.0125 * r.normal_force, 1e-9);
    const double a = 30.0 * kPi / 180.0;
    const Vec3 n(std::sin(a), 0.0, std::cos(a));
    ContactKinematics turned{n, 1e-4, 0.0125, 0.157, Vec3::Zero(), Vec3::Zero()};
    r = ContactModel::evaluate(turned, c.law, 1e-5, false, h);
    const Vec3 tangential = r.roll_torque - r.roll_torque.dot(n) * n;
    if (tangent) {
      EXPECT_NEAR(r.roll_torque.dot(n), 0.0, 1e-12 * M);
    } else {
      EXPECT_NEAR(std::fabs(r.roll_torque.dot(n)), std::sin(a) * M, 1e-9 * M);
    }
    EXPECT_NEAR(tangential.norm(), std::cos(a) * M, 1e-9 * M);
    EXPECT_EQ(t.rolling_torque_in_tangent_plane(), tangent);
  }
}

namespace {
// A rolling piece with no coefficients and no history (no rolling resistance): what a new
// sub-model needs is its own struct and the line that composes the law.
struct NoRolling {
  struct Coefficients {
    template <class F>
    void visit(F&&) {}
  };
  static constexpr int kCoefficients = 0;
  static Coefficients from(const PairProperties&) { return {}; }
  static constexpr int kHistory = 0;
  template <class V>
  struct History {
    template <class F>
    void visit(F&&) {}
    void flip() {}
    bool is_zero() const { return true; }
  };
  template <class V>
  static V torque(const ContactKinematicsT<V>&, const Coefficients&, double, double, double, History<V>&) {
    return V::Zero();
  }
};
}  // namespace

TEST(GranularModel, ALawComposedWithAnotherRollingPieceNeedsOnlyThatPiece) {
  // The paper's law at mu_r = 0 and the law composed with NoRolling give the same force and no
  // rolling torque; the composed law's counts follow from its pieces.
  using NoRollingLaw = GranularModel<HertzNormal, ViscoelasticDamping, MindlinTangentialHistory, NoRolling>;
  static_assert(NoRollingLaw::kHistory == 3 && NoRollingLaw::kCoefficients == 5);
  static_assert(ContactModel::kHistory == 6 && ContactModel::kCoefficients == 7);
  MaterialTable t = test::table(0.3, 0.5, 0.0);
  const PairCoefficients& c = t.pair(0, 0);
  const NoRollingLaw::Coefficients cn = NoRollingLaw::from(c);
  ContactKinematics k{Vec3::UnitZ(), 1e-4, 0.0125, 0.157, Vec3(0.2, -0.1, -0.3), Vec3(1, 2, 3)};
  ContactHistory h;
  NoRollingLaw::History<Vec3> hn;
  for (int s = 0; s < 50; ++s) {
    const ContactResult a = ContactModel::evaluate(k, c.law, 1e-5, false, h);
    const ContactResult b = NoRollingLaw::evaluate(k, cn, 1e-5, false, hn);
    EXPECT_EQ(a.force, b.force);
    EXPECT_EQ(a.roll_torque, Vec3::Zero());
    EXPECT_EQ(b.roll_torque, Vec3::Zero());
    EXPECT_EQ(h.shear, hn.shear);
  }
}

TEST(GranularModel, HistoryIsVisitedAsTheRestartFileStoresIt) {
  // The restart file (io/state_file.cpp) and the batches read a history through its visit: shear
  // xyz, then roll xyz; flip negates both (the pair seen from the other particle).
  ContactHistory h;
  h.shear = Vec3(1, 2, 3);
  h.roll = Vec3(4, 5, 6);
  std::vector<double> seen;
  h.visit([&](double& v) { seen.push_back(v); });
  EXPECT_EQ(seen, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_FALSE(h.is_zero());
  h.flip();
  EXPECT_EQ(h.shear, Vec3(-1, -2, -3));
  EXPECT_EQ(h.roll, Vec3(-4, -5, -6));
  h.reset();
  EXPECT_TRUE(h.is_zero());
}
