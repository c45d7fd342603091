// The material file a calibration hands to the hold run: the calibrated set, and everything the
// calibration did not set as the calibrated experiment has it. (It used to write Table 2's
// modulus, Poisson's ratio and density, restitution 0.3, wall friction 0.3 and mu_r = 0 whatever
// the experiment said, so a calibration of mu_s alone handed on a frictionless-rolling material.)
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "calibration/calibrate.h"
#include "calibration/rig/rig_evaluator.h"
#include "calibration/synthetic_evaluator.h"
#include "experiment/experiment.h"
#include "experiment/hold_experiment.h"

using namespace cs::calib;
namespace fs = std::filesystem;

namespace {

// A calibration result with the given free parameters recovered at `values`.
CalibrationResult result_for(const std::vector<std::string>& free, const std::vector<double>& values,
                             std::map<std::string, double> base) {
  CalibrationResult r;
  for (std::size_t j = 0; j < free.size(); ++j) {
    r.box.names.push_back(free[j]);
    r.box.lo.push_back(0.05);
    r.box.hi.push_back(1.2);
    r.region.interval95.push_back({values[j] - 0.1, values[j] + 0.1});
    r.region.identifiable.push_back(false);
  }
  r.recovered = values;
  r.base_material = std::move(base);
  r.json = {{"method", "surrogate"}, {"experiment", "experiments/rig-test.toml"}, {"experiment_hash", "0123"}};
  return r;
}

cs::experiment::MaterialFile round_trip(const CalibrationResult& r, const CalibrationOptions& o = {}) {
  MeasuredAngles m;
  m.experiment = "../rig-test.toml";
  return cs::experiment::parse_material_file(material_toml(r, m, o), "material.toml");
}

cs::experiment::Experiment test_rig() {
  return cs::experiment::read_experiment(fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "rig-test.toml");
}

}  // namespace

TEST(MaterialFile, WhatIsNotCalibratedComesFromTheExperiment) {
  auto e = test_rig();
  e.particle_material.youngs_modulus = 2.5e7;
  e.particle_material.poisson_ratio = 0.25;
  e.particle.density = 3100;
  e.particle_material.restitution = 0.45;
  e.particle_material.rolling_friction = 0.37;
  e.wall_material.friction = 0.42;
  e.wall_rolling_from_particle = false;
  e.wall_material.rolling_friction = 0.21;
  const auto f = round_trip(result_for({"mu_s"}, {0.66}, base_material_of(e)));
  EXPECT_EQ(f.particle.friction, 0.66);
  EXPECT_EQ(f.particle.youngs_modulus, 2.5e7);
  EXPECT_EQ(f.particle.poisson_ratio, 0.25);
  EXPECT_EQ(f.density, 3100);
  EXPECT_EQ(f.particle.restitution, 0.45);
  EXPECT_EQ(f.particle.rolling_friction, 0.37);
  EXPECT_EQ(f.wall_friction, 0.42);
  EXPECT_EQ(f.wall_rolling_friction, 0.21);
}

TEST(MaterialFile, TheParticlesRollingFrictionAppliesAtWallsWhereTheExperimentSaysSo) {
  auto e = test_rig();
  ASSERT_TRUE(e.wall_rolling_from_particle);  // rig-test.toml: rolling_friction = "particle" at walls
  CalibrationOptions o;
  o.fixed = {{"wall_friction", 0.55}};
  const auto f = round_trip(result_for({"mu_s", "mu_r"}, {0.7, 0.6}, base_material_of(e)), o);
  EXPECT_EQ(f.particle.rolling_friction, 0.6);
  EXPECT_EQ(f.wall_rolling_friction, 0.6);
  EXPECT_EQ(f.wall_friction, 0.55);  // a fixed value beats the experiment's
  EXPECT_EQ(f.particle.youngs_modulus, e.particle_material.youngs_modulus);
}

TEST(MaterialFile, TheSyntheticModelHandsOnItsOwnDefaults) {
  SyntheticRigEvaluator ev;
  const auto f = round_trip(result_for({"mu_s"}, {0.8}, ev.base_material()));
  EXPECT_EQ(f.particle.friction, 0.8);
  EXPECT_EQ(f.particle.rolling_friction, 0.5);  // the model's mu_r where a request sets none
  EXPECT_EQ(f.wall_rolling_friction, 0.5);
  // and the model uses them: a request without mu_r is one at the base mu_r
  EXPECT_EQ(ev.mean({{"mu_s", 0.8}}), ev.mean({{"mu_s", 0.8}, {"mu_r", 0.5}}));
}
