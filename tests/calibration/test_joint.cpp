// cargoslip calibration tests: joint calibration against several measured files (issue 33): the
// synthetic rig and the synthetic tilting box at a known (0.7, 0.6), each file naming its experiment;
// one run database holding both kinds' runs; one chi2 over all targets with each one's share; and the
// bad input of several files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "calibration/calibrate.h"
#include "calibration/joint.h"
#include "calibration/rig/rig_evaluator.h"
#include "calibration/rig/tilt_evaluator.h"
#include "calibration/synthetic_evaluator.h"
#include "common/angle_units.h"
#include "common/error.h"
#include "common/files.h"
#include "test_support.h"

using namespace cs::calib;
using namespace cs::calib::test_support;
namespace fs = std::filesystem;

namespace {

fs::path measured_dir() { return fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "measured"; }

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const cs::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

CalibrationOptions options(long budget) {
  CalibrationOptions o;
  o.budget = budget;
  o.verify = 0;
  return o;
}

}  // namespace

// The demo files: the rig's four angles and the tilting box's slide angle, both simulated at
// (0.7, 0.6). Jointly, the 95% likelihood region holds the truth and is smaller than the rig's
// alone fitted to the same database (the slide angle, mainly a function of mu_s, cuts across the
// rig's valley).
TEST(JointCalibration, SyntheticRigAndTiltRegionHoldsTheTruthAndIsSmallerThanTheRigAlone) {
  const JointMeasured j = join_measured({read_measured_for_calibration(measured_dir() / "synthetic-demo.toml"),
                                         read_measured_for_calibration(measured_dir() / "synthetic-tilt-demo.toml")});
  ASSERT_EQ(j.experiments.size(), 2u);
  EXPECT_EQ(j.experiments[0].label, "synthetic");
  EXPECT_EQ(j.experiments[1].label, "synthetic-tilt");
  EXPECT_EQ(j.experiments[1].kind, "tilt_box");
  SyntheticRigEvaluator rig;
  SyntheticTiltEvaluator tilt;
  RunDatabase db;
  CalibrationOptions o = options(80);
  o.targets = {"alpha1", "alpha2", "beta1", "beta2", "slide_deg"};
  const CalibrationResult joint = calibrate(j, {&rig, &tilt}, db, o);
  EXPECT_EQ(joint.objective.quantities,
            (std::vector<std::string>{"synthetic/alpha1", "synthetic/alpha2", "synthetic/beta1", "synthetic/beta2",
                                      "synthetic-tilt/slide_deg"}));
  ASSERT_TRUE(joint.likelihood);
  ASSERT_TRUE(joint.truth);
  EXPECT_TRUE(joint.truth_in_region) << joint.json.dump(2);

  CalibrationOptions ro = options(40);
  ro.targets = {"alpha1", "alpha2", "beta1", "beta2"};
  const CalibrationResult alone = calibrate(j.files[0], rig, db, ro);  // the same database, its rig runs
  ASSERT_TRUE(alone.likelihood);
  EXPECT_TRUE(alone.truth_in_region);
  EXPECT_LT(joint.likelihood->box_fraction(), alone.likelihood->box_fraction())
      << "joint " << joint.likelihood->box_fraction() << ", rig alone " << alone.likelihood->box_fraction();
}

// Each target's contribution to the final chi2: ((fitted - measured) / sigma)^2, which sum to
// chi2_surrogate; each names its experiment and its target as the experiment reports it.
TEST(JointCalibration, Chi2ContributionsNameEachTargetAndSumToTheFinalChi2) {
  const JointMeasured j = join_measured({read_measured_for_calibration(measured_dir() / "synthetic-demo.toml"),
                                         read_measured_for_calibration(measured_dir() / "synthetic-tilt-demo.toml")});
  SyntheticRigEvaluator rig;
  SyntheticTiltEvaluator tilt;
  RunDatabase db;
  CalibrationOptions o = options(60);
  o.targets = {"alpha1", "beta1", "synthetic-tilt/slide_deg"};
  const CalibrationResult r = calibrate(j, {&rig, &tilt}, db, o);
  const auto& c = r.json.at("chi2_contributions");
  ASSERT_EQ(c.size(), 3u) << c.dump(2);
  EXPECT_EQ(c[0]["experiment"], "synthetic");
  EXPECT_EQ(c[0]["target"], "alpha1");
  EXPECT_EQ(c[2]["experiment"], "synthetic-tilt");
  EXPECT_EQ(c[2]["target"], "slide_deg");
  double sum = 0;
  for (auto& x : c) {
    const double z = (x["fitted"].get<double>() - x["measured"].get<double>()) / x["sigma"].get<double>();
    EXPECT_NEAR(x["contribution"].get<double>(), z * z, 1e-9 * (1 + z * z));
    sum += x["contribution"].get<double>();
  }
  EXPECT_NEAR(sum, r.json["chi2_surrogate"].get<double>(), 1e-9 * (1 + sum));
  EXPECT_EQ(r.json["experiments"].size(), 2u);

  const fs::path dir = temp_dir("joint_out");
  write_calibration_outputs(r, j.merged, o, dir, false);
  std::ifstream in(dir / "chi2_contributions.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "experiment,target,measured,fitted,sigma,contribution");
  EXPECT_EQ(first.rfind("synthetic,alpha1,", 0), 0u) << first;
  fs::remove_all(dir);
}

// One database holds both experiments' runs, each with its experiment and kind, under its own
// hash: a point's rig run and tilt run share the parameters and the seed, never a record.
TEST(JointCalibration, OneDatabaseKeepsEachRunsExperimentAndKind) {
  const fs::path dir = temp_dir("joint_db");
  const JointMeasured j = join_measured({read_measured_for_calibration(measured_dir() / "synthetic-demo.toml"),
                                         read_measured_for_calibration(measured_dir() / "synthetic-tilt-demo.toml")});
  SyntheticRigEvaluator rig;
  SyntheticTiltEvaluator tilt;
  {
    RunDatabase db(dir / "runs.h5");
    CalibrationOptions o = options(24);
    calibrate(j, {&rig, &tilt}, db, o);
  }
  const auto recs = RunDatabase::load_file(dir / "runs.h5");
  long rigs = 0, tilts = 0;
  for (auto& r : recs) {
    if (r.experiment_kind == "rig") {
      ++rigs;
      EXPECT_EQ(r.experiment, "synthetic");
      EXPECT_EQ(r.experiment_hash, rig.experiment_hash());
      EXPECT_TRUE(r.result.values.count("alpha1"));
      EXPECT_FALSE(r.result.values.count("slide_deg"));
    } else {
      ++tilts;
      EXPECT_EQ(r.experiment_kind, "tilt_box");
      EXPECT_EQ(r.experiment, "synthetic-tilt");
      EXPECT_EQ(r.experiment_hash, tilt.experiment_hash());
      EXPECT_TRUE(r.result.values.count("slide_deg"));
    }
  }
  EXPECT_GT(rigs, 5);
  EXPECT_EQ(rigs, tilts);  // every point on both
  EXPECT_NE(rig.experiment_hash(), tilt.experiment_hash());
  // A run of the rig at a point is found under the rig's hash only.
  RunDatabase db(dir / "runs.h5");
  const auto& any = recs.front();
  auto found = db.find(any.experiment_hash, any.params, any.seed);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->experiment_kind, any.experiment_kind);
  fs::remove_all(dir);
}

// The project's committed databases were written before runs carried their experiment and kind
// (format 1): they still read, with both empty.
TEST(JointCalibration, FormatOneDatabasesStillRead) {
  const fs::path old = fs::path(CARGOSLIP_SOURCE_DIR) / "results" / "calibration" / "rig-default.h5";
  ASSERT_TRUE(fs::exists(old));
  const auto recs = RunDatabase::load_file(old);
  ASSERT_FALSE(recs.empty());
  for (auto& r : recs) {
    EXPECT_TRUE(r.experiment.empty());
    EXPECT_TRUE(r.experiment_kind.empty());
    EXPECT_FALSE(r.experiment_hash.empty());
  }
}

// A tilting box's measured file: [targets] with the kind's quantities, no rig angles required; the
// rig's keeps its [angles]/[extra] form and its four angles.
TEST(JointMeasuredFiles, TiltFileGivesTargetsAndRigFileItsAngles) {
  const MeasuredAngles t = read_measured_for_calibration(measured_dir() / "synthetic-tilt-demo.toml");
  EXPECT_EQ(t.kind, "tilt_box");
  ASSERT_EQ(t.targets.size(), 1u);
  EXPECT_GT(t.targets.at("slide_deg").value, 30);
  EXPECT_EQ(t.targets.at("slide_deg").uncertainty, 0.5);
  // format_measured writes it back as it reads
  const MeasuredAngles again = parse_measured(format_measured(t));
  EXPECT_EQ(again.targets.at("slide_deg").value, t.targets.at("slide_deg").value);
  EXPECT_TRUE(again.targets_section);

  const std::string tilt_text = "experiment = \"synthetic-tilt\"\n[targets]\nslide_deg = { deg = 47, uncertainty_deg = 0.5 }\n";
  EXPECT_NE(error_of([&] { parse_measured("experiment = \"synthetic-tilt\"\n[targets]\nalpha1 = { deg = 47, uncertainty_deg = 0.5 }\n"); })
                .find("targets.alpha1: unknown for this kind (expected slide_deg)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_measured("experiment = \"synthetic\"\n[targets]\nslide_deg = { deg = 47, uncertainty_deg = 0.5 }\n"); })
                .find("[targets]: a rig's targets are given in [angles]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_measured(tilt_text + "[angles]\nalpha1 = { deg = 40, uncertainty_deg = 1 }\n"); })
                .find("[targets] beside [angles]/[extra]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_measured("experiment = \"synthetic-tilt\"\n[targets]\nslide_deg = { value = 47, uncertainty = 0.5 }\n"); })
                .find("(expected deg, uncertainty_deg)"),
            std::string::npos);
}

// A measured file naming an experiment whose kind no calibration fits (the hold): the error names
// the measured file, the experiment, the kind field and its value.
TEST(JointBadInput, UnknownExperimentKindNamesTheFileTheFieldAndTheValue) {
  const fs::path dir = temp_dir("joint_kind");
  const std::string hold = (fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "hold-test.toml").string();
  write(dir / "m.toml", "experiment = \"" + hold + "\"\n[targets]\nonset_deg = { deg = 30, uncertainty_deg = 1 }\n");
  const std::string e = error_of([&] { read_measured_for_calibration(dir / "m.toml"); });
  EXPECT_NE(e.find("measured file = " + (dir / "m.toml").string()), std::string::npos) << e;
  EXPECT_NE(e.find("experiment = " + hold), std::string::npos) << e;
  EXPECT_NE(e.find("kind = \"hold\""), std::string::npos) << e;
  // an experiment file that is not there
  write(dir / "n.toml", "experiment = \"nowhere.toml\"\n[targets]\nslide_deg = { deg = 30, uncertainty_deg = 1 }\n");
  const std::string n = error_of([&] { read_measured_for_calibration(dir / "n.toml"); });
  EXPECT_NE(n.find("measured file = " + (dir / "n.toml").string()), std::string::npos) << n;
  EXPECT_NE(n.find("nowhere.toml"), std::string::npos) << n;
  fs::remove_all(dir);
}

// The same target of the same experiment in two files: an error naming both files and the target
// (the same experiment named two ways is still one experiment).
TEST(JointBadInput, SameTargetOfTheSameExperimentInTwoFilesNamesBoth) {
  const fs::path dir = temp_dir("joint_dup");
  const std::string text = "experiment = \"synthetic-tilt\"\n[targets]\nslide_deg = { deg = 47, uncertainty_deg = 0.5 }\n";
  write(dir / "a.toml", text);
  write(dir / "b" / "b.toml", text);
  const std::string e = error_of([&] {
    join_measured({read_measured_for_calibration(dir / "a.toml"), read_measured_for_calibration(dir / "b" / "b.toml")});
  });
  EXPECT_NE(e.find((dir / "a.toml").string()), std::string::npos) << e;
  EXPECT_NE(e.find((dir / "b" / "b.toml").string()), std::string::npos) << e;
  EXPECT_NE(e.find("target slide_deg of experiment = synthetic-tilt"), std::string::npos) << e;
  // a rig experiment named by a relative and an absolute path: the same experiment
  const fs::path rig = fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "rig-test.toml";
  const std::string angles =
      "[angles]\nalpha1 = { deg = 40, uncertainty_deg = 1 }\nalpha2 = { deg = 40, uncertainty_deg = 1 }\n"
      "beta1 = { deg = 30, uncertainty_deg = 1 }\nbeta2 = { deg = 31, uncertainty_deg = 1 }\n";
  write(dir / "r1.toml", "experiment = \"" + rig.string() + "\"\n" + angles);
  write(dir / "r2.toml", "experiment = \"" + fs::relative(rig, dir).string() + "\"\n" + angles);
  const std::string r = error_of([&] {
    join_measured({read_measured_for_calibration(dir / "r1.toml"), read_measured_for_calibration(dir / "r2.toml")});
  });
  EXPECT_NE(r.find("both give target alpha1"), std::string::npos) << r;
  fs::remove_all(dir);
}

// A tilting-box experiment file goes to the tilting box's evaluator (by its kind), whose runs are
// kept under a hash of its own content, never a rig's; its result is the slide angle, or "not
// measurable" with why where the rule found no slide.
TEST(JointCalibration, ATiltBoxFileGoesToTheTiltEvaluatorAndItsRunsStayApart) {
  const std::string tilt_path = (fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "tilt-box-test.toml").string();
  const std::string rig_path = (fs::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "rig-test.toml").string();
  EXPECT_EQ(experiment_kind(tilt_path), "tilt_box");
  EXPECT_EQ(experiment_kind(rig_path), "rig");
  auto& factory = tilt_evaluator_factory();
  const EvaluatorFactory saved = factory;  // (the factories are process globals: restored at once)
  factory = [](const std::string& p, int t) { return make_tilt_evaluator(p, t); };
  std::unique_ptr<Evaluator> tilt;
  try {
    tilt = make_evaluator(tilt_path, 1);
  } catch (...) {
    factory = saved;
    throw;
  }
  factory = saved;
  EXPECT_EQ(tilt->kind(), "tilt_box");
  EXPECT_EQ(tilt->experiment_name(), tilt_path);
  EXPECT_EQ(tilt->experiment_hash(), tilt_experiment_hash(cs::read_file(tilt_path, "experiment"), tilt_path));
  const auto rig = make_rig_evaluator(rig_path, 1);
  EXPECT_EQ(rig->kind(), "rig");
  EXPECT_NE(rig->experiment_hash(), tilt->experiment_hash());

  cs::experiment::TiltOutcome out;
  out.status = "ok";
  out.slide.found = true;
  out.slide.angle = cs::deg2rad(45.5);
  EXPECT_NEAR(eval_result_from_tilt(out).values.at("slide_deg"), 45.5, 1e-12);
  out.slide.found = false;
  const EvalResult none = eval_result_from_tilt(out);
  EXPECT_EQ(none.status, EvalResult::Status::ok);
  EXPECT_FALSE(none.values.count("slide_deg"));
  EXPECT_TRUE(none.not_measurable.count("slide_deg"));
  out.status = "lost particles";
  EXPECT_EQ(eval_result_from_tilt(out).status, EvalResult::Status::failed);
}
