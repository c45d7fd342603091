// cargoslip tests: the tiny hold (experiments/hold-test.toml: 1,000 spheres of 100 mm, a 0.4 m
// periodic slice) end to end on LIGGGHTS (issue 8, the hold part): the deck runs through loading,
// settling and the roll, the run folder and summary.json have our engine's keys, every particle is
// accounted for, the hold's mesh turned exactly the amplitude, and the slip onset and centre of
// gravity come out of the same analysis (skipped when liggghts or mpirun is missing; failed where
// CI is set: tests/require_tool.h). About 10 s on one core for each engine.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "common/files.h"
#include "experiment/hold_experiment.h"
#include "experiment/hold_run.h"
#include "liggghts/hold_liggghts.h"
#include "tests/liggghts/hold_tilt_support.h"
#include "tests/require_tool.h"

namespace fs = std::filesystem;
using namespace cs;
using namespace cs::test;

TEST(HoldLiggghts, TinyHoldEndToEndLikeOurEngine) {
  CS_REQUIRE_LIGGGHTS();
  const auto h = experiment::read_hold_experiment(experiment_file("hold-test"));
  const fs::path base = scratch_dir("cs-hold-liggghts");
  experiment::HoldOptions opt;
  opt.quiet = true;
  opt.plots = false;
  opt.out_dir = base / "liggghts";
  const auto r = liggghts::run_hold_liggghts(h, {}, opt, {1, true});
  opt.out_dir = base / "cargoslip";
  const auto ours = experiment::run_hold(h, {}, opt);

  // The same summary keys as our engine's, plus "engine"; the same files.
  expect_our_keys_plus_engine(r.summary, ours.summary);
  for (const char* f : {"summary.json", "timeseries.csv", "section.csv", "hold_section.csv", "final.h5",
                        "experiment.toml", "snapshots.h5", "liggghts/in.cargoslip", "liggghts/log.liggghts"})
    EXPECT_TRUE(fs::exists(base / "liggghts" / f)) << f;
  EXPECT_EQ(r.summary["engine"]["name"], "liggghts");

  // Loading: all 1,000 in at 1250 kg/s in batches of 167 steps (0.0501 s): the 41st batch, marked
  // after its insertion step 40 x 167 + 1 = 6681 (2.0043 s); our engine marks it at its start
  // (step 6680), one step earlier. None lost.
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.summary["charge"]["inserted"].get<long>(), 1000);
  EXPECT_EQ(r.summary["charge"]["in_hold_at_end"].get<long>(), 1000);
  EXPECT_EQ(r.summary["charge"]["lost"].get<long>(), 0);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[0].end_reason, "charge_in");
  EXPECT_NEAR(r.phases[0].charge_in_time, 6681 * 3e-4, 1e-9);
  EXPECT_NEAR(r.phases[0].charge_in_time, ours.phases[0].charge_in_time, 3e-4 + 1e-9);
  EXPECT_EQ(r.phases[1].end_reason, "time");
  EXPECT_EQ(r.phases[2].end_reason, "time");
  // The spout followed the pile: above its start (0.5 m), below the hatch - region height.
  const double spout = r.summary["charge"]["spout_bottom_final_m"].get<double>();
  EXPECT_GT(spout, 1.0);
  EXPECT_LT(spout, 2.5 + 1e-9);

  // The roll: the mesh at the turning point is the upright mesh turned 20 deg about the roll axis
  // (the tank top's normal 20 deg from z; the STL has 6 digits), and the series reaches 20 deg.
  // At the roll's end it is upright again, where it started.
  auto mesh_tilt_deg = [&](const std::string& prefix) {
    const auto n = first_mesh_normal(base / "liggghts" / "liggghts", prefix);  // the first tank-top triangle
    return n ? tilt_from_vertical_deg(*n) : -1.0;
  };
  EXPECT_NEAR(mesh_tilt_deg("roll_turn"), 20.0, 1e-3);
  EXPECT_NEAR(mesh_tilt_deg("roll_end"), 0.0, 1e-3);
  double max_angle = 0;
  for (const auto& s : r.series) max_angle = std::max(max_angle, s.angle);
  // Samples every 0.02 s (67 steps, on multiples of 67) over the 6.5 s run, all phases: the turning
  // point falls between two samples at 10 deg/s (at most 0.2 deg from 20), the last sample within
  // 0.02 s of upright at 20 deg/s (0.4 deg).
  EXPECT_NEAR(max_angle * 180 / M_PI, 20.0, 0.21);
  EXPECT_LT(std::fabs(r.series.back().angle) * 180 / M_PI, 0.41);
  EXPECT_GT(r.series.size(), 300u);

  // Slip onset inside the roll, CoG shift towards port (the low side), as on our engine. Seeds 1-4
  // (results/liggghts/hold/seeds_hold_test.md): onset 17.5-18.1 deg on our engine, 16.8-18.0 deg on
  // LIGGGHTS; shift 0.05-0.08 m and 0.06-0.09 m, its x -0.05 to -0.09 m. An earlier deck that ran
  // every loading batch as its own runs gave 18.2-19.9 deg and 0.04-0.06 m on LIGGGHTS (README).
  // The bounds: those ranges with a margin.
  ASSERT_TRUE(r.onset.found);
  const double onset = r.summary["slip_onset"]["roll_angle_deg"].get<double>();
  EXPECT_GT(onset, 15.0);
  EXPECT_LE(onset, 20.0);
  EXPECT_TRUE(r.summary["slip_onset"]["inside_roll"].get<bool>());
  const auto shift = r.cog_after - r.cog_before;
  EXPECT_LT(shift.x(), -0.02);
  EXPECT_GT(shift.norm(), 0.02);
  EXPECT_LT(shift.norm(), 0.15);
  EXPECT_GT(r.moved_mass, 0.0);
  fs::remove_all(base);
}
