// The tilting box (experiments/tilt-box-test.toml: about 800 spheres of 100 mm in a box 6 grains
// deep, tilted at 3 deg/s to 75 deg; issue 33, acceptance 1): the slide angle is found inside the tilt range
// and is larger at mu_s = 0.9 than at mu_s = 0.2 (mu_r 0.6 both); a run stopped at a checkpoint and
// resumed ends bit for bit where the uninterrupted run does. Also the Code-scale file's numbers and
// the reader's bad input (acceptance 4: a tilt rate of zero or below, a tilt range under the slide
// angle's search range, an unknown key) in-process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include "common/angle_units.h"
#include "common/error.h"
#include "experiment/checkpoint.h"
#include "experiment/tilt_experiment.h"
#include "experiment/tilt_run.h"
#include "test_helpers.h"

namespace {
using namespace cs::experiment;
namespace fs = std::filesystem;

TiltOutcome run_test_box(double mu_s, double mu_r) {
  const TiltExperiment e = parse_tilt_experiment(cs::test::experiment_text("tilt-box-test"), "tilt-box-test.toml");
  RigOverrides o;
  o.mu_s = mu_s;
  o.mu_r = mu_r;
  o.threads = 1;
  TiltOptions opt;
  opt.quiet = true;
  return run_tilt(e, o, opt);
}

TEST(TiltRun, SlideAngleIsInsideTheTiltRangeAndLargerAtHigherParticleFriction) {
  const TiltOutcome lo = run_test_box(0.2, 0.6), hi = run_test_box(0.9, 0.6);
  for (const TiltOutcome* r : {&lo, &hi}) {
    EXPECT_EQ(r->status, "ok") << r->summary["slide_angle_sensitivity"].dump();
    EXPECT_GT(r->struck_off, 0u);  // the box was overfilled and struck level
    EXPECT_GT(r->particles, 400u);
    EXPECT_TRUE(std::isfinite(r->kinetic_energy_at_tilt_start));
    ASSERT_TRUE(r->slide.found) << r->summary["rule_free"].dump();
    const double a = cs::rad2deg(r->slide.angle);
    EXPECT_GT(a, 0.0);
    EXPECT_LT(a, cs::rad2deg(r->experiment.tilt.max_tilt));
    EXPECT_EQ(r->summary["slide_angle_deg"].get<double>(), a);
  }
  EXPECT_GT(hi.slide.angle, lo.slide.angle) << "mu_s 0.2: " << cs::rad2deg(lo.slide.angle)
                                            << " deg, mu_s 0.9: " << cs::rad2deg(hi.slide.angle) << " deg";
}

// The test box with a short tilt (to 10 deg), for the checkpoint test.
std::string short_tilt_text() {
  std::string s = cs::test::experiment_text("tilt-box-test");
  s = cs::test::replace_once(s, "max_time = 25.2", "max_time = 3.5");
  s = cs::test::replace_once(s, "max_tilt_deg = 75.0", "max_tilt_deg = 10.0");
  return cs::test::replace_once(s, "search_range_deg = [0.0, 75.0]", "search_range_deg = [0.0, 10.0]");
}

// The test box tilted to 40 deg (below its slide) with EPSD2's stored rolling torque kept as
// LIGGGHTS 3.8 keeps it and turned into the tangent plane (materials.rolling_torque_frame): the
// fastest spin of any grain while the bed is at rest in the turning box. As LIGGGHTS keeps it,
// grains resting on one contact spin up about its turning normal (155 rad/s by 20 deg at
// (0.7, 0.6), 2026-12-22: a surface speed of 8 m/s in a bed at rest); turned into the tangent plane,
// none spins faster than 11 rad/s. 30 rad/s is a 100 mm grain rolling at 1.5 m/s.
TEST(TiltRun, RollingTorqueInTheTangentPlaneStopsGrainsSpinningUpInTheTurningBox) {
  auto max_spin_to_40_deg = [](bool tangent) {
    std::string s = cs::test::experiment_text("tilt-box-test");
    s = cs::test::replace_once(s, "max_time = 25.2", "max_time = 13.5");
    s = cs::test::replace_once(s, "max_tilt_deg = 75.0", "max_tilt_deg = 40.0");
    s = cs::test::replace_once(s, "search_range_deg = [0.0, 75.0]", "search_range_deg = [0.0, 40.0]");
    if (tangent)
      s = cs::test::replace_once(s, "[materials.particle]",
                                 "[materials]\nrolling_torque_frame = \"tangent-plane\"\n\n[materials.particle]");
    const TiltExperiment e = parse_tilt_experiment(s, "tilt-40.toml");
    EXPECT_EQ(e.base.rolling_torque_in_tangent_plane, tangent);
    RigOverrides o;
    o.mu_s = 0.7;
    o.mu_r = 0.6;
    o.threads = 1;
    TiltOptions opt;
    opt.quiet = true;
    const TiltOutcome r = run_tilt(e, o, opt);
    double spin = 0, last_angle = 0;
    for (const TiltSample& x : r.series)
      if (x.phase == "tilt") {
        spin = std::max(spin, x.max_spin);
        last_angle = std::max(last_angle, x.angle);
      }
    EXPECT_GT(cs::rad2deg(last_angle), 39.0);
    return spin;
  };
  const double kept = max_spin_to_40_deg(false), turned = max_spin_to_40_deg(true);
  EXPECT_LT(turned, 30.0) << "tangent plane: " << turned << " rad/s";
  EXPECT_GT(kept, 60.0) << "as LIGGGHTS 3.8 keeps it: " << kept << " rad/s (the spin-up this test shows)";
}

TEST(TiltRun, ResumedFromACheckpointEndsBitForBitAsTheUninterruptedRun) {
  const TiltExperiment e = parse_tilt_experiment(short_tilt_text(), "tilt-short.toml");
  const fs::path dir = fs::temp_directory_path() / ("cargoslip-tilt-resume-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TiltOptions opt;
  opt.quiet = true;
  opt.snapshots = false;
  opt.plots = false;
  opt.keep_final_state = true;
  opt.out_dir = dir / "continuous";
  const TiltOutcome cont = run_tilt(e, cs::test::best_set(), opt);
  // Stopped twice, as a killed run would be: at the 150th checkpoint (mid-pour: the feed and the
  // pour's region) and, resumed, at its 250th (about 3 deg into the tilt: the tilt's start, the
  // reference frame, the profiles so far), then resumed to the end.
  opt.out_dir = dir / "stopped";
  opt.checkpoint_every = 0;
  int n = 0, stop_at = 150;
  opt.after_checkpoint = [&n, &stop_at] {
    if (++n == stop_at) throw std::runtime_error("stopped");
  };
  EXPECT_THROW(run_tilt(e, cs::test::best_set(), opt), std::runtime_error);
  opt.resume = true;
  n = 0;
  stop_at = 250;
  EXPECT_THROW(run_tilt(e, cs::test::best_set(), opt), std::runtime_error);
  const CheckpointFile mid = read_checkpoint(dir / "stopped", "cargoslip-tilt-checkpoint", "tilt");
  EXPECT_EQ(mid.seq["phase"]["index"].get<int>(), e.base.phase_index("tilt"));
  EXPECT_FALSE(mid.seq["tilt_start_s"].is_null());
  opt.after_checkpoint = nullptr;
  const TiltOutcome res = run_tilt(e, cs::test::best_set(), opt);
  ASSERT_TRUE(cont.final_state && res.final_state);
  cs::test::expect_bitwise_same_state(*cont.final_state, *res.final_state);
  EXPECT_EQ(res.summary["checkpoints"]["resumes"].get<int>(), 2);
  EXPECT_EQ(cont.profiles.size(), res.profiles.size());
  EXPECT_EQ(cont.series.size(), res.series.size());
  EXPECT_EQ(cont.summary["rule_free"], res.summary["rule_free"]);
  EXPECT_EQ(cont.struck_off, res.struck_off);
  EXPECT_TRUE(fs::exists(dir / "stopped" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "stopped.partial"));
  fs::remove_all(dir);
}

TEST(TiltExperimentFile, CodeScaleBoxIsTheCodesInItsProportionsTwelveGrainsDeep) {
  const TiltExperiment x = parse_tilt_experiment(cs::test::experiment_text("tilt-box"), "tilt-box.toml");
  // IMSBC Code, Appendix 2, 2.1: 600 x 400 x 200 mm, grating 30 x 30 x 25 mm, 0.3 deg/s, >= 50 deg.
  EXPECT_NEAR(x.box.length / x.box.height, 3.0, 1e-12);
  EXPECT_NEAR(x.box.width / x.box.height, 2.0, 1e-12);
  EXPECT_NEAR(x.box.height / x.base.particle.diameter, 12.0, 1e-9);
  EXPECT_NEAR(x.box.opening / x.box.height, 30.0 / 200.0, 1e-12);
  EXPECT_NEAR(x.box.depth / x.box.height, 25.0 / 200.0, 1e-12);
  EXPECT_EQ(x.box.cells_x(), 18);
  EXPECT_EQ(x.box.cells_y(), 12);
  EXPECT_NEAR(cs::rad2deg(x.tilt.rate), 0.3, 1e-12);
  EXPECT_GE(cs::rad2deg(x.tilt.max_tilt), 50.0 - 1e-12);
  EXPECT_TRUE(x.reductions.empty());
  EXPECT_EQ(x.base.charge_particles(), 13687u);
}

// The reader's message for the test file with one edit.
std::string error_of(const std::string& from, const std::string& to) {
  try {
    parse_tilt_experiment(cs::test::replace_once(cs::test::experiment_text("tilt-box-test"), from, to), "t.toml");
  } catch (const cs::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TiltExperimentFile, TiltRateOfZeroOrBelowIsRefused) {
  EXPECT_NE(error_of("rate_deg_s = 3.0", "rate_deg_s = 0.0").find("tilt.rate_deg_s = 0: must be positive"),
            std::string::npos);
  EXPECT_NE(error_of("rate_deg_s = 3.0", "rate_deg_s = -0.3").find("tilt.rate_deg_s = -0.3: must be positive"),
            std::string::npos);
}

TEST(TiltExperimentFile, TiltRangeUnderTheSearchRangeIsRefused) {
  const std::string m = error_of("max_tilt_deg = 75.0", "max_tilt_deg = 40.0");
  EXPECT_NE(m.find("tilt.max_tilt_deg = 40: is under the slide angle's search range"), std::string::npos) << m;
  EXPECT_NE(m.find("slide.search_range_deg = [0, 75]"), std::string::npos) << m;
}

TEST(TiltExperimentFile, UnknownKeyAndOtherBadInputAreRefused) {
  EXPECT_NE(error_of("bar_width = 0.02", "bar_width = 0.02\nbar_colour = 3").find("grating.bar_colour = 3: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("length = 1.2", "length = 1.25").find("box.length = 1.25: must be a whole number of grating pitches"),
            std::string::npos);
  EXPECT_NE(error_of("max_time = 25.2", "max_time = 15.0").find("phases.tilt.max_time = 15"), std::string::npos);
  EXPECT_NE(error_of("strike_phase = \"rest\"", "strike_phase = \"gone\"").find("fill.strike_phase = \"gone\""),
            std::string::npos);
  EXPECT_NE(error_of("[materials.particle]", "[materials]\nrolling_torque_frame = \"sideways\"\n[materials.particle]")
                .find("materials.rolling_torque_frame = \"sideways\": must be"),
            std::string::npos);
  EXPECT_NE(error_of("[materials.particle]", "[materials]\nrolling_at_walls = \"wall\"\n[materials.particle]")
                .find("materials.rolling_at_walls = \"wall\": must be"),
            std::string::npos);
  EXPECT_NE(error_of("hi = [1.3, 0.9, 1.5]", "hi = [1.3, 0.9, 1.2]").find("domain.lo/hi"), std::string::npos);
}

}  // namespace
