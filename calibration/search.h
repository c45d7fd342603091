// cargoslip calibration: the search. The Calibrator runs the points a method asks for through
// the Runner (the budget, the database's free runs), keeps every run it used and the history,
// and fits the surrogate to the database's compatible runs:
//   - run_surrogate: a 3^n design (n > 3: centre, axial points and corners), then rounds of
//     {local fit around the optimum, Ceres inverse problem, run the optimum and points along
//     the confidence region's axes} until the optimum settles or the budget is spent;
//   - run_nlopt: a global NLopt stage then a local derivative-free one on the replicate-mean
//     objective, then the surrogate fitted to the same runs;
//   - verify: DEM runs at the recovered set with seeds the search did not use there.
// A joint calibration (joint.h) has one evaluator per experiment: every point runs on each
// experiment that gives a target (the same seeds), each run kept under its own experiment, and
// inside the Calibrator a run's quantities carry their experiment's label ("rig/alpha1"), so that
// the fit, the replicate scatter and the chi2 see one list of targets.
#pragma once
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "calibration/box.h"
#include "calibration/identifiability.h"
#include "calibration/measured.h"
#include "calibration/objective.h"
#include "calibration/options.h"
#include "calibration/runner.h"
#include "calibration/surrogate.h"

namespace cs::calib {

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

/// Identifies a calibration (method, seed, replicates, space and targets) as the origin of its
/// runs in the database, so that a resumed one replays: "calibrate:<content hash>".
std::string calibration_origin(const CalibrationOptions& o, const Box& box, const Objective& obj);

struct Calibrator {
  const MeasuredAngles& m;
  Evaluator& ev;                  // the first experiment's
  std::vector<Evaluator*> evs;    // one per experiment (slot); evs[0] == &ev
  std::vector<std::string> labels;  // per slot: the prefix of its quantities' names ("" with one experiment)
  RunDatabase& db;
  const CalibrationOptions& o;
  Box box;
  Objective obj;
  Runner runner;
  std::string origin;
  std::vector<UsedRun> used;
  std::set<std::string> used_keys;
  std::vector<HistoryPoint> history;
  double best_chi2 = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;

  Calibrator(const MeasuredAngles& m_, Evaluator& ev_, RunDatabase& db_, const CalibrationOptions& o_, Box b,
             Objective ob, std::string orig);
  /// A joint calibration: evaluators and labels per experiment (obj.experiment indexes them).
  Calibrator(const MeasuredAngles& m_, std::vector<Evaluator*> evs_, std::vector<std::string> labels_,
             RunDatabase& db_, const CalibrationOptions& o_, Box b, Objective ob, std::string orig);

  /// Every run of every experiment in the database, its quantities named as the objective names
  /// them (labelled in a joint calibration), in database order experiment by experiment.
  std::vector<EvalRecord> all_records() const;
  /// A database record as the Calibrator sees it (its quantities labelled by its experiment's slot).
  EvalRecord labelled(const EvalRecord& r, std::size_t slot) const;
  /// The slot whose experiment a record belongs to (by its hash); npos if none.
  std::size_t slot_of(const EvalRecord& r) const;

  // Surrogate fit around `center` (bandwidth h in unit coordinates; <= 0: global), solve, region.
  struct Analysis {
    std::vector<ResponseSurface> surf;
    InverseSolution sol;
    RegionReport region;
    std::vector<double> pred, pred_sigma;
    std::map<std::string, long> fit_origins;  // successful runs the surrogate was fitted to, per origin
    std::vector<double> sigma;                 // the inverse problem's sigma per target
    bool ok = false;
  };
  Analysis analyse(const std::vector<double>& center, double h, int iteration);

  Analysis run_surrogate();
  Analysis run_nlopt();

  // DEM runs at the recovered set x with `count` seeds the search did not use there (the first
  // free ones from o.seed up, the verification runs of an earlier attempt of this calibration not
  // counting as used, so that a resumed one asks for the same runs and finds them). Recorded under
  // kVerifyIteration, which no search iteration reaches: a replayed search never sees them.
  static constexpr int kVerifyIteration = std::numeric_limits<int>::max();
  // surf: the final analysis' response surfaces, one per quantity (their residual sd enters one
  // run's sd as it does the objective's sigma).
  Verification verify(const std::vector<double>& x_recovered, int count, const std::vector<ResponseSurface>& surf);

 private:
  std::vector<double> x_of(const std::map<std::string, double>& p) const;
  // Does a database record belong to this calibration's parameter space?
  bool compatible(const EvalRecord& r) const;
  void note(const RunOutcome& ro);
  // The slots that give a target (the experiments a point runs on).
  std::vector<std::size_t> active_slots() const;
  // The runs at one point (labelled), averaged experiment by experiment over its targets.
  PointSummary summarize_point(const std::vector<EvalRecord>& labelled_runs) const;
  // One run's chi2 against the targets of its own experiment (inf: failed).
  double run_chi2(const EvalRecord& labelled_run) const;
  // Runs the points (each with its seeds) and returns, per point, the summary (nullopt where the
  // budget ran out).
  std::vector<std::optional<PointSummary>> run_points(const std::vector<std::vector<double>>& xs,
                                                      const std::vector<std::vector<std::uint64_t>>& seeds,
                                                      int iteration);
  // The runs a fit at this iteration may use, in canonical order: with K runs at a time the
  // database holds them in the order they finished, and a fit must not depend on that.
  std::vector<EvalRecord> usable_records(int iteration) const;
  void refresh_scatter(int iteration = 1 << 29);  // from the runs up to this iteration
  bool scatter_known() const;
  // The seeds of a point's replicates: the search's first `count` seeds, the same at every point
  // (a point met again, or one the grid or another calibration ran, is a database hit).
  std::vector<std::uint64_t> seeds_for(int count) const;
  // For the surrogate: the next seed not yet run at this point (a repeat becomes a replicate),
  // counting only the runs visible at this iteration, so a resumed calibration replays exactly.
  std::uint64_t next_seed(const std::vector<double>& x, int iteration) const;
  void push_history(const std::string& stage, const std::vector<double>& est, const std::vector<double>& hw);
  std::vector<std::vector<double>> initial_design() const;
  void ensure_scatter(const std::vector<double>& x0, int iteration);
};

}  // namespace cs::calib
