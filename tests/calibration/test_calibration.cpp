// cargoslip calibration tests: optimiser plumbing on analytic problems with known minima,
// recovery of known parameters with the synthetic rig, the valley warning, resume without
// repeats, the run database round trip, and bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

#include "calibration/calibrate.h"
#include "calibration/grid.h"
#include "calibration/synthetic_evaluator.h"
#include "common/error.h"
#include "common/version.h"
#include "recovery.h"

using namespace cs::calib;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cs_calib_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Noise-free analytic "rig": angles are smooth known functions of (mu_s, mu_r).
EvalResult analytic(const EvalRequest& r, bool degenerate) {
  double a = r.params.at("mu_s"), b = r.params.at("mu_r");
  EvalResult e;
  e.status = EvalResult::Status::ok;
  if (degenerate) {
    double s = a + b;  // only the sum is visible
    e.values = {{"alpha1", 20 + 15 * s}, {"alpha2", 19 + 14 * s}, {"beta1", 10 + 9 * s}, {"beta2", 11 + 8 * s}};
  } else {
    e.values = {{"alpha1", 20 + 20 * a + 3 * b + 2 * a * a},
                {"alpha2", 19 + 18 * a + 4 * b},
                {"beta1", 10 + 4 * a + 15 * b - 3 * b * b},
                {"beta2", 11 + 3 * a + 14 * b}};
  }
  return e;
}

MeasuredAngles measured_from(const std::map<std::string, double>& v, double u, std::map<std::string, double> truth) {
  MeasuredAngles m;
  m.experiment = "test";
  for (const char* k : {"alpha1", "alpha2", "beta1", "beta2"}) m.targets[k] = {v.at(k), u};
  m.truth = Truth{truth, std::nullopt};
  return m;
}

}  // namespace

TEST(Objective, WeightedResidualsAndNotMeasurableIsFailure) {
  MeasuredAngles m = measured_from({{"alpha1", 40}, {"alpha2", 40}, {"beta1", 30}, {"beta2", 30}}, 0.3, {});
  Scatter s;
  s.sd["alpha1"] = 0.4;
  s.dof["alpha1"] = 5;
  Objective o = make_objective(m, {"alpha1", "beta1"}, s);
  EvalRecord r;
  r.result.status = EvalResult::Status::ok;
  r.result.values = {{"alpha1", 41}, {"beta1", 29.4}};
  auto res = o.residuals(summarize({r}, o.quantities));
  ASSERT_TRUE(res);
  EXPECT_NEAR((*res)[0], 1.0 / 0.5, 1e-12);  // sqrt(0.3^2 + 0.4^2) = 0.5
  EXPECT_NEAR((*res)[1], -0.6 / 0.3, 1e-12);
  r.result.values.erase("alpha1");
  r.result.not_measurable["alpha1"] = "empty chamber";
  PointSummary p = summarize({r}, o.quantities);
  EXPECT_TRUE(p.failed);
  EXPECT_NE(p.reason.find("not measurable"), std::string::npos);
  EXPECT_TRUE(std::isinf(o.chi2(p)));
}

TEST(Objective, StudentTCriticalValues) {  // t_0.975 from the standard tables
  EXPECT_NEAR(student_t_975(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t_975(3), 3.182, 1e-3);
  EXPECT_NEAR(student_t_975(10), 2.228, 1e-3);
  EXPECT_NEAR(student_t_975(30), 2.042, 1e-3);
  EXPECT_NEAR(student_t_975(40), 2.021, 1e-3);
  EXPECT_NEAR(student_t_975(60), 2.000, 1e-3);
  EXPECT_NEAR(student_t_975(120), 1.980, 1e-3);
  EXPECT_NEAR(student_t_975(INFINITY), 1.960, 1e-3);
  EXPECT_GT(student_t_975(3.5), student_t_975(4));  // fractional dof: between the neighbours
  EXPECT_LT(student_t_975(3.5), student_t_975(3));
  EXPECT_TRUE(std::isinf(student_t_975(0)));
}

TEST(Objective, PooledScatterOfReplicates) {
  std::vector<EvalRecord> recs;
  // two points, two seeds each: deviations +-1 and +-2 -> pooled var = (2 + 8) / 2 = 5
  for (auto [x, v] : std::vector<std::pair<double, double>>{{0.1, 9}, {0.1, 11}, {0.2, 18}, {0.2, 22}}) {
    EvalRecord r;
    r.experiment_hash = "h";
    r.params = {{"mu_s", x}};
    r.seed = recs.size();
    r.result.status = EvalResult::Status::ok;
    r.result.values["alpha1"] = v;
    recs.push_back(r);
  }
  Scatter s = pooled_scatter(recs, {"alpha1"});
  EXPECT_EQ(s.dof_of("alpha1"), 2);
  EXPECT_NEAR(s.of("alpha1"), std::sqrt(5.0), 1e-12);
}

TEST(Plumbing, NloptStagesFindAnalyticMinimum) {
  FunctionEvaluator ev({"mu_s", "mu_r"}, "analytic", [](const EvalRequest& r) { return analytic(r, false); });
  auto v = analytic({{{"mu_s", 0.62}, {"mu_r", 0.37}}, 1}, false).values;
  MeasuredAngles m = measured_from(v, 0.3, {{"mu_s", 0.62}, {"mu_r", 0.37}});
  for (auto [g, l] : std::vector<std::pair<std::string, std::string>>{
           {"directl", "bobyqa"}, {"crs2", "cobyla"}, {"none", "neldermead"}}) {
    RunDatabase db;
    CalibrationOptions o;
    o.method = "nlopt";
    o.global = g;
    o.local = l;
    o.budget = 400;
    auto r = calibrate(m, ev, db, o);
    EXPECT_NEAR(r.json["recovered_unrounded"]["mu_s"].get<double>(), 0.62, 2e-3) << g << "+" << l;
    EXPECT_NEAR(r.json["recovered_unrounded"]["mu_r"].get<double>(), 0.37, 2e-3) << g << "+" << l;
    EXPECT_LE(r.new_evaluations, 400);
  }
}

TEST(Plumbing, CeresSurrogateFindsAnalyticMinimumAndCovariance) {
  FunctionEvaluator ev({"mu_s", "mu_r"}, "analytic", [](const EvalRequest& r) { return analytic(r, false); });
  auto v = analytic({{{"mu_s", 0.81}, {"mu_r", 0.44}}, 1}, false).values;
  MeasuredAngles m = measured_from(v, 0.3, {{"mu_s", 0.81}, {"mu_r", 0.44}});
  RunDatabase db;
  CalibrationOptions o;
  o.budget = 30;
  auto r = calibrate(m, ev, db, o);
  // The model is quadratic, the surrogate is (at least) quadratic: the minimum is exact.
  EXPECT_NEAR(r.surrogate.p[0], 0.81, 1e-3);
  EXPECT_NEAR(r.surrogate.p[1], 0.44, 1e-3);
  // Covariance vs the linearised analytic one: J at the truth, sigma = 0.3 (no scatter).
  double a = 0.81, b = 0.44;
  Eigen::MatrixXd J(4, 2);
  J << 20 + 4 * a, 3, 18, 4, 4, 15 - 6 * b, 3, 14;
  Eigen::MatrixXd C = (J.transpose() * J / (0.3 * 0.3)).inverse();
  EXPECT_NEAR(r.covariance(0, 0), C(0, 0), 0.05 * C(0, 0));
  EXPECT_NEAR(r.covariance(1, 1), C(1, 1), 0.05 * C(1, 1));
  EXPECT_TRUE(r.truth_in_region);
  EXPECT_LT(r.runs.size(), 81u);
}

// Regression on the synthetic rig: two pairs; tolerance: the truth inside the reported 95%
// region, every identifiable parameter within 0.05, and the estimate within its 95% interval.
TEST(Recovery, SyntheticRigRecoversKnownPairs) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.3"));
  for (auto truth : std::vector<std::map<std::string, double>>{{{"mu_s", 0.7}, {"mu_r", 0.6}},
                                                               {{"mu_s", 0.35}, {"mu_r", 0.25}}}) {
    RunDatabase db;
    regression::RecoveryCase c;
    c.truth = truth;
    c.uncertainty_deg = 0.2;
    c.options.budget = 45;
    auto out = regression::recover(ev, db, c);
    const auto& r = out.result;
    EXPECT_TRUE(r.truth_in_region) << r.json.dump();
    for (std::size_t j = 0; j < r.box.size(); ++j) {
      double t = truth.at(r.box.names[j]);
      EXPECT_GE(t, r.region.interval95[j].first - 1e-9) << r.box.names[j];
      EXPECT_LE(t, r.region.interval95[j].second + 1e-9) << r.box.names[j];
      if (r.region.identifiable[j]) {
        EXPECT_NEAR(r.recovered[j], t, 0.05) << r.box.names[j];
      }
      EXPECT_LT(r.region.interval95[j].second - r.region.interval95[j].first, 0.5) << r.box.names[j];
    }
    EXPECT_LE(r.new_evaluations, 45);
    EXPECT_LT(r.runs.size(), 81u);
  }
}

TEST(Identifiability, ValleyFiresOnDegenerateProblemOnly) {
  {
    FunctionEvaluator ev({"mu_s", "mu_r"}, "degenerate", [](const EvalRequest& r) { return analytic(r, true); });
    auto v = analytic({{{"mu_s", 0.5}, {"mu_r", 0.4}}, 1}, true).values;
    RunDatabase db;
    CalibrationOptions o;
    o.budget = 30;
    auto r = calibrate(measured_from(v, 0.3, {}), ev, db, o);
    ASSERT_TRUE(r.region.valley);
    const auto& d = r.region.valley->direction;  // along mu_s - mu_r (the sum is fixed)
    EXPECT_NEAR(std::abs(d[0]), std::sqrt(0.5), 0.02);
    EXPECT_NEAR(d[0] * d[1], -0.5, 0.02);
    EXPECT_GT(r.region.valley->extent, 0.5);
    EXPECT_FALSE(r.region.identifiable[0]);
    EXPECT_FALSE(r.region.identifiable[1]);
    EXPECT_FALSE(r.json["valley"].is_null());
  }
  {
    FunctionEvaluator ev({"mu_s", "mu_r"}, "wellposed", [](const EvalRequest& r) { return analytic(r, false); });
    auto v = analytic({{{"mu_s", 0.5}, {"mu_r", 0.4}}, 1}, false).values;
    RunDatabase db;
    CalibrationOptions o;
    o.budget = 30;
    auto r = calibrate(measured_from(v, 0.05, {}), ev, db, o);
    EXPECT_FALSE(r.region.valley) << r.json.dump();
    EXPECT_TRUE(r.region.identifiable[0]);
    EXPECT_TRUE(r.region.identifiable[1]);
    EXPECT_TRUE(r.json["valley"].is_null());
  }
}

// The valley warning says why it fires: an elongated region, or a round one too wide to identify
// a parameter (it used to call both "a long valley", quoting an axis ratio below the threshold).
// The surrogate is fitted to every compatible run in the database: the answer says how many runs
// it rests on and whose they are, so a calibration after a grid does not pass off the grid's runs
// as free (its "evaluations" count only the runs it asked for).
TEST(Calibrate, RunsInTheFitAreCountedWithTheirOrigins) {
  FunctionEvaluator ev({"mu_s", "mu_r"}, "wellposed", [](const EvalRequest& r) { return analytic(r, false); });
  auto v = analytic({{{"mu_s", 0.5}, {"mu_r", 0.4}}, 1}, false).values;
  RunDatabase db;
  GridOptions g;
  g.values = {0.2, 0.5, 0.8};
  g.seed = 7;  // seeds the calibration never uses: no request of it is a grid run
  run_grid(ev, db, g, nullptr);
  CalibrationOptions o;
  o.budget = 14;
  auto r = calibrate(measured_from(v, 0.05, {}), ev, db, o);
  const auto& f = r.json["runs_in_fit"];
  EXPECT_EQ(f["other_origins"]["grid"], 9) << f.dump();
  EXPECT_EQ(f["total"].get<long>(), f["this_calibration"].get<long>() + 9);
  EXPECT_EQ(f["this_calibration"].get<long>(), r.json["evaluations"].get<long>());
  EXPECT_EQ(f["total"].get<long>(), static_cast<long>(db.size()));
}

// --verify N: after the search, N runs at the recovered set with seeds the search did not use
// there, inside the budget; a rerun finds the same runs (no new one); too small a budget is an error.
// Options of a synthetic calibration (targets: all of the measured file unless given).
static CalibrationOptions synthetic_options(long budget, int verify, std::uint64_t seed, std::vector<std::string> targets = {}) {
  CalibrationOptions o;
  o.budget = budget;
  o.verify = verify;
  o.seed = seed;
  o.targets = std::move(targets);
  return o;
}

TEST(Calibrate, VerificationRunsAtTheRecoveredSetInsideTheBudget) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.3"));
  const auto truth = std::map<std::string, double>{{"mu_s", 0.6}, {"mu_r", 0.4}};
  auto v = ev.mean(truth);
  RunDatabase db;
  CalibrationOptions o = synthetic_options(24, 3, 11);
  auto r = calibrate(measured_from(v, 0.3, truth), ev, db, o);
  ASSERT_TRUE(r.verification);
  const Verification& ver = *r.verification;
  EXPECT_LE(r.new_evaluations, 24);
  ASSERT_EQ(ver.seeds.size(), 3u);
  for (std::size_t j = 0; j < r.box.size(); ++j) {  // at the recovered set, on the 0.005 lattice
    const double p = ver.params.at(r.box.names[j]);
    EXPECT_NEAR(p, r.recovered[j], 0.0025 + 1e-12);
    EXPECT_NEAR(p / 0.005, std::round(p / 0.005), 1e-6) << p;
  }
  long at_point = 0;  // the verification runs are in the database, at the recovered set, seeds distinct
  std::set<std::uint64_t> seeds;
  for (auto& rec : db.records(ev.experiment_hash()))
    if (rec.params == ver.params) ++at_point, seeds.insert(rec.seed);
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(at_point));
  for (auto s : ver.seeds) EXPECT_TRUE(seeds.count(s));
  EXPECT_EQ(r.json["evaluations"].get<long>(), r.json["runs_in_fit"]["this_calibration"].get<long>() + 3);
  ASSERT_EQ(ver.quantities.size(), 4u);
  // "one run's sd" is pooled over every replicate group there is, the verification runs one more:
  // here the database holds only this calibration, so it is the whole database's pooled scatter,
  // with the verification's 2 degrees of freedom added to the search's (the 3 scatter seeds' 2)
  const Scatter whole = pooled_scatter(db.records(ev.experiment_hash()), r.objective.quantities);
  for (auto& q : ver.quantities) {
    EXPECT_EQ(q.replicate_scatter, whole.of(q.quantity)) << q.quantity;
    EXPECT_EQ(q.replicate_scatter_dof, whole.dof_of(q.quantity)) << q.quantity;
    EXPECT_GE(q.replicate_scatter_dof, 4) << q.quantity;
    // runs about the final surface: the synthetic model's 0.3 deg noise, give or take (n ~ 20)
    EXPECT_GT(q.surrogate_residual_sd, 0.1) << q.quantity;
    EXPECT_LT(q.surrogate_residual_sd, 0.9) << q.quantity;
    EXPECT_GT(q.surrogate_residual_dof, 5) << q.quantity;
    // one run's sd is the larger of the two estimates, as in the objective's sigma
    EXPECT_EQ(q.run_sd, std::max(q.replicate_scatter, q.surrogate_residual_sd)) << q.quantity;
    EXPECT_EQ(q.run_sd_dof, q.run_sd == q.replicate_scatter ? q.replicate_scatter_dof : q.surrogate_residual_dof);
    EXPECT_EQ(q.within_scatter, std::abs(q.deviation) <= q.run_sd);
    EXPECT_EQ(r.json["verification"]["quantities"][0]["replicate_scatter_dof"].get<int>(),
              ver.quantities[0].replicate_scatter_dof);
  }
  for (auto& q : ver.quantities) {
    EXPECT_EQ(q.runs, 3);
    EXPECT_GT(q.sd, 0) << q.quantity;  // three noisy runs: a finite, positive sd
    // the model at the recovered set is close to the truth's: the runs' mean is within its noise
    EXPECT_NEAR(q.mean, v.at(q.quantity), 4 * 0.3 / std::sqrt(3.0) + 1.0) << q.quantity;
    EXPECT_NEAR(q.deviation, q.mean - q.target, 1e-12);
    EXPECT_EQ(q.consistent, std::abs(q.z) <= q.z_critical);
    // Welch-Satterthwaite: between the scatter's dof (the scatter alone) and infinity
    EXPECT_GE(q.effective_dof, q.run_sd_dof - 1e-9) << q.quantity;
    EXPECT_NEAR(q.z_critical, student_t_975(q.effective_dof), 1e-12);
    EXPECT_GT(q.z_critical, 1.96);
  }
  EXPECT_FALSE(r.json["verification"].is_null());
  // a rerun: the same search and the same verification runs, all from the database
  auto again = calibrate(measured_from(v, 0.3, truth), ev, db, o);
  EXPECT_EQ(again.new_evaluations, 0);
  EXPECT_EQ(again.verification->seeds, ver.seeds);
  EXPECT_EQ(again.verification->quantities[0].mean, ver.quantities[0].mean);
  o.budget = 3;
  EXPECT_THROW(calibrate(measured_from(v, 0.3, truth), ev, db, o), cs::InputError);
}

// K runs at a time land in the database in the order they finish: a calibration replayed from the
// same runs in another order gives the same bits (fits and scatter read the runs in canonical order).
TEST(Calibrate, ReplayDoesNotDependOnTheDatabaseOrder) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.3"));
  const auto truth = std::map<std::string, double>{{"mu_s", 0.5}, {"mu_r", 0.7}};
  auto v = ev.mean(truth);
  const CalibrationOptions o = synthetic_options(22, 2, 5);
  RunDatabase db;
  auto first = calibrate(measured_from(v, 0.3, truth), ev, db, o);
  auto recs = db.records(ev.experiment_hash());
  ASSERT_GT(recs.size(), 10u);
  RunDatabase reversed;
  for (auto it = recs.rbegin(); it != recs.rend(); ++it) reversed.append(*it);
  auto again = calibrate(measured_from(v, 0.3, truth), ev, reversed, o);
  EXPECT_EQ(again.new_evaluations, 0);
  ASSERT_EQ(again.recovered.size(), first.recovered.size());
  for (std::size_t j = 0; j < first.recovered.size(); ++j) EXPECT_EQ(again.recovered[j], first.recovered[j]) << j;
  for (std::size_t j = 0; j < first.region.half_width95.size(); ++j)
    EXPECT_EQ(again.region.half_width95[j], first.region.half_width95[j]) << j;
  ASSERT_TRUE(first.verification && again.verification);
  EXPECT_EQ(again.verification->params, first.verification->params);
  for (std::size_t k = 0; k < first.verification->quantities.size(); ++k)
    EXPECT_EQ(again.verification->quantities[k].replicate_scatter, first.verification->quantities[k].replicate_scatter);
}

// The surrogate fits every run of the database, so a calibration replayed after another has added
// runs is a different calibration; replayed on a database of its own runs only (what
// `cargoslip runs --origin calibrate:HASH --export` writes) it is the same one, running nothing.
TEST(Calibrate, ACalibrationsOwnRunsReplayItAfterAnotherHasAddedRuns) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.3"));
  const auto truth = std::map<std::string, double>{{"mu_s", 0.5}, {"mu_r", 0.7}};
  const auto m = measured_from(ev.mean(truth), 0.3, truth);
  const CalibrationOptions a = synthetic_options(20, 2, 5);
  RunDatabase db;
  const auto first = calibrate(m, ev, db, a);
  std::set<std::string> origins;
  for (auto& r : db.all()) origins.insert(r.origin);
  ASSERT_EQ(origins.size(), 1u);  // the search's and the verification's runs share the origin
  const std::string own = *origins.begin();
  calibrate(m, ev, db, synthetic_options(20, 0, 5, {"alpha1", "beta1"}));  // another calibration's runs
  RunDatabase mine;
  for (auto& r : db.all())
    if (r.origin == own) mine.append(r);
  const auto exact = calibrate(m, ev, mine, a);
  EXPECT_EQ(exact.new_evaluations, 0);
  EXPECT_EQ(exact.recovered, first.recovered);
  EXPECT_EQ(exact.region.half_width95, first.region.half_width95);
  const auto informed = calibrate(m, ev, db, a);  // sees the other's runs too
  EXPECT_TRUE(informed.new_evaluations > 0 || informed.recovered != first.recovered);
}

// --from-database runs nothing: on the whole database of a finished calibration it is that
// calibration (same answer, its verification found); on part of it, it stops where the database
// stops and says the result is interim, and how many runs are missing.
TEST(Calibrate, FromDatabaseRunsNothingAndSaysWhereItStands) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.3"));
  const auto truth = std::map<std::string, double>{{"mu_s", 0.5}, {"mu_r", 0.7}};
  const auto m = measured_from(ev.mean(truth), 0.3, truth);
  CalibrationOptions o = synthetic_options(20, 2, 5);
  RunDatabase db;
  const auto done = calibrate(m, ev, db, o);
  ASSERT_TRUE(done.verification);
  EXPECT_FALSE(done.json.contains("interim"));  // a calibration that ran says nothing of it
  o.from_database = true;
  const long calls = ev.calls();
  const auto whole = calibrate(m, ev, db, o);
  EXPECT_EQ(ev.calls(), calls);
  EXPECT_EQ(whole.new_evaluations, 0);
  EXPECT_EQ(whole.recovered, done.recovered);
  EXPECT_FALSE(whole.json["interim"].get<bool>());
  EXPECT_EQ(whole.json["from_database"]["missing_runs"].get<long>(), 0);
  ASSERT_TRUE(whole.verification);
  EXPECT_EQ(whole.verification->params, done.verification->params);

  auto recs = db.all();
  ASSERT_GT(recs.size(), 14u);
  RunDatabase part;  // the design and the first rounds only
  for (std::size_t k = 0; k < 12; ++k) part.append(recs[k]);
  const auto interim = calibrate(m, ev, part, o);
  EXPECT_EQ(ev.calls(), calls);
  EXPECT_EQ(part.size(), 12u);
  EXPECT_EQ(interim.new_evaluations, 0);
  EXPECT_TRUE(interim.json["interim"].get<bool>());
  const long missing = interim.json["from_database"]["missing_runs"].get<long>();
  EXPECT_GT(missing, 0);
  EXPECT_EQ(interim.json["from_database"]["missing_verification_runs"].get<long>(), 2);
  EXPECT_FALSE(interim.verification);  // none of its verification runs is there yet
  EXPECT_TRUE(interim.json["verification"].is_null());
  bool said = false;
  for (auto& w : interim.region.warnings) said = said || w.rfind("interim: --from-database ran nothing", 0) == 0;
  EXPECT_TRUE(said);
  RunDatabase empty;
  EXPECT_THROW(calibrate(m, ev, empty, o), std::runtime_error);  // nothing to fit: an error, not an answer
}

// The reported 95% interval is the 95% likelihood region's of a global surrogate over every run
// (the ellipse alone can claim a precision a curved or flat response does not support, or reach
// along a straight axis where the runs fit badly); the ellipse stays beside it in ellipse95, and
// the truth test is the reported region's.
TEST(Calibrate, ReportedIntervalIsTheLikelihoodRegions) {
  SyntheticRigEvaluator ev(SyntheticConfig::parse("noise=0.6"));
  const auto truth = std::map<std::string, double>{{"mu_s", 0.7}, {"mu_r", 0.6}};
  RunDatabase db;
  auto r = calibrate(measured_from(ev.mean(truth), 0.3, truth), ev, db,
                     synthetic_options(26, 0, 7, {"alpha1", "alpha2", "beta1", "beta2"}));
  const auto& lr = r.json["likelihood_region95"];
  ASSERT_FALSE(lr.is_null());
  EXPECT_GT(lr["runs"].get<long>(), 20);
  EXPECT_GE(lr["threshold"].get<double>(), lr["chi2_min"].get<double>() + 5.99 - 1e-9);
  for (std::size_t j = 0; j < r.box.size(); ++j) {
    const auto& n = r.box.names[j];
    const double llo = lr["interval95"][n][0].get<double>(), lhi = lr["interval95"][n][1].get<double>();
    EXPECT_LT(llo, lhi) << n;
    EXPECT_DOUBLE_EQ(r.region.interval95[j].first, llo) << n;
    EXPECT_DOUBLE_EQ(r.region.interval95[j].second, lhi) << n;
    ASSERT_TRUE(r.json.contains("ellipse95")) << n;
    EXPECT_LT(r.json["ellipse95"]["interval95"][n][0].get<double>(), r.json["ellipse95"]["interval95"][n][1].get<double>());
    // the recovered set lies in it (the global and local surrogates agree on this smooth model)
    EXPECT_GE(r.recovered[j], llo - 0.05) << n;
    EXPECT_LE(r.recovered[j], lhi + 0.05) << n;
  }
  ASSERT_TRUE(r.json.contains("truth_in_ellipse95"));
  EXPECT_EQ(r.json["truth_in_region95"].get<bool>(), r.json["truth_in_likelihood_region95"].get<bool>());
  EXPECT_TRUE(r.json["truth_in_region95"].get<bool>());
}

TEST(Identifiability, ValleyWarningSaysWhyItFires) {
  Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  auto warning = [&](const Eigen::Matrix2d& cov) {
    RegionReport r = analyse_region(box, {0.6, 0.6}, cov, 0.10, 10.0);
    EXPECT_TRUE(r.valley);
    return r.warnings.empty() ? std::string() : r.warnings.back();
  };
  Eigen::Matrix2d round_wide;
  round_wide << 0.04, 0, 0, 0.04;
  const std::string w1 = warning(round_wide);
  EXPECT_NE(w1.find("not elongated (axis ratio 1.0 < 10) but too wide to identify mu_s, mu_r"), std::string::npos) << w1;
  Eigen::Matrix2d narrow_valley;  // sd 0.2 along (1, -1)/sqrt 2, 0.005 across
  const Eigen::Vector2d u(std::sqrt(0.5), -std::sqrt(0.5)), v(std::sqrt(0.5), std::sqrt(0.5));
  narrow_valley = 0.04 * u * u.transpose() + 2.5e-5 * v * v.transpose();
  const std::string w2 = warning(narrow_valley);
  EXPECT_NE(w2.find("a long valley (axis ratio 40.0 >= 10)"), std::string::npos) << w2;
  EXPECT_NE(w2.find("(+0.71 mu_s -0.71 mu_r)"), std::string::npos) << w2;
}

// chi2(p) = (p - c)^T C^-1 (p - c): its 95% likelihood region is the ellipse of C, so each
// interval is c_j +- sqrt(chi2_{2,0.95} C_jj) and the principal axis C's leading eigenvector.
TEST(Identifiability, LikelihoodRegionOfAQuadraticIsItsEllipse) {
  const Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  const Eigen::Vector2d u(std::sqrt(0.5), -std::sqrt(0.5)), v(std::sqrt(0.5), std::sqrt(0.5));
  const Eigen::Matrix2d C = 0.01 * u * u.transpose() + 4e-4 * v * v.transpose();  // sd 0.1 along u, 0.02 across
  const Eigen::Matrix2d A = C.inverse();
  auto quadratic = [&](Eigen::Vector2d c) {
    return [A, c](const std::vector<double>& p) {
      const Eigen::Vector2d d(p[0] - c[0], p[1] - c[1]);
      return d.dot(A * d);
    };
  };
  const double step = 1.15 / 120;  // the default grid: 121 points per parameter
  for (double inflation : {1.0, 0.5, 2.0}) {  // below 1 counts as 1
    const Eigen::Vector2d c(0.6, 0.5);
    auto l = likelihood_region(box, quadratic(c), {0.6, 0.5}, inflation);
    ASSERT_TRUE(l);
    EXPECT_EQ(l->per_axis, 121);
    EXPECT_EQ(l->points.size(), 121u * 121u);
    EXPECT_NEAR(l->chi2_min, 0.0, 1e-12);  // chi2(best) at the centre itself
    const double q = std::max(1.0, inflation) * chi2_95(2);
    EXPECT_NEAR(l->threshold, q, 1e-12);
    for (int j = 0; j < 2; ++j) {
      const double h = std::sqrt(q * C(j, j));
      EXPECT_NEAR(l->interval[j].first, c[j] - h, step) << j << " inflation " << inflation;
      EXPECT_NEAR(l->interval[j].second, c[j] + h, step) << j << " inflation " << inflation;
    }
    ASSERT_EQ(l->axis.size(), 2u);
    EXPECT_NEAR(l->axis[0], u[0], 0.01);  // first component >= 0
    EXPECT_NEAR(l->axis[1], u[1], 0.01);
    EXPECT_NEAR(l->extent, 2 * std::sqrt(q * 0.01), 2 * step);
    EXPECT_NEAR(l->axis_ratio, 5.0, 0.5);  // sd 0.1 along u against 0.02 across
    long inside = 0;
    for (std::size_t i = 0; i < l->points.size(); ++i) inside += l->inside(l->chi2[i]);
    EXPECT_NEAR(inside * step * step, M_PI * q * std::sqrt(C.determinant()), 0.05 * M_PI * q * std::sqrt(C.determinant()));
    EXPECT_DOUBLE_EQ(l->box_fraction(), static_cast<double>(inside) / (121 * 121));
  }
  {  // at a bound the interval is clipped to it, and chi2_min is the grid's least value when best is worse
    auto l = likelihood_region(box, quadratic({0.1, 0.5}), {0.9, 0.9}, 1.0);
    ASSERT_TRUE(l);
    EXPECT_DOUBLE_EQ(l->interval[0].first, 0.05);
    EXPECT_LT(l->chi2_min, 0.05);
  }
  auto nowhere = likelihood_region(box, [](const std::vector<double>&) { return NAN; }, {0.5, 0.5}, 1.0);
  EXPECT_FALSE(nowhere);  // no finite chi2: no region, rather than one that covers nothing
  Box four{{"a", "b", "c", "d"}, {0, 0, 0, 0}, {1, 1, 1, 1}};
  EXPECT_FALSE(likelihood_region(four, [](const std::vector<double>&) { return 0.0; }, {0, 0, 0, 0}, 1.0));
}

// inside_at(q) is the verdict of the grid point nearest to q: an ellipse about (0.5, 0.5), semi-axes
// 0.25 along a and 0.15 along b (so swapped strides would read it wrong), read at points just
// inside and just outside it (a grid step is 0.1 here), at a corner of the box, and off the box,
// where it is false whatever chi2 would have said.
TEST(Identifiability, InsideAtReadsTheNearestGridPoint) {
  const Box box{{"a", "b"}, {0.0, 0.0}, {1.0, 1.0}};
  auto ellipse = [](const std::vector<double>& p) {  // threshold 0 + chi2_95(2): the ellipse itself
    const double u = (p[0] - 0.5) / 0.25, v = (p[1] - 0.5) / 0.15;
    return chi2_95(2) * (u * u + v * v);
  };
  auto l = likelihood_region(box, ellipse, {0.5, 0.5}, 1.0, 11);
  ASSERT_TRUE(l);
  EXPECT_TRUE(l->inside_at({0.5, 0.5}));
  EXPECT_TRUE(l->inside_at({0.54, 0.46}));   // nearest (0.5, 0.5)
  EXPECT_TRUE(l->inside_at({0.66, 0.5}));    // nearest (0.7, 0.5): u = 0.8
  EXPECT_FALSE(l->inside_at({0.76, 0.5}));   // nearest (0.8, 0.5): u = 1.2
  EXPECT_TRUE(l->inside_at({0.5, 0.59}));    // nearest (0.5, 0.6): v = 0.67
  EXPECT_FALSE(l->inside_at({0.5, 0.34}));   // nearest (0.5, 0.3): v = 1.33 (read as (0.3, 0.5): inside)
  EXPECT_FALSE(l->inside_at({0.66, 0.66}));  // nearest (0.7, 0.7)
  EXPECT_FALSE(l->inside_at({0.0, 0.0}));    // a corner of the box
  auto everywhere = likelihood_region(box, [](const std::vector<double>&) { return 0.0; }, {0.5, 0.5}, 1.0, 11);
  ASSERT_TRUE(everywhere);
  EXPECT_TRUE(everywhere->inside_at({0.0, 0.0}));
  EXPECT_TRUE(everywhere->inside_at({1.0, 1.0}));
  EXPECT_FALSE(everywhere->inside_at({1.01, 0.5}));  // off the box
  EXPECT_FALSE(everywhere->inside_at({0.5, -0.01}));
  EXPECT_FALSE(everywhere->inside_at({0.5}));         // wrong dimension
}

TEST(Identifiability, ALikelihoodRegionWiderThanTheEllipseIsReported) {
  const Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  Eigen::Matrix2d tight;
  tight << 1e-4, 0, 0, 1e-4;  // 95% half widths 0.0196: both identifiable, no valley
  RegionReport r = analyse_region(box, {0.6, 0.6}, tight, 0.10, 10.0);
  ASSERT_TRUE(r.identifiable[0] && r.identifiable[1]);
  ASSERT_FALSE(r.valley);
  // a likelihood region long along mu_r only: mu_s stays determined, mu_r does not
  auto l = likelihood_region(box, [](const std::vector<double>& p) {
    return std::pow((p[0] - 0.6) / 0.01, 2) + std::pow((p[1] - 0.6) / 0.2, 2);
  }, {0.6, 0.6}, 1.0);
  ASSERT_TRUE(l);
  const std::size_t before = r.warnings.size();
  report_likelihood_region(r, box, *l, "a test surface", 0.10, 10.0);
  EXPECT_TRUE(r.identifiable[0]);
  EXPECT_FALSE(r.identifiable[1]);
  for (int j = 0; j < 2; ++j) {
    EXPECT_DOUBLE_EQ(r.interval95[j].first, l->interval[j].first) << j;
    EXPECT_DOUBLE_EQ(r.interval95[j].second, l->interval[j].second) << j;
  }
  ASSERT_EQ(r.ellipse_interval95.size(), 2u);  // the ellipse's own, kept beside it
  EXPECT_NEAR(r.ellipse_interval95[1].first, 0.6 - 1.96 * 0.01, 1e-12);
  EXPECT_LT(r.interval95[1].first, 0.2);
  EXPECT_EQ(r.decimals[0], 2);  // half width 0.0196
  EXPECT_EQ(r.decimals[1], 1);  // half width ~0.49
  ASSERT_TRUE(r.valley);
  EXPECT_NEAR(std::abs(r.valley->direction[1]), 1.0, 1e-3);
  std::string all;
  for (std::size_t k = before; k < r.warnings.size(); ++k) all += r.warnings[k] + "\n";
  EXPECT_NE(all.find("mu_r: the linearised 95% interval"), std::string::npos) << all;
  EXPECT_NE(all.find("likelihood region of a test surface"), std::string::npos) << all;
  EXPECT_NE(all.find("mu_r is not identifiable"), std::string::npos) << all;
  EXPECT_NE(all.find("valley: the 95% likelihood region"), std::string::npos) << all;
  for (std::size_t k = before; k < r.warnings.size(); ++k)
    EXPECT_NE(r.warnings[k].rfind("mu_s", 0), 0u) << r.warnings[k];  // nothing said against mu_s
}

// The converse: the ellipse's straight valley reaches far along mu_r (sd 0.2, axis ratio 20) where
// the chi2 surface itself is tight in both parameters (a round region of radius 0.024). The report
// is the region: both identifiable, no valley; the ellipse's numbers stay in ellipse_*.
TEST(Identifiability, AnEllipseReachingBeyondTheLikelihoodRegionIsCutBackToIt) {
  const Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  Eigen::Matrix2d wide;
  wide << 1e-4, 0, 0, 0.04;
  RegionReport r = analyse_region(box, {0.6, 0.6}, wide, 0.10, 10.0);
  ASSERT_FALSE(r.identifiable[1]);
  ASSERT_TRUE(r.valley);
  auto l = likelihood_region(box, [](const std::vector<double>& p) {
    return std::pow((p[0] - 0.6) / 0.01, 2) + std::pow((p[1] - 0.6) / 0.01, 2);
  }, {0.6, 0.6}, 1.0);
  ASSERT_TRUE(l);
  report_likelihood_region(r, box, *l, "a test surface", 0.10, 10.0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_TRUE(r.identifiable[j]) << j;
    EXPECT_DOUBLE_EQ(r.interval95[j].first, l->interval[j].first) << j;
    EXPECT_DOUBLE_EQ(r.interval95[j].second, l->interval[j].second) << j;
    EXPECT_LT(r.interval95[j].second - r.interval95[j].first, 0.07) << j;
  }
  EXPECT_FALSE(r.valley);
  EXPECT_LT(r.axis_ratio, 1.3);
  EXPECT_NEAR(r.ellipse_axis_ratio, 20.0, 1e-9);
  ASSERT_TRUE(r.ellipse_valley);
  EXPECT_NEAR(r.ellipse_interval95[1].second, 0.6 + 1.96 * 0.2, 1e-12);
  std::string all;
  for (auto& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("mu_r: the linearised 95% interval [0.208, 0.992] reaches beyond the 95% likelihood region"),
            std::string::npos) << all;
  EXPECT_EQ(all.find("is not identifiable"), std::string::npos) << all;  // the ellipse's warning withdrawn
  EXPECT_EQ(all.find("valley:"), std::string::npos) << all;
  EXPECT_EQ(all.find("mu_s:"), std::string::npos) << all;  // nothing said against mu_s
}

// A curved valley (a banana): the chi2 surface is low along a quarter circle of radius 0.6 about
// (1.2, 1.2); at the recovered set on it the ellipse is a straight valley along the tangent (axis
// ratio 40). The region's own scatter is far rounder, so the warning takes the local direction, says
// the valley curves, and measures the tangent line inside the region, not the ellipse's length.
TEST(Identifiability, ACurvedValleyKeepsItsLocalDirection) {
  const Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  const double c = 1.2 - 0.6 * std::sqrt(0.5);  // the arc's midpoint, (c, c)
  const Eigen::Vector2d u(std::sqrt(0.5), -std::sqrt(0.5)), v(std::sqrt(0.5), std::sqrt(0.5));
  const Eigen::Matrix2d cov = 0.04 * u * u.transpose() + 2.5e-5 * v * v.transpose();
  RegionReport r = analyse_region(box, {c, c}, cov, 0.10, 10.0);
  ASSERT_TRUE(r.ellipse_interval95.empty());
  ASSERT_NEAR(r.axis_ratio, 40.0, 1e-6);
  auto l = likelihood_region(box, [](const std::vector<double>& p) {
    return std::pow((std::hypot(p[0] - 1.2, p[1] - 1.2) - 0.6) / 0.01, 2);
  }, {c, c}, 1.0);
  ASSERT_TRUE(l);
  EXPECT_LT(l->axis_ratio, 10.0);
  report_likelihood_region(r, box, *l, "a test surface", 0.10, 10.0);
  EXPECT_FALSE(r.identifiable[0]);
  EXPECT_FALSE(r.identifiable[1]);
  ASSERT_TRUE(r.valley);
  EXPECT_NEAR(r.valley->direction[0], u[0], 1e-9);
  EXPECT_NEAR(r.valley->direction[1], u[1], 1e-9);
  // the tangent leaves the band |p - centre| <= 0.6 + ~0.03 at t = +-sqrt(2 * 0.6 * 0.03) ~ 0.19
  EXPECT_GT(r.valley->extent, 0.25);
  EXPECT_LT(r.valley->extent, 0.55);
  EXPECT_DOUBLE_EQ(r.axis_ratio, l->axis_ratio);
  std::string all;
  for (auto& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("local axis ratio 40.0 >= 10"), std::string::npos) << all;
  EXPECT_NE(all.find("the valley curves"), std::string::npos) << all;
}

// A narrow region that ends at a bound is not called identifiable (it may go on beyond the bound),
// and the warning says so rather than quoting a width below the threshold.
TEST(Identifiability, ANarrowRegionAtABoundIsNotIdentifiable) {
  const Box box{{"mu_s", "mu_r"}, {0.05, 0.05}, {1.2, 1.2}};
  Eigen::Matrix2d tight;
  tight << 1e-4, 0, 0, 1e-4;
  RegionReport r = analyse_region(box, {0.6, 0.06}, tight, 0.10, 10.0);
  auto l = likelihood_region(box, [](const std::vector<double>& p) {
    return std::pow((p[0] - 0.6) / 0.01, 2) + std::pow((p[1] - 0.06) / 0.01, 2);
  }, {0.6, 0.06}, 1.0);
  ASSERT_TRUE(l);
  report_likelihood_region(r, box, *l, "a test surface", 0.10, 10.0);
  EXPECT_TRUE(r.identifiable[0]);
  EXPECT_FALSE(r.identifiable[1]);
  EXPECT_DOUBLE_EQ(r.interval95[1].first, 0.05);
  std::string all;
  for (auto& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("mu_r is not identifiable from these targets: its 95% interval [0.05, "), std::string::npos) << all;
  EXPECT_NE(all.find("ends at the bound 0.05"), std::string::npos) << all;
}

TEST(Identifiability, RoundingFollowsTheInterval) {
  EXPECT_EQ(supported_decimals(0.04), 2);
  EXPECT_EQ(supported_decimals(0.3), 1);
  EXPECT_EQ(supported_decimals(2.0), 0);
  EXPECT_DOUBLE_EQ(round_to(0.68314, 2), 0.68);
}

TEST(RunDatabase, RoundTripAndLookup) {
  fs::path d = temp_dir("db");
  {
    RunDatabase db(d / "runs.h5");
    EvalRecord r;
    r.experiment_hash = "abc";
    r.code_version = "9.9";
    r.origin = "grid";
    r.iteration = 3;
    r.params = {{"mu_s", 0.1 + 0.2}, {"mu_r", 0.6}};
    r.seed = 18446744073709551615ull;
    r.result.status = EvalResult::Status::ok;
    r.result.values = {{"alpha1", 41.123456789012345}, {"beta1", 33.5}};
    r.result.not_measurable = {{"alpha2", "no material: chamber empty"}};
    r.result.message = "fine";
    r.result.wall_seconds = 12.5;
    db.append(r);
    EvalRecord f = r;
    f.seed = 2;
    f.result.status = EvalResult::Status::failed;
    f.result.values.clear();
    f.result.message = "engine diverged";
    db.append(f);
  }
  RunDatabase db(d / "runs.h5");
  ASSERT_EQ(db.size(), 2u);
  auto r = db.find("abc", {{"mu_s", 0.1 + 0.2}, {"mu_r", 0.6}}, 18446744073709551615ull);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code_version, "9.9");
  EXPECT_EQ(r->origin, "grid");
  EXPECT_EQ(r->iteration, 3);
  EXPECT_EQ(r->result.values.at("alpha1"), 41.123456789012345);  // bit-exact
  EXPECT_EQ(r->result.not_measurable.at("alpha2"), "no material: chamber empty");
  EXPECT_EQ(r->result.message, "fine");
  EXPECT_EQ(r->result.wall_seconds, 12.5);
  EXPECT_FALSE(db.find("abc", {{"mu_s", 0.3}, {"mu_r", 0.6}}, 18446744073709551615ull));  // 0.1+0.2 != 0.3
  EXPECT_FALSE(db.find("abd", {{"mu_s", 0.1 + 0.2}, {"mu_r", 0.6}}, 18446744073709551615ull));
  auto f = db.find("abc", {{"mu_s", 0.1 + 0.2}, {"mu_r", 0.6}}, 2);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->result.status, EvalResult::Status::failed);
  EXPECT_EQ(f->result.message, "engine diverged");
  fs::remove_all(d);
}

TEST(Runner, ConcurrentJobsAndCacheHitsAreFree) {
  fs::path d = temp_dir("runner");
  SyntheticRigEvaluator ev(SyntheticConfig::parse("delay_ms=2"));
  RunDatabase db(d / "runs.h5");
  GridOptions g;
  g.values = {0.2, 0.4, 0.6, 0.8};
  g.jobs = 4;
  auto a = run_grid(ev, db, g, nullptr);
  EXPECT_EQ(a.new_evaluations, 16);
  auto b = run_grid(ev, db, g, nullptr);  // a rerun: everything from the database
  EXPECT_EQ(b.new_evaluations, 0);
  EXPECT_EQ(b.cache_hits, 16);
  EXPECT_EQ(ev.calls(), 16);
  for (std::size_t i = 0; i < a.runs.size(); ++i)
    EXPECT_EQ(a.runs[i].record.result.values, b.runs[i].record.result.values);
  fs::remove_all(d);
}

// A long calibration says after each run how far it is and how long the rest of its budget
// would take at most.
// "N from the database" counts distinct runs found there: a run met in two batches is one hit,
// and a run this process made is none, however often it is asked for again.
TEST(Runner, CacheHitsCountDistinctRunsNotMadeHere) {
  fs::path d = temp_dir("runner-hits");
  SyntheticRigEvaluator ev(SyntheticConfig::parse(""));
  RunDatabase db(d / "runs.h5");
  const EvalRequest a{{{"mu_s", 0.3}, {"mu_r", 0.3}}, 1}, b{{{"mu_s", 0.6}, {"mu_r", 0.3}}, 1};
  {
    Runner first(ev, db, RunnerOptions{1, 1, -1, "first", false});
    first.run({a});
  }
  Runner r(ev, db, RunnerOptions{1, 1, -1, "second", false});
  r.run({a, b});
  r.run({a, b});
  r.run({b, a, a});
  EXPECT_EQ(r.new_evaluations(), 1);  // b
  EXPECT_EQ(r.cache_hits(), 1);       // a, made by the first runner
  EXPECT_EQ(ev.calls(), 2);
  for (auto& rec : RunDatabase::load_file(d / "runs.h5"))  // each record names the build that made it
    EXPECT_EQ(rec.code_version, cs::version());
  fs::remove_all(d);
}

TEST(Runner, ProgressLinesCountRunsAgainstTheBudget) {
  FunctionEvaluator ev({"mu_s", "mu_r"}, "progress", [](const EvalRequest&) {
    EvalResult r;
    r.status = EvalResult::Status::ok;
    r.values = {{"alpha1", 40.0}};
    r.wall_seconds = 3600;  // an hour each
    return r;
  });
  RunDatabase db;
  RunnerOptions o;
  o.budget = 4;
  o.jobs = 2;
  o.verbose = true;
  Runner runner(ev, db, o);
  std::vector<EvalRequest> reqs;
  for (int s = 1; s <= 3; ++s) reqs.push_back({{{"mu_s", 0.5}, {"mu_r", 0.5}}, static_cast<std::uint64_t>(s)});
  testing::internal::CaptureStderr();
  runner.run(reqs);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("calibration: run 1 of 4: "), std::string::npos) << err;
  EXPECT_NE(err.find("calibration: run 3 of 4: "), std::string::npos) << err;
  // After the third run: one run of an hour left, two at a time -> at most 0.5 h.
  EXPECT_NE(err.find("budget left 1 runs, at most 0.5 h at 2 at once"), std::string::npos) << err;
  EXPECT_EQ(err.find("run 4 of 4"), std::string::npos) << err;
}

// A calibration that dies after k evaluations and is restarted repeats no completed evaluation
// and ends where an uninterrupted one ends.
// Returns the runs the uninterrupted calibration made.
static long killed_and_resumed(long budget, int crash_after) {
  SCOPED_TRACE("budget " + std::to_string(budget) + ", killed after " + std::to_string(crash_after));
  fs::path d = temp_dir("resume");
  SyntheticRigEvaluator base;
  MeasuredAngles m;
  m.experiment = "synthetic";
  auto v = base.evaluate({{{"mu_s", 0.7}, {"mu_r", 0.6}}, 777}).values;
  for (const char* k : {"alpha1", "alpha2", "beta1", "beta2"}) m.targets[k] = {v.at(k), 0.3};
  CalibrationOptions o;
  o.budget = budget;
  o.jobs = 2;

  std::mutex mu;
  std::vector<std::string> first, second;
  std::atomic<int> n{0};
  FunctionEvaluator dying({"mu_s", "mu_r"}, base.experiment_hash(), [&](const EvalRequest& r) {
    if (n++ >= crash_after) throw std::runtime_error("simulated crash");
    std::lock_guard<std::mutex> g(mu);
    first.push_back(record_key("", r.params, r.seed));
    return base.evaluate(r);
  });
  {
    RunDatabase db(d / "runs.h5");
    EXPECT_THROW(calibrate(m, dying, db, o), std::runtime_error);
  }
  FunctionEvaluator counting({"mu_s", "mu_r"}, base.experiment_hash(), [&](const EvalRequest& r) {
    std::lock_guard<std::mutex> g(mu);
    second.push_back(record_key("", r.params, r.seed));
    return base.evaluate(r);
  });
  RunDatabase db(d / "runs.h5");  // what the killed process left
  EXPECT_EQ(db.size(), first.size());
  auto resumed = calibrate(m, counting, db, o);
  std::set<std::string> done(first.begin(), first.end());
  for (auto& k : second) EXPECT_EQ(done.count(k), 0u) << "repeated " << k;
  EXPECT_EQ(std::set<std::string>(second.begin(), second.end()).size(), second.size());

  RunDatabase fresh;  // uninterrupted reference
  auto ref = calibrate(m, base, fresh, o);
  EXPECT_EQ(resumed.runs.size(), ref.runs.size());
  EXPECT_NEAR(resumed.recovered[0], ref.recovered[0], 1e-6);  // summation order differs
  EXPECT_NEAR(resumed.recovered[1], ref.recovered[1], 1e-6);  // summation order differs
  EXPECT_EQ(static_cast<long>(first.size() + second.size()), ref.new_evaluations);
  // The killed process's runs count against the budget of the resumed one: together they spend
  // no more than the budget, as the uninterrupted calibration does.
  EXPECT_LE(ref.new_evaluations, budget);
  EXPECT_EQ(resumed.new_evaluations, static_cast<long>(second.size()));
  fs::remove_all(d);
  return ref.new_evaluations;
}

TEST(Resume, KilledCalibrationRepeatsNoEvaluation) { EXPECT_LT(killed_and_resumed(30, 13), 30); }

// With a budget that binds, the resumed calibration must not get a fresh budget: it stops where the
// uninterrupted one stops.
TEST(Resume, AResumedCalibrationSpendsTheBudgetOnce) { EXPECT_EQ(killed_and_resumed(16, 9), 16); }

// A process killed by SIGKILL in the middle of a calibration leaves a readable database.
TEST(Resume, SigkilledProcessLeavesReadableDatabase) {
  fs::path d = temp_dir("sigkill");
  fs::path dbp = d / "runs.h5";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    SyntheticRigEvaluator base;
    std::atomic<int> n{0};
    FunctionEvaluator ev({"mu_s", "mu_r"}, base.experiment_hash(), [&](const EvalRequest& r) {
      if (++n > 9) ::kill(::getpid(), SIGKILL);
      return base.evaluate(r);
    });
    RunDatabase db(dbp);
    GridOptions g;
    g.jobs = 3;
    run_grid(ev, db, g, nullptr);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  RunDatabase db(dbp);
  EXPECT_GE(db.size(), 6u);
  EXPECT_LE(db.size(), 9u);
  SyntheticRigEvaluator ev;
  GridOptions g;
  auto r = run_grid(ev, db, g, nullptr);
  EXPECT_EQ(r.cache_hits, static_cast<long>(db.size() - r.new_evaluations));
  EXPECT_EQ(r.new_evaluations + r.cache_hits, 81);
  fs::remove_all(d);
}

TEST(Synthetic, TrendsNoiseAndNotMeasurable) {
  SyntheticRigEvaluator ev;
  auto lo = ev.mean({{"mu_s", 0.3}, {"mu_r", 0.3}}), hi = ev.mean({{"mu_s", 0.8}, {"mu_r", 0.8}});
  for (const char* q : {"alpha1", "alpha2", "beta1", "beta2"}) EXPECT_GT(hi[q], lo[q]) << q;
  // shear angles weakly sensitive to mu_r, repose angles strongly
  auto r1 = ev.mean({{"mu_s", 0.7}, {"mu_r", 0.7}});
  auto r0 = ev.mean({{"mu_s", 0.7}, {"mu_r", 0.5}});
  EXPECT_LT(r1["alpha1"] - r0["alpha1"], 0.5 * (r1["beta1"] - r0["beta1"]));
  // replicate noise: sd close to the configured 0.6 deg
  double s2 = 0;
  const int N = 400;
  for (int i = 0; i < N; ++i) {
    double x = ev.evaluate({{{"mu_s", 0.7}, {"mu_r", 0.6}}, static_cast<std::uint64_t>(i)}).values["alpha1"] -
               ev.mean({{"mu_s", 0.7}, {"mu_r", 0.6}})["alpha1"];
    s2 += x * x;
  }
  EXPECT_NEAR(std::sqrt(s2 / N), 0.6, 0.08);
  SyntheticRigEvaluator e2(SyntheticConfig::parse("unmeasurable_below=0.1"));
  auto r = e2.evaluate({{{"mu_s", 0.06}, {"mu_r", 0.5}}, 1});
  EXPECT_TRUE(r.not_measurable.count("alpha1"));
  EXPECT_FALSE(r.values.count("alpha1"));
}

TEST(BadInput, MeasuredFileErrorsNameTheProblem) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      parse_measured(text);
      ADD_FAILURE() << "no error for: " << needle;
    } catch (const cs::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string ok =
      "experiment = \"synthetic\"\n[angles]\nalpha1 = { deg = 40, uncertainty_deg = 1 }\n"
      "alpha2 = { deg = 40, uncertainty_deg = 1 }\nbeta1 = { deg = 30, uncertainty_deg = 1 }\n";
  auto m = parse_measured(ok + "beta2 = { deg = 31, uncertainty_deg = 0.5 }\n[truth]\nmu_s = 0.7\nseed = 3\n");
  EXPECT_EQ(m.targets.at("beta2").value, 31);
  EXPECT_EQ(m.truth->params.at("mu_s"), 0.7);
  expect_error(ok, "angles.beta2");  // missing angle
  expect_error(ok + "beta2 = { deg = 31, uncertainty_deg = -0.5 }\n", "angles.beta2.uncertainty_deg");
  expect_error(ok + "beta2 = { deg = 31, uncertainty_deg = 0.5 }\ncolour = 3\n", "colour");
  expect_error(ok + "beta2 = { deg = 31, uncertainty = 0.5 }\n", "angles.beta2.uncertainty");
  expect_error(ok + "beta2 = { deg = 31, uncertainty_deg = 0.5 }\n[truth]\nmu_x = 0.3\n", "truth.mu_x");
  expect_error(ok + "beta2 = { deg = 31, uncertainty_deg = 0.5 }\n[extra]\nheap_mass = { value = 1, uncertainty = 1 }\n",
               "extra.heap_mass");
}

// A measured file names its experiment relative to its own folder, so `cargoslip calibrate FILE`
// without --experiment finds it from any working directory: every measured file in the project.
TEST(MeasuredFiles, EachNamesAnExperimentThatExists) {
  const std::filesystem::path dir = std::filesystem::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "measured";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    const MeasuredAngles m = read_measured(e.path());
    if (is_synthetic_experiment(m.experiment)) continue;
    EXPECT_TRUE(std::filesystem::is_regular_file(m.experiment_path))
        << e.path() << ": experiment = " << m.experiment << " resolves to " << m.experiment_path;
  }
  EXPECT_GE(files, 3u);
}

// grid --write-measured writes the experiment the way parse_measured resolves it: written for a
// file anywhere, read back from that file, it names the same experiment. Synthetic names stay as
// they are; a file whose name only starts with "synthetic" is a file like any other.
TEST(MeasuredFiles, ExperimentRelativeToInvertsTheResolvingRule) {
  namespace fs = std::filesystem;
  const fs::path cwd = fs::current_path();
  const std::string angles =
      "[angles]\nalpha1 = { deg = 40, uncertainty_deg = 1 }\nalpha2 = { deg = 40, uncertainty_deg = 1 }\n"
      "beta1 = { deg = 30, uncertainty_deg = 1 }\nbeta2 = { deg = 31, uncertainty_deg = 1 }\n";
  for (const char* experiment : {"experiments/rig.toml", "synthetic-rig.toml", "../up/rig.toml"})
    for (const fs::path& file : {fs::path("m.toml"), fs::path("a/b/m.toml"), fs::path("../c/m.toml"), cwd / "d" / "m.toml"}) {
      const std::string written = experiment_relative_to(experiment, file);
      EXPECT_FALSE(fs::path(written).is_absolute()) << written;
      const MeasuredAngles m = parse_measured("experiment = \"" + written + "\"\n" + angles, file);
      EXPECT_EQ(fs::absolute(m.experiment_path).lexically_normal(), fs::absolute(experiment).lexically_normal())
          << experiment << " written for " << file << " as " << written;
    }
  EXPECT_EQ(experiment_relative_to("experiments/rig.toml", "experiments/measured/x.toml"), "../rig.toml");
  for (const std::string& kept : {std::string("synthetic"), std::string("synthetic:noise=0.5"), (cwd / "rig.toml").string()})
    EXPECT_EQ(experiment_relative_to(kept, "a/m.toml"), kept);
  EXPECT_TRUE(is_synthetic_experiment("synthetic:noise=0.5"));
  EXPECT_FALSE(is_synthetic_experiment("synthetic-rig.toml"));
}

TEST(BadInput, UnknownParameterAndInvertedBounds) {
  EXPECT_THROW(parse_bounds("mu_s=0.9:0.2"), cs::InputError);
  EXPECT_THROW(parse_bounds("mu_s=0.1"), cs::InputError);
  SyntheticRigEvaluator ev;
  MeasuredAngles m = measured_from({{"alpha1", 40}, {"alpha2", 40}, {"beta1", 30}, {"beta2", 30}}, 0.3, {});
  RunDatabase db;
  CalibrationOptions o;
  o.free = {"mu_s", "cohesion"};
  try {
    calibrate(m, ev, db, o);
    ADD_FAILURE();
  } catch (const cs::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cohesion"), std::string::npos);
  }
  o.free = {"mu_s", "mu_r"};
  o.targets = {"alpha1", "middle_mass_kg"};  // not in the measured file
  EXPECT_THROW(calibrate(m, ev, db, o), cs::InputError);
  EXPECT_THROW(make_evaluator("experiments/rig.toml", 1), cs::InputError);  // no rig factory set
}
