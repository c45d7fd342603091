// Tests of the rig run on the small test rig (experiments/rig-test.toml, 300 particles):
// particle accounting, mass balance and fill time within one batch, the phase log, the
// at-rest rule, and a restart from the settled state that reproduces the continuous run's
// final state bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "experiment/rig_run.h"
#include "test_helpers.h"

using namespace cs::experiment;

namespace {

struct Runs {
  Experiment e;
  RigOutcome continuous, restarted;
};

// One continuous run and one restart from its settled state, shared by the tests below.
const Runs& runs() {
  static Runs* r = [] {
    auto* x = new Runs;
    x->e = read_experiment(cs::test::experiments_dir() / "rig-test.toml");
    const RigOverrides o = cs::test::best_set();
    RunOptions opt;
    opt.quiet = true;
    opt.keep_states = true;
    x->continuous = run_rig(x->e, o, opt);
    RunOptions ropt = opt;
    ropt.restart = &*x->continuous.saved_state;
    ropt.restart_after = "settle";
    x->restarted = run_rig(x->e, o, ropt);
    return x;
  }();
  return *r;
}

}  // namespace

TEST(RigRun, AllParticlesAccountedFor) {
  const auto& r = runs().continuous;
  const auto& a = r.accounting;
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(a.inserted, 300);
  EXPECT_EQ(a.lost, 0);
  EXPECT_EQ(a.out_of_bounds, 0);
  EXPECT_EQ(a.above, 0);
  EXPECT_EQ(a.inserted, a.middle_chamber + a.bottom_chamber);
  EXPECT_GT(a.bottom_chamber, 0);  // the gate opened and material drained
  EXPECT_GT(a.middle_chamber, 0);  // and some stayed on the floor plates beside the gate
  const double mp = runs().e.particle.mass();
  EXPECT_NEAR(r.middle_mass_kg, a.middle_chamber * mp, 1e-9);
  EXPECT_NEAR(r.middle_mass_kg + r.bottom_mass_kg, r.inserted_mass_kg, 1e-9);
}

TEST(RigRun, MassAndFillTimeWithinOneBatch) {
  const auto& e = runs().e;
  const auto& r = runs().continuous;
  const double batch_mass = e.feed.mass_rate * e.feed.batch_period;
  EXPECT_NEAR(r.inserted_mass_kg, e.feed.charge_mass, batch_mass);
  EXPECT_NEAR(r.fill_time_s, e.feed.charge_mass / e.feed.mass_rate, e.feed.batch_period);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[0].end_reason, "charge_in");
  EXPECT_EQ(r.phases[0].end.particles, 300u);
}

TEST(RigRun, PhasesChainAndFollowTheirRules) {
  const auto& e = runs().e;
  const auto& r = runs().continuous;
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_DOUBLE_EQ(r.phases[0].start.time, 0.0);
  for (int i = 1; i < 3; ++i) EXPECT_DOUBLE_EQ(r.phases[i].start.time, r.phases[i - 1].end.time);
  EXPECT_DOUBLE_EQ(r.gate_open_time_s, r.phases[2].start.time);
  for (int i = 1; i < 3; ++i) {
    const auto& p = r.phases[i];
    const double len = p.end.time - p.start.time;
    EXPECT_LE(len, e.phases[i].max_time + 1e-9);
    EXPECT_GE(len, e.phases[i].min_time - 1e-9);
    if (p.end_reason == "at_rest") {
      EXPECT_LT(p.end.mean_speed, e.at_rest.mean_speed);
      EXPECT_LT(p.end.max_speed, e.at_rest.max_speed);
    } else {
      EXPECT_EQ(p.end_reason, "max_time");
      EXPECT_NEAR(len, e.phases[i].max_time, 1e-9);
    }
  }
  EXPECT_GT(r.discharge_time_s, 0);
  EXPECT_LE(r.discharge_time_s, r.flow_end_time_s + 1e-9);
  EXPECT_LE(r.flow_end_time_s, r.phases[2].end.time - r.phases[2].start.time + 1e-9);
  EXPECT_GT(r.particle_steps, 0);
}

TEST(RigRun, RestartFromSettledStateIsBitIdentical) {
  const auto& c = runs().continuous;
  const auto& r = runs().restarted;
  ASSERT_TRUE(c.final_state && r.final_state);
  ASSERT_EQ(r.phases.size(), 1u);  // only the discharge was run
  EXPECT_EQ(r.phases[0].name, "discharge");
  cs::test::expect_bitwise_same_state(*c.final_state, *r.final_state);
  EXPECT_EQ(c.accounting.middle_chamber, r.accounting.middle_chamber);
  EXPECT_EQ(c.discharge_time_s, r.discharge_time_s);
}

TEST(RigRun, RestartFromTheEndOfTheFillIsBitIdentical) {
  // The fill ends on the step its last batch goes in, when the engine's list is due for a build:
  // the state saved there must still carry the contact histories (it once did not).
  const auto& c = runs().continuous;
  const RigOverrides o = cs::test::best_set();
  RunOptions opt;
  opt.quiet = true;
  opt.keep_states = true;
  opt.save_state_after = "fill";
  const RigOutcome with_fill_state = run_rig(runs().e, o, opt);
  ASSERT_TRUE(with_fill_state.saved_state);
  EXPECT_TRUE(with_fill_state.saved_state->x_at_build.empty());  // the case under test
  EXPECT_FALSE(with_fill_state.saved_state->contacts.empty());
  RunOptions ropt;
  ropt.quiet = true;
  ropt.keep_states = true;
  ropt.save_state_after = "";
  ropt.restart = &*with_fill_state.saved_state;
  ropt.restart_after = "fill";
  const RigOutcome r = run_rig(runs().e, o, ropt);
  ASSERT_TRUE(c.final_state && r.final_state);
  ASSERT_EQ(r.phases.size(), 2u);  // settle and discharge
  cs::test::expect_bitwise_same_state(*c.final_state, *r.final_state);
  EXPECT_EQ(c.discharge_time_s, r.discharge_time_s);
}
