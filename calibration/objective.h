// cargoslip calibration: the objective. Weighted residuals of the selected targets,
//   r_k = (sim_k - meas_k) / sqrt(sigma_meas_k^2 + sigma_sim_k^2),
// sim_k the mean over the replicate runs (seeds) at one point, sigma_sim_k the per-run
// replicate scatter pooled over every point of the database that has several seeds (a single
// measured run scatters like one simulated run). A quantity that a run could not measure makes
// the point a failed evaluation (reported, never counted as zero).
#pragma once
#include <optional>

#include "calibration/measured.h"
#include "calibration/run_database.h"

namespace cs::calib {

/// Per-run replicate standard deviation of each quantity, pooled over replicate groups.
struct Scatter {
  std::map<std::string, double> sd;
  std::map<std::string, int> dof;  // degrees of freedom behind each estimate (0: none)
  double of(const std::string& q) const {
    auto it = sd.find(q);
    return it == sd.end() ? 0.0 : it->second;
  }
  int dof_of(const std::string& q) const {
    auto it = dof.find(q);
    return it == dof.end() ? 0 : it->second;
  }
};
Scatter pooled_scatter(const std::vector<EvalRecord>& recs, const std::vector<std::string>& quantities);

/// The two-sided 95% critical value of Student's t with nu degrees of freedom (nu may be
/// fractional, as a Welch-Satterthwaite dof is; infinite: 1.96). From the table of t_0.975 for
/// nu <= 30 (interpolated in 1/nu), the Cornish-Fisher expansion above; within 1e-3.
double student_t_975(double nu);

/// The runs at one parameter point, averaged.
struct PointSummary {
  std::map<std::string, double> params;
  int runs = 0;
  std::map<std::string, double> mean;
  std::vector<std::uint64_t> seeds;
  bool failed = false;
  std::string reason;  // why it failed (status message or "quantity: not measurable: why")
};
PointSummary summarize(const std::vector<EvalRecord>& runs_at_point, const std::vector<std::string>& quantities);

struct Objective {
  std::vector<std::string> quantities;  // the selected targets, in order
  std::vector<Target> targets;
  // The experiment (a joint calibration's slot, joint.h) whose runs give each target; empty: all the
  // first (one experiment).
  std::vector<std::size_t> experiment;
  std::size_t experiment_of(std::size_t k) const { return k < experiment.size() ? experiment[k] : 0; }
  Scatter scatter;
  /// sigma of target k: sqrt(sigma_meas^2 + sigma_sim^2).
  double sigma(std::size_t k) const;
  /// Residuals at a point; nullopt (and reason) if the point failed.
  std::optional<std::vector<double>> residuals(const PointSummary& p) const;
  double chi2(const PointSummary& p) const;  // +inf for a failed point
};

/// Objective over the targets named (empty: every target in the measured file). InputError for
/// a target that is unknown or not in the measured file.
Objective make_objective(const MeasuredAngles& m, const std::vector<std::string>& targets, Scatter scatter);

}  // namespace cs::calib
