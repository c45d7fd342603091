// cargoslip tests: the hold's LIGGGHTS deck (liggghts/hold_deck.h): what it writes for the full hold
// and the test slice (mesh walls, periodic y, roll by fix move/mesh, spout loop), what it refuses
// (InputError naming the key), and LIGGGHTS accepting hold-full's deck for its first steps
// (skipped when liggghts or mpirun is missing; failed where CI is set: tests/require_tool.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "experiment/hold_experiment.h"
#include "io/stl.h"
#include "liggghts/hold_deck.h"
#include "liggghts/run_log.h"
#include "liggghts/tools.h"
#include "tests/liggghts/hold_tilt_support.h"
#include "tests/require_tool.h"

namespace fs = std::filesystem;
using namespace cs;
using namespace cs::test;

namespace {

experiment::HoldExperiment hold(const std::string& name) {
  return experiment::read_hold_experiment(experiment_file(name));
}

fs::path scratch(const std::string& name) { return scratch_dir("cs-hold-deck-" + name); }

// The atoms at the end of the last run ("Loop time of T on P procs for N steps with M atoms").
long last_atoms(const std::string& log) {
  static const std::regex re("Loop time of \\S+ on \\d+ procs for \\d+ steps with (\\d+) atoms");
  long n = -1;
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it) n = std::stol((*it)[1]);
  return n;
}

}  // namespace

TEST(HoldDeck, FullHoldMeshRollAndSpout) {
  const auto h = hold("hold-full");
  const auto dir = scratch("full");
  const auto d = liggghts::write_hold_deck(h, dir);
  const std::string t = read_file(d.input);
  EXPECT_TRUE(has(t, "boundary f f f\n"));  // bulkheads: no periodic direction
  EXPECT_TRUE(has(t, "fix hold_mesh all mesh/surface file hold.stl type 2\n"));
  EXPECT_TRUE(has(t, "fix meshwalls all wall/gran model hertz tangential history rolling_friction epsd2 mesh "
                     "n_meshes 1 meshes hold_mesh\n"));
  // The mesh: 8 wall rectangles less the hatch = 7 (14 triangles), two octagon bulkheads (6 each).
  const auto tris = io::read_stl(dir / "hold.stl");
  EXPECT_EQ(tris.size(), 14u + 12u);
  double area = 0;
  for (const auto& tr : tris) area += 0.5 * (tr.b - tr.a).cross(tr.c - tr.a).norm();
  // Section perimeter without the hatch: 14 + 2 (4.5 sqrt 2 + 4.5 + hypot(4.5, 2.6)); times 20 m,
  // plus two sections of area (Eq.: trapezoids) 14*... computed from the polygon.
  const auto sec = geometry::hold_section(h.geometry);
  double perim = 0, sec_area = 0;
  for (std::size_t k = 0; k < sec.size(); ++k) {
    const auto& a = sec[k];
    const auto& b = sec[(k + 1) % sec.size()];
    sec_area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
    if (!(a[1] == h.geometry.hatch_z && b[1] == h.geometry.hatch_z)) perim += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  EXPECT_NEAR(area, perim * 20.0 + 2 * sec_area, 1e-6 * area);
  // Roll: 20 deg out in 5 s (100000 steps of 5e-5 s) = 0.06981317 rad/s, period 2 pi / rate = 90 s.
  EXPECT_EQ(d.out_steps, 100000);
  EXPECT_EQ(d.back_steps, 100000);
  EXPECT_NEAR(d.rate_out, 20.0 * M_PI / 180 / 5.0, 1e-12);
  EXPECT_TRUE(has(t, "fix roll_out all move/mesh mesh hold_mesh rotate origin 0 0 6 axis 0 -1 0 period 90\n"));
  EXPECT_TRUE(has(t, "fix roll_back all move/mesh mesh hold_mesh rotate origin 0 0 6 axis 0 1 0 period 90\n"));
  EXPECT_LT(t.find("fix roll_out"), t.find("unfix roll_out"));
  EXPECT_LT(t.find("unfix roll_out"), t.find("fix roll_back"));
  // Loading: a round region of radius 0.6 m re-created at the spout's height, 3,183,099 particles at
  // 4444.44 kg/s in batches of 1000 steps, the spout updated every 10 batches (0.5 s).
  EXPECT_EQ(d.spout_batches, 10);
  EXPECT_TRUE(has(t, "region feed cylinder z 0 0 0.6 ${sb} $(v_sb+1) units box\n"));
  EXPECT_TRUE(has(t, "nparticles $(3183099-v_nbase) massrate 4444.444444 insert_every 1000 overlapcheck yes"));
  // A chunk runs whole unless it could complete the charge (at most 708 per batch: 707.4 on average).
  EXPECT_TRUE(has(t, "if \"$(3183099-v_nbase) <= $(v_ph0_kb*708)\" then \"jump SELF ph0_batches\"\n"));
  EXPECT_TRUE(has(t, "run $(v_ph0_kb*1000) pre ${cs_pre} post no\nvariable cs_pre string no\n"));
  // Run boundaries (deck.h): every run continues without a set-up unless a fix, region or dump
  // changed; the chunk's new insertion fix asks for one; phase ends are written by write_dump.
  expect_runs_set_up_only_when_asked(t);
  EXPECT_TRUE(has(t, "ntry_mc 100000\nvariable cs_pre string yes\n"));
  EXPECT_TRUE(has(t, "unfix ins\nregion feed delete\nvariable cs_pre string yes\n"));
  EXPECT_TRUE(has(t, "write_dump all custom phase_load.dump id x y z"));
  EXPECT_TRUE(has(t, "write_dump all mesh/stl roll_turn*.stl hold_mesh\n"));
  EXPECT_FALSE(has(t, "run 0"));
  // "time" phases run in chunks of 0.5 s (10000 steps): each roll leg 5 s. The settle runs until
  // the pile is at rest, checked every 0.05 s (1000 steps), after at least 5 s (100 checks) and at
  // most 20 s (400 checks).
  EXPECT_EQ(d.chunk_steps, 10000);
  EXPECT_TRUE(has(t, "variable ph1_i loop 400\n"));
  EXPECT_TRUE(has(t, "if \"${ph1_i} >= 100 && $(c_vmean) < 0.005 && $(c_vmax) < 0.05\" then \"jump SELF ph1_rest\"\n"));
  EXPECT_TRUE(has(t, "variable ph2o_i loop 10\n"));
  EXPECT_TRUE(has(t, "region pilecol cylinder z 0 0 0.6 "));
  EXPECT_TRUE(has(t, "compute ptop all reduce/region pilecol max v_ztop\n"));
  EXPECT_TRUE(has(t, "variable sb equal 2\n"));  // clearance above the tank top at the start
  EXPECT_TRUE(has(t, "c_ptop+2"));
  EXPECT_TRUE(has(t, "10.6"));  // highest spout bottom: hatch 11.6 - region height 1
  // Phases and their markers; samples every check (0.05 s = 1000 steps).
  EXPECT_TRUE(has(t, "CS_PHASE_START load ${stepnow}"));
  EXPECT_TRUE(has(t, "CS_CHARGE_IN load ${stepnow}"));
  EXPECT_TRUE(has(t, "CS_PHASE_END settle at_rest ${stepnow}"));
  EXPECT_TRUE(has(t, "CS_PHASE_END settle max_time ${stepnow}"));
  EXPECT_TRUE(has(t, "CS_PHASE_END roll time ${stepnow}"));
  EXPECT_TRUE(has(t, "dump samp all custom 1000 samples/sample.*.dump id x y z vx vy vz"));
  EXPECT_EQ(d.phase_dumps.size(), 3u);
  fs::remove_all(dir);
}

TEST(HoldDeck, SliceIsPeriodicAndSinusoidIsExact) {
  auto h = hold("hold-test");
  const auto dir = scratch("slice");
  {
    const auto d = liggghts::write_hold_deck(h, dir);
    const std::string t = read_file(d.input);
    EXPECT_TRUE(has(t, "boundary f p f\n"));
    EXPECT_TRUE(has(t, "region feed block -0.6 0.6 -0.2 0.2 ${sb} $(v_sb+0.4) units box\n"));
    // The slice's walls span the periodic length exactly.
    for (const auto& tr : io::read_stl(dir / "hold.stl"))
      for (const auto& v : {tr.a, tr.b, tr.c}) EXPECT_NEAR(std::fabs(v.y()), 0.2, 1e-12);
    // 20 deg in 2 s at dt 3e-4: 6667 steps, so the rate is 20 deg / (6667 x 3e-4 s).
    EXPECT_EQ(d.out_steps, 6667);
    EXPECT_EQ(d.back_steps, 3333);
    EXPECT_NEAR(d.rate_out * 6667 * 3e-4, 20.0 * M_PI / 180, 1e-12);
  }
  {
    h.roll.profile = "sinusoid";
    const auto d = liggghts::write_hold_deck(h, dir);
    const std::string t = read_file(d.input);
    EXPECT_TRUE(has(t, "rotate/variable origin 0 0 1.5 axis 0 -1 0 omega v_roll_wo\n"));
    EXPECT_TRUE(has(t, "cos(PI*(step-1-v_roll_s0)/6667)-cos(PI*(step-v_roll_s0)/6667)"));
  }
  fs::remove_all(dir);
}

TEST(HoldDeck, WhatLiggghtsCannotExpressIsAnInputError) {
  const auto dir = scratch("bad");
  {
    auto h = hold("hold-test");
    h.base.phases[2].until = "at_rest";
    try {
      liggghts::write_hold_deck(h, dir);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "phases.roll.until")) << e.what();
    }
  }
  {
    auto h = hold("hold-test");
    h.base.phases[2].max_time = 2.5;  // the roll back would run past the phase
    try {
      liggghts::write_hold_deck(h, dir);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "phases.roll.max_time")) << e.what();
    }
  }
  fs::remove_all(dir);
}

// Acceptance (issue 8, item 4): LIGGGHTS accepts hold-full's deck. Its first 1,100 steps: two
// insertion batches (about 707 particles each) with the spout updated after the first (the update
// interval shortened to one batch so that the loop's re-creation of the region and fix runs too).
// 10-20 s on one core, mostly LIGGGHTS' per-step cost of binning the full hold's domain.
TEST(HoldDeck, LiggghtsAcceptsTheFullHoldDeck) {
  CS_REQUIRE_LIGGGHTS();
  const auto h = hold("hold-full");
  const auto dir = scratch("full-run");
  liggghts::HoldDeckOptions opt;
  opt.stop_after_steps = 1100;
  opt.chunk_interval = h.loading.batch_period;
  const auto d = liggghts::write_hold_deck(h, dir, opt);
  const auto tools = liggghts::find_tools();
  const auto pr = liggghts::run_liggghts(tools, 1, d.input, dir / "log.liggghts", dir / "liggghts.out");
  const std::string log = read_file(dir / "log.liggghts");
  const auto lg = liggghts::parse_run_log_text(log);
  EXPECT_EQ(pr.exit_code, 0) << pr.output_tail;
  EXPECT_EQ(lg.error, "") << pr.output_tail;
  EXPECT_TRUE(lg.done) << pr.output_tail;
  // Two batches went in (steps 1, 1001): 2 x 4444.44 kg/s x 0.05 s / 0.3142 kg = 1415 +- 2.
  const long atoms = last_atoms(log);
  EXPECT_NEAR(atoms, 1415, 4) << pr.output_tail;
  // The spout loop ran: two region positions printed (one per chunk of one batch).
  int spouts = 0;
  std::istringstream in(log);
  for (std::string l; std::getline(in, l);)
    if (l.rfind("CS_SPOUT ", 0) == 0) ++spouts;
  EXPECT_EQ(spouts, 2);
  fs::remove_all(dir);
}
