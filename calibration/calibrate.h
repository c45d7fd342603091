// cargoslip calibration: the calibration driver. Given measured targets and an evaluator, find
// the free parameters (default mu_s, mu_r) by
//   - "surrogate" (default): a 3^n design, then rounds of {fit response surfaces to every run in
//     the database, solve the inverse problem in Ceres, run the optimum plus points along the
//     confidence region's axes} until converged or the budget is spent;
//   - "nlopt": a global NLopt stage (DIRECT-L, CRS2 or ISRES) then a local derivative-free one
//     (BOBYQA, COBYLA or Nelder-Mead), on the replicate-mean objective; the confidence region
//     then comes from the surrogate fitted to the same runs.
// The budget counts new DEM evaluations (runs found in the database are free).
// The pieces: options.h (the options and their checks), search.h (the Calibrator: the runs and
// the surrogate), region_report.h (the reported region and identifiability), and
// calibration_output.cpp (calibration.json and the output folder); calibrate() strings them.
#pragma once
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "calibration/box.h"
#include "calibration/identifiability.h"
#include "calibration/joint.h"
#include "calibration/measured.h"
#include "calibration/objective.h"
#include "calibration/options.h"
#include "calibration/region_report.h"
#include "calibration/runner.h"
#include "calibration/search.h"
#include "calibration/surrogate.h"

namespace cs::calib {

struct CalibrationResult {
  Box box;
  Objective objective;
  std::vector<double> recovered;
  RegionReport region;
  Eigen::MatrixXd covariance;
  InverseSolution surrogate;               // the final surrogate LSQ solution
  std::vector<double> simulated_at_best;   // surrogate prediction at the recovered set, per target
  std::vector<double> simulated_se;        // its uncertainty (sqrt(se^2 + scatter^2))
  std::vector<double> sigma;               // per target: the final inverse problem's sigma (chi2_surrogate's)
  // Per target: its experiment (as named, the calibration.json "experiment" with one) and its
  // quantity as the experiment reports it (chi2_contributions).
  std::vector<std::string> target_experiment, target_quantity;
  // A joint calibration's experiments ({label, experiment, kind, experiment_hash, measured_files}),
  // and all its measured files; empty with one experiment.
  nlohmann::json experiments;
  std::vector<std::string> measured_files;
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
  long likelihood_runs = 0;                     // the runs behind it, and its surfaces' degrees
  std::vector<int> likelihood_degrees;
  std::optional<TruthCheck> truth;              // where the measured file gives the truth (truth_in_region too)
  std::string origin;                           // this calibration's origin of runs (calibration_origin)
  std::string experiment_hash;
  double best_observed_chi2 = INFINITY;         // the best single point the search ran, and where
  std::vector<double> best_observed;
  long missing_search_runs = 0, missing_verification_runs = 0;  // --from-database: asked for, not there
  nlohmann::json json;                     // calibration.json
};

CalibrationResult calibrate(const MeasuredAngles& m, Evaluator& ev, RunDatabase& db, const CalibrationOptions& o);
/// A joint calibration: one evaluator per experiment of j (evs[i] runs j.experiments[i]); the free
/// parameters must be settable on each. With one experiment the same as calibrate(j.merged, ...).
/// The first experiment gives the material file's base material and calibration.json's "experiment".
CalibrationResult calibrate(const JointMeasured& j, const std::vector<Evaluator*>& evs, RunDatabase& db,
                            const CalibrationOptions& o);

/// calibration.json's object (CalibrationResult::json) from the rest of the result; wall_seconds
/// as r has it.
nlohmann::json calibration_json(const CalibrationResult& r, const MeasuredAngles& m, const CalibrationOptions& o);

/// calibration.json, evaluations.csv, convergence.csv, fit.csv, chi2_contributions.csv, region.csv, material.toml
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
