// cargoslip tests: the test tilting box (experiments/tilt-box-test.toml: about 800 spheres of 100 mm)
// end to end on LIGGGHTS (issue 33): the deck runs through the pour, settle, strike-off and tilt, the
// run folder and summary.json have our engine's keys (plus "engine" and the README of what differs),
// every grain is accounted for, the mesh turned exactly max tilt about the hinge, and the slide comes
// out of the same analysis (skipped when liggghts or mpirun is missing; failed where CI is set:
// tests/require_tool.h). About 25 s of one core for LIGGGHTS and 7 s for our engine.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "common/files.h"
#include "experiment/tilt_experiment.h"
#include "experiment/tilt_run.h"
#include "liggghts/tilt_liggghts.h"
#include "tests/liggghts/hold_tilt_support.h"
#include "tests/require_tool.h"

namespace fs = std::filesystem;
using namespace cs;
using namespace cs::test;

TEST(TiltLiggghts, TestBoxEndToEndLikeOurEngine) {
  CS_REQUIRE_LIGGGHTS();
  const auto x = experiment::read_tilt_experiment(experiment_file("tilt-box-test"));
  const fs::path base = scratch_dir("cs-tilt-liggghts");
  experiment::TiltOptions opt;
  opt.quiet = true;
  opt.plots = false;
  opt.out_dir = base / "liggghts";
  const auto r = liggghts::run_tilt_liggghts(x, {}, opt, {1, true});
  opt.out_dir = base / "cargoslip";
  const auto ours = experiment::run_tilt(x, {}, opt);

  // The same summary keys as our engine's, plus "engine" (with the differences); the same files,
  // plus the deck, the log and the README saying what differs.
  expect_our_keys_plus_engine(r.summary, ours.summary);
  EXPECT_EQ(keys(r.summary["charge"]), keys(ours.summary["charge"]));
  for (const char* f : {"summary.json", "timeseries.csv", "surface_profile.csv", "final.h5", "experiment.toml",
                        "snapshots.h5", "README.md", "liggghts/in.cargoslip", "liggghts/log.liggghts", "liggghts/box.stl"})
    EXPECT_TRUE(fs::exists(base / "liggghts" / f)) << f;
  EXPECT_FALSE(fs::exists(base / "liggghts" / "liggghts" / "samples"));  // the dumps were read back and removed
  EXPECT_EQ(r.summary["engine"]["name"], "liggghts");
  EXPECT_GE(r.summary["engine"]["differences"].size(), 5u);
  EXPECT_NE(read_file(base / "liggghts" / "README.md").find("grain-for-grain identical bed is not expected"),
            std::string::npos);

  // The pour: all 836 in; some struck off above the rim; every grain either in the final state,
  // struck off, or lost (left the domain: spilled over the low rim).
  EXPECT_EQ(r.summary["charge"]["inserted"].get<long>(), 836);
  const long struck = r.summary["charge"]["struck_off"].get<long>();
  EXPECT_GT(struck, 20);
  EXPECT_LT(struck, 400);
  EXPECT_EQ(r.struck_off, static_cast<std::size_t>(struck));
  ASSERT_EQ(r.phases.size(), 4u);
  EXPECT_EQ(r.phases[0].end_reason, "charge_in");
  EXPECT_EQ(r.phases[1].end_reason, "at_rest");
  EXPECT_EQ(r.phases[3].end_reason, "time");
  EXPECT_EQ(r.summary["charge"]["lost"].get<long>() + struck + static_cast<long>(r.phases[3].end.particles), 836);
  // The box held about 650 spheres when level (ours: its own count; a different bed).
  EXPECT_NEAR(static_cast<double>(r.particles), static_cast<double>(ours.particles), 0.1 * ours.particles);
  EXPECT_NEAR(r.content_mass, ours.content_mass, 0.1 * ours.content_mass);

  // The tilt: the mesh at the end of the rotation is the level box turned 75 deg about the hinge,
  // the end x = length raised (the floor's normal 75 deg from z, leaning towards -x); the series
  // reaches 75 deg.
  const auto n = first_mesh_normal(base / "liggghts" / "liggghts", "tilt_end");  // the floor's first triangle
  ASSERT_TRUE(n);
  EXPECT_NEAR(tilt_from_vertical_deg(*n), 75.0, 1e-3);
  EXPECT_LT(n->x() * n->z(), 0);  // the floor's normal leans towards the hinge: the far end is up
  double max_angle = 0;
  for (const auto& s : r.series) max_angle = std::max(max_angle, s.angle);
  EXPECT_NEAR(max_angle * 180 / M_PI, 75.0, 1e-6);
  EXPECT_GT(r.series.size(), 1000u);
  EXPECT_GT(r.profiles.size(), 30u);  // every 2 deg from 0 to 74 (and 75 at max tilt, if sampled there)

  // The slide from the same analysis: found inside the tilt, read to 0.5 deg (our engine's test box
  // slides at 52-61 deg for mu_s 0.2-0.9 at mu_r 0.6; one bed of LIGGGHTS' is not held to that).
  if (r.slide.found) {
    const double a = r.summary["slide_angle_deg"].get<double>();
    EXPECT_GT(a, 0.0);
    EXPECT_LE(a, 75.0);
    EXPECT_DOUBLE_EQ(r.summary["slide_angle_read_deg"].get<double>(), std::round(a * 2) / 2);
  } else {
    EXPECT_EQ(r.status, "no_slide_detected");
  }
  EXPECT_TRUE(r.summary["spin_before_slide"]["max_spin_rad_s"].is_number());
  fs::remove_all(base);
}
