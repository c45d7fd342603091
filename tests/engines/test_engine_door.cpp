// Tests of the one door to the engines (engines/engines.h): the names it knows, the error for any
// other, what each engine's runs refuse, and that our engine behind the door runs the rig as
// experiment::run_rig does, bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/version.h"
#include "engines/engines.h"
#include "experiment/hold_experiment.h"
#include "experiment/tilt_experiment.h"
#include "tests/experiment/test_helpers.h"

using namespace cs;

namespace {

std::filesystem::path experiment_file(const std::string& name) {
  return std::filesystem::path(source_dir()) / "experiments" / (name + ".toml");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(EngineDoor, KnowsOursAndLiggghts) {
  EXPECT_EQ(engines::engine_names(), (std::vector<std::string>{"cargoslip", "liggghts"}));
  const engines::Engine ours = engines::engine("cargoslip");
  EXPECT_EQ(ours.kind, engines::EngineKind::cargoslip);
  EXPECT_EQ(ours.run_folder_suffix(), "");
  const engines::Engine lig = engines::engine("liggghts", {.np = 3, .hold_samples_all_phases = false});
  EXPECT_EQ(lig.kind, engines::EngineKind::liggghts);
  EXPECT_EQ(lig.name, "liggghts");
  EXPECT_EQ(lig.options.np, 3);
  EXPECT_FALSE(lig.options.hold_samples_all_phases);
  EXPECT_EQ(lig.run_folder_suffix(), "-liggghts");
}

TEST(EngineDoor, UnknownNameListsTheKnownOnes) {
  for (const char* name : {"lammps", "", "LIGGGHTS", "cargoslip "})
    EXPECT_EQ(error_of([&] { engines::engine(name); }),
              "--engine = " + std::string(name) + ": unknown engine (known: cargoslip, liggghts)");
}

// Checkpoints are our engine's only: LIGGGHTS refuses them before it runs anything (so this needs
// no LIGGGHTS installed).
TEST(EngineDoor, LiggghtsRefusesCheckpoints) {
  const engines::Engine lig = engines::engine("liggghts");
  const experiment::Experiment rig = experiment::read_experiment(experiment_file("rig-test"));
  const std::string why = "--engine = liggghts: checkpoints (--checkpoint-every, --resume) are for our engine only";
  experiment::RunOptions ro;
  ro.checkpoint_every = 60;
  EXPECT_EQ(error_of([&] { lig.run_rig(rig, {}, ro); }), why);
  ro = {};
  ro.resume = true;
  EXPECT_EQ(error_of([&] { lig.run_rig(rig, {}, ro); }), why);
  const experiment::HoldExperiment hold = experiment::read_hold_experiment(experiment_file("hold-test"));
  experiment::HoldOptions ho;
  ho.resume = true;
  EXPECT_EQ(error_of([&] { lig.run_hold(hold, {}, ho); }), why);
  const experiment::TiltExperiment tilt = experiment::read_tilt_experiment(experiment_file("tilt-box-test"));
  experiment::TiltOptions to;
  to.checkpoint_every = 60;
  EXPECT_EQ(error_of([&] { lig.run_tilt(tilt, {}, to); }), why);
}

// Our engine behind the door is experiment::run_rig: the same outcome, bit for bit.
TEST(EngineDoor, OurEngineRunsTheRigAsRunRig) {
  const experiment::Experiment e = experiment::read_experiment(experiment_file("rig-test"));
  experiment::RunOptions quiet;
  quiet.quiet = true;
  const experiment::RigOutcome a = engines::engine("cargoslip").run_rig(e, test::best_set(), quiet);
  const experiment::RigOutcome b = experiment::run_rig(e, test::best_set(), quiet);
  test::expect_same_phase_records(a.phases, b.phases);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.accounting.middle_chamber, b.accounting.middle_chamber);
  EXPECT_EQ(a.middle_mass_kg, b.middle_mass_kg);
  EXPECT_EQ(a.discharge_time_s, b.discharge_time_s);
  EXPECT_EQ(a.angles, b.angles);
  EXPECT_EQ(a.settled_angles, b.settled_angles);
}
