// cargoslip calibration: the calibration driver. Given measured targets and an evaluator, find
// the free parameters (default mu_s, mu_r) by
//   - "surrogate" (default): a 3^n design, then rounds of {fit response surfaces to every run in
//     the database, solve the inverse problem in Ceres, run the optimum plus points along the
//     confidence region's axes} until converged or the budget is spent;
//   - "nlopt": a global NLopt stage (DIRECT-L, CRS2 or ISRES) then a local derivative-free one
//     (BOBYQA, COBYLA or Nelder-Mead), on the replicate-mean objective; the confidence region
//     then comes from the surrogate fitted to the same runs.
// The budget counts new DEM evaluations (runs found in the database are free).
#pragma once
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "calibration/identifiability.h"
#include "calibration/measured.h"
#include "calibration/objective.h"
#include "calibration/runner.h"

namespace cs::calib {

struct CalibrationOptions {
  std::string method = "surrogate";  // surrogate | nlopt
  std::string global = "directl";    // directl | crs2 | isres | none
  std::string local = "bobyqa";      // bobyqa | cobyla | neldermead | none
  long budget = 40;
  std::vector<std::string> free = {"mu_s", "mu_r"};
  std::map<std::string, std::pair<double, double>> bounds;  // overrides of the defaults
  std::map<std::string, double> fixed;                      // parameters set but not free
  std::vector<std::string> targets;                         // empty: all in the measured file
  int replicates = 0;        // seeds per search point; 0: one seed, scatter pooled from the DB
  int scatter_seeds = 3;     // seeds at the first point when the DB holds no replicate scatter
  std::uint64_t seed = 1;    // first seed of the search
  int jobs = 1, threads = 1;
  double identifiable_fraction = 0.10;
  double valley_ratio = 10.0;
  bool verbose = false;
  std::string experiment;    // the experiment file the runs use, for the outputs (empty: the measured file's)
  int verify = 0;            // DEM runs at the recovered set after the search (fresh seeds), out of the budget
  // Runs nothing: replays the calibration on what the database holds and reports where it stands
  // (calibration.json "from_database": the runs it asked for that are not there yet; "interim"
  // when there are any). For a calibration that spans days, looked at on the way.
  bool from_database = false;
};

/// The DEM check of a calibration's answer: runs at the recovered set with seeds the search did
/// not use there, their mean and scatter per target against the measured value.
struct VerifiedQuantity {
  std::string quantity;
  double target = 0, target_uncertainty = 0;
  int runs = 0;                  // runs in which it was measurable
  double mean = NAN, sd = NAN;   // over those runs (sd: NAN below 2)
  // The pooled replicate sd of one run: the search's replicate groups and the verification runs
  // (one more group) pooled, with its degrees of freedom (sum over groups of runs - 1).
  double replicate_scatter = 0;
  int replicate_scatter_dof = 0;
  // The final surrogate's weighted residual rms for this quantity and its dof: how far single runs
  // fall from the fitted surface (replicate scatter plus any misfit, on many more dof than the
  // replicates). Much above replicate_scatter: the replicates understate the scatter, or the
  // surface misses; NAN where not known.
  double surrogate_residual_sd = NAN;
  double surrogate_residual_dof = 0;
  // One run's sd as the objective takes it (the larger of the two above) and its dof: the
  // scale of within_scatter and z.
  double run_sd = 0;
  double run_sd_dof = 0;
  double deviation = NAN;        // mean - target
  bool within_scatter = false;   // |deviation| <= run_sd
  // deviation / sqrt(target_uncertainty^2 + run_sd^2 / runs): the deviation in units of its own
  // uncertainty (the target's and that of a mean of `runs` runs). consistent: |z| <= z_critical,
  // Student's t at 95% for the Welch-Satterthwaite dof of that uncertainty (the target's taken as
  // known, run_sd estimated with run_sd_dof): 1.96 when the scatter is well known, 3.18 when it
  // rests on 3 dof and dominates.
  double z = NAN;
  double effective_dof = INFINITY;
  double z_critical = 1.959963984540054;
  bool consistent = false;
};
struct Verification {
  std::map<std::string, double> params;
  std::vector<std::uint64_t> seeds;
  int failed = 0;
  std::vector<VerifiedQuantity> quantities;
  bool all_within_scatter = false;
  bool all_consistent = false;
};

/// Default bounds: mu_s, mu_r [0.05, 1.2]; restitution [0.05, 0.95]; wall_friction [0.05, 1.2].
std::pair<double, double> default_bounds(const std::string& name);
/// "mu_s=0.05:1.2,mu_r=0.1:0.9" (InputError for a bad entry or min > max).
std::map<std::string, std::pair<double, double>> parse_bounds(const std::string& spec);
std::vector<std::string> split_list(const std::string& s);

struct HistoryPoint {
  long evaluations = 0;  // distinct runs used so far
  double best_chi2 = 0;  // best observed point
  std::vector<double> estimate;
  std::vector<double> half_width95;  // empty where not computed (nlopt steps)
  std::string stage;
};

struct UsedRun {
  RunOutcome run;
  double chi2 = 0;  // of this run alone against the targets (inf: failed)
};

struct CalibrationResult {
  Box box;
  Objective objective;
  std::vector<double> recovered;
  RegionReport region;
  Eigen::MatrixXd covariance;
  InverseSolution surrogate;               // the final surrogate LSQ solution
  std::vector<double> simulated_at_best;   // surrogate prediction at the recovered set, per target
  std::vector<double> simulated_se;        // its uncertainty (sqrt(se^2 + scatter^2))
  std::vector<double> surrogate_residual_sd;  // per target: the final surface's weighted residual rms
  std::vector<UsedRun> runs;               // every run the calibration used, in order
  std::vector<HistoryPoint> history;
  long new_evaluations = 0, cache_hits = 0, failed_runs = 0;
  double wall_seconds = 0;
  bool truth_in_region = false;
  std::map<std::string, double> base_material;  // the experiment's (Evaluator::base_material)
  std::map<std::string, long> fit_origins;      // successful runs in the final surrogate fit, per origin
  std::optional<Verification> verification;     // with CalibrationOptions::verify > 0
  std::optional<LikelihoodRegion> likelihood;   // the global surrogate's 95% likelihood region (<= 3 free, not nlopt)
  nlohmann::json json;                     // calibration.json
};

CalibrationResult calibrate(const MeasuredAngles& m, Evaluator& ev, RunDatabase& db, const CalibrationOptions& o);

/// InputError unless verify >= 0 and the budget (negative: unlimited) leaves the search a run.
void check_verify_budget(long budget, int verify);

/// calibration.json, evaluations.csv, convergence.csv, fit.csv, region.csv, material.toml
/// (+ PNGs via scripts/plot_calibration.py when python/matplotlib are there).
void write_calibration_outputs(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o,
                               const std::filesystem::path& dir, bool plots = true);

/// The material file the hold run reads: the calibrated set, everything else the experiment's own
/// material (CalibrationResult::base_material; Table 2 where the evaluator gives none, said in
/// the file), and the intervals.
std::string material_toml(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o);

/// Runs scripts/plot_calibration.py with the arguments; a warning on stderr if it cannot.
void run_plot_script(const std::vector<std::string>& args);

}  // namespace cs::calib
