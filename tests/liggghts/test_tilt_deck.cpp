// cargoslip tests: the tilting box's LIGGGHTS deck (liggghts/tilt_deck.h) for the test box
// (experiments/tilt-box-test.toml): the box and grating as one mesh (the triangles of our engine's
// walls), the existing decks' material and pair style, the pour's region re-created over the bed, the
// strike-off, the tilt by fix move/mesh about the hinge (axis, origin, period), the dumps; and what
// it refuses (InputError naming the key). No LIGGGHTS run here (test_tilt_liggghts.cpp runs one).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/files.h"
#include "experiment/tilt_experiment.h"
#include "geometry/tilt_box_walls.h"
#include "io/stl.h"
#include "liggghts/tilt_deck.h"
#include "tests/liggghts/hold_tilt_support.h"

namespace fs = std::filesystem;
using namespace cs;
using namespace cs::test;

namespace {

experiment::TiltExperiment tilt(const std::string& name) {
  return experiment::read_tilt_experiment(experiment_file(name));
}

fs::path scratch(const std::string& name) { return scratch_dir("cs-tilt-deck-" + name); }

}  // namespace

TEST(TiltDeck, TestBoxMeshMaterialPourStrikeAndTilt) {
  const auto x = tilt("tilt-box-test");
  const auto dir = scratch("test");
  const auto d = liggghts::write_tilt_deck(x, dir);
  const std::string t = read_file(d.input);

  // The box and its grating: one mesh, our engine's surfaces as a conforming mesh, inside the box.
  ASSERT_EQ(d.meshes, std::vector<std::string>{"box.stl"});
  const auto tris = io::read_stl(dir / "box.stl");
  EXPECT_EQ(tris.size(), geometry::tilt_box_conforming_mesh(x.box).size());
  EXPECT_GT(tris.size(), 10u);  // floor and four walls (10 triangles) and the grating's bars
  for (const auto& tr : tris)
    for (const auto& v : {tr.a, tr.b, tr.c}) {
      EXPECT_GE(v.x(), -1e-6);
      EXPECT_LE(v.x(), 1.2 + 1e-6);
      EXPECT_GE(v.y(), -1e-6);
      EXPECT_LE(v.y(), 0.8 + 1e-6);
      EXPECT_GE(v.z(), -1e-6);
      EXPECT_LE(v.z(), 0.6 + 1e-6);
    }
  EXPECT_TRUE(has(t, "boundary f f f\n"));
  EXPECT_TRUE(has(t, "fix box_mesh all mesh/surface file box.stl type 2\n"));
  EXPECT_TRUE(has(t, "fix meshwalls all wall/gran model hertz tangential history rolling_friction epsd2 mesh "
                     "n_meshes 1 meshes box_mesh\n"));

  // The material and pair style of the rig's and the hold's decks.
  EXPECT_TRUE(has(t, "pair_style gran model hertz tangential history rolling_friction epsd2\npair_coeff * *\n"));
  EXPECT_TRUE(has(t, "fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.3 0.3 0.3\n"));
  EXPECT_TRUE(has(t, "fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.6 0.6 0.6 0.6\n"));
  EXPECT_TRUE(has(t, "timestep 0.0003\n"));
  EXPECT_TRUE(has(t, "fix gravi all gravity 9.81 vector 0 0 -1\n"));

  // The pour: 836 spheres at 400 kg/s in batches of 83 steps (0.025 s), over the box's footprint in
  // a layer 0.15 m thick whose bottom starts 0.2 m above the floor and follows the bed every 20
  // batches (0.5 s), at most 1.0 m above the floor.
  EXPECT_EQ(d.batch_steps, 83);
  EXPECT_EQ(d.pour_batches, 20);
  EXPECT_TRUE(has(t, "region feed block 0 1.2 0 0.8 ${rb} $(v_rb+0.15) units box\n"));
  EXPECT_TRUE(has(t, "nparticles $(836-v_nbase) massrate 400 insert_every 83 overlapcheck yes all_in yes"));
  EXPECT_TRUE(has(t, "vel constant 0 0 -0.5 omega constant 0 0 0 region feed"));
  EXPECT_TRUE(has(t, "variable rb equal 0.2\n"));
  EXPECT_TRUE(has(t, "variable slow atom (v_vmag<0.2)*(z<v_rb)\ncompute nbed all reduce sum v_slow\n"));
  EXPECT_TRUE(has(t, "c_nbed"));
  EXPECT_TRUE(has(t, ")<=(1))"));  // the layer's highest bottom
  EXPECT_TRUE(has(t, "unfix ins\nregion feed delete\nvariable cs_pre string yes\n"));
  EXPECT_TRUE(has(t, "CS_CHARGE_IN fill ${stepnow}"));

  // Settle to the at-rest rule, checked every 0.02 s (67 steps), at least 0.3 s (15 checks), at most 1.5 s.
  EXPECT_EQ(d.check_steps, 67);
  EXPECT_TRUE(has(t, "if \"${ph1_i} >= 15 && $(c_vmean) < 0.005 && $(c_vmax) < 0.05\" then \"jump SELF ph1_rest\"\n"));

  // The strike-off at the rest phase's start: every grain above the rim, IDs kept.
  const auto rest = t.find("CS_PHASE_START rest"), tilt_start = t.find("CS_PHASE_START tilt");
  const auto strike = t.find("delete_atoms region strike compress no\n");
  ASSERT_NE(strike, std::string::npos);
  EXPECT_LT(rest, strike);
  EXPECT_LT(strike, t.find("variable ph2_i loop"));
  EXPECT_TRUE(has(t, "region strike block INF INF INF INF 0.6 INF units box\n"));
  EXPECT_TRUE(has(t, "CS_STRUCK ${stepnow} ${nstruck}"));

  // The tilt: 75 deg at 3 deg/s = 25 s = 83333 whole steps of 3e-4 s, so the rate is 75 deg over
  // 83333 x 3e-4 s and the period 2 pi / rate; about the hinge (x = z = 0, along y), right-handed
  // about -y (the end x = length rises), then held for the phase's rest (25.2 s = 84000 steps).
  EXPECT_EQ(d.tilt_steps, 83333);
  EXPECT_NEAR(d.rate * 83333 * 3e-4, 75.0 * M_PI / 180, 1e-12);
  const std::string rotate = "fix tilt all move/mesh mesh box_mesh rotate origin 0 0 0 axis 0 -1 0 period " +
                             liggghts::deck_number(2 * M_PI / d.rate) + "\n";
  EXPECT_TRUE(has(t, rotate)) << rotate;
  EXPECT_NEAR(2 * M_PI / d.rate, 120.0 * 83333 * 3e-4 / 25.0, 1e-9);
  EXPECT_LT(tilt_start, t.find("fix tilt all move/mesh"));
  EXPECT_LT(t.find("fix tilt all move/mesh"), t.find("unfix tilt\n"));
  EXPECT_TRUE(has(t, "write_dump all mesh/stl tilt_end*.stl box_mesh\n"));
  // In chunks of 0.5 s (1667 steps): 49 whole chunks of the rotation, then 667 steps to max tilt.
  EXPECT_EQ(d.chunk_steps, 1667);
  EXPECT_TRUE(has(t, "variable ph3t_i loop 49\n"));
  EXPECT_TRUE(has(t, "run 1650 pre ${cs_pre} post no\n"));  // 83333 - 49 x 1667
  EXPECT_TRUE(has(t, "run 667 pre ${cs_pre} post no\n"));   // held: 84000 - 83333
  EXPECT_TRUE(has(t, "CS_PHASE_END tilt time ${stepnow}"));

  // Dumps: samples every check (all phases), snapshots every 2 s, each phase's end state.
  EXPECT_TRUE(has(t, "dump samp all custom 67 samples/sample.*.dump id x y z vx vy vz omegax omegay omegaz radius\n"));
  EXPECT_TRUE(has(t, "dump snap all custom 6667 snapshots/snap.*.dump "));
  EXPECT_EQ(d.phase_dumps,
            (std::vector<std::string>{"phase_fill.dump", "phase_settle.dump", "phase_rest.dump", "phase_tilt.dump"}));
  // Run boundaries (deck.h): every run continues without a set-up unless a fix, region or dump changed.
  expect_runs_set_up_only_when_asked(t);
  EXPECT_TRUE(has(t, "rotate origin 0 0 0 axis 0 -1 0 period " + liggghts::deck_number(2 * M_PI / d.rate) +
                         "\nvariable cs_pre string yes\n"));
  EXPECT_TRUE(has(t, "CS_DONE"));
  fs::remove_all(dir);
}

TEST(TiltDeck, SamplesInTheTiltOnlyAndAShortTiltPhase) {
  auto x = tilt("tilt-box-test");
  const auto dir = scratch("options");
  {
    liggghts::TiltDeckOptions opt;
    opt.samples_all_phases = false;
    const auto d = liggghts::write_tilt_deck(x, dir, opt);
    const std::string t = read_file(d.input);
    const auto samp = t.find("dump samp all custom");
    EXPECT_GT(samp, t.find("CS_PHASE_START tilt"));
    EXPECT_TRUE(has(t, "undump samp\n"));
  }
  {
    // A tilt phase that ends before max tilt: the file's rate to the phase's end.
    x.base.phases[3].max_time = 10.0;
    const auto d = liggghts::write_tilt_deck(x, dir);
    EXPECT_EQ(d.tilt_steps, 33333);
    EXPECT_DOUBLE_EQ(d.rate, x.tilt.rate);
  }
  fs::remove_all(dir);
}

TEST(TiltDeck, WhatLiggghtsCannotExpressIsAnInputError) {
  const auto dir = scratch("bad");
  auto x = tilt("tilt-box-test");
  x.base.phases[3].until = "at_rest";
  try {
    liggghts::write_tilt_deck(x, dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "phases.tilt.until")) << e.what();
    EXPECT_TRUE(has(e.what(), "at_rest")) << e.what();
  }
  fs::remove_all(dir);
}

namespace {

// The smallest angle of a triangle [deg].
double smallest_angle_deg(const dem::WallTriangle& t) {
  auto angle = [](const dem::Vec3& p, const dem::Vec3& q, const dem::Vec3& r) {
    return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0)) * 180 / M_PI;
  };
  return std::min({angle(t.a, t.b, t.c), angle(t.b, t.c, t.a), angle(t.c, t.a, t.b)});
}

}  // namespace

// The Code's box at 3:1 (tilt-box.toml: 1.8 x 1.2 m, 18 x 12 openings of 90 mm between 10 mm bars):
// LIGGGHTS refused the two-triangle bars of our engine's walls (a half bar 5 mm by 1.8 m has a
// smallest angle of 0.16 deg, below its curvature of 0.26 deg). The conforming mesh has none below
// 3 deg, its bar tops cover the grating's footprint less the openings exactly once (no overlap),
// and the faces into the openings are 4 per opening.
TEST(TiltDeck, CodeBoxMeshIsConformingWithoutSlivers) {
  const auto x = tilt("tilt-box");
  const auto tris = geometry::tilt_box_conforming_mesh(x.box);
  double min_angle = 180, top_area = 0, face_area = 0;
  for (const auto& t : tris) {
    min_angle = std::min(min_angle, smallest_angle_deg(t));
    const dem::Vec3 n = (t.b - t.a).cross(t.c - t.a);
    const bool at_top = std::fabs(t.a.z() - 0.075) < 1e-12 && std::fabs(t.b.z() - 0.075) < 1e-12 &&
                        std::fabs(t.c.z() - 0.075) < 1e-12;
    if (at_top) {
      EXPECT_GT(n.z(), 0);  // facing up
      top_area += 0.5 * n.norm();
    } else if (std::fabs(n.z()) < 1e-12 && std::max({t.a.z(), t.b.z(), t.c.z()}) <= 0.075 + 1e-12) {
      face_area += 0.5 * n.norm();
    }
  }
  EXPECT_GT(min_angle, 3.0);
  EXPECT_NEAR(top_area, 1.8 * 1.2 - 18 * 12 * 0.09 * 0.09, 1e-9);
  EXPECT_NEAR(face_area, 18 * 12 * 4 * 0.09 * 0.075, 1e-9);
  // The floor and the four walls as in our engine's walls.
  const auto ours = geometry::build_tilt_box_walls(x.box, 1).triangles;
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(tris[k].a, ours[k].a);
    EXPECT_EQ(tris[k].b, ours[k].b);
    EXPECT_EQ(tris[k].c, ours[k].c);
  }
}
