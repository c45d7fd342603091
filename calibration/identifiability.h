// cargoslip calibration: what the confidence region says. 95% region: the ellipse
// (p - p^)^T C^-1 (p - p^) <= chi2_{n, 0.95}; per-parameter 95% interval p^_j +- 1.96 sqrt(C_jj),
// clipped to the bounds. Identifiability from the eigen-decomposition of C:
//   - parameter j is identifiable iff its interval is at most `fraction` (default 0.10) of its
//     bound range wide;
//   - a valley warning is raised when the axis ratio sqrt(lambda_max / lambda_min) >= `ratio`
//     (default 10) or a parameter is not identifiable (n >= 2), with the major axis' unit vector
//     and the 95% region's length along it (clipped to the bounds).
// Reported values are rounded to the interval: decimals of the half width's first digit.
#pragma once
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "calibration/surrogate.h"

namespace cs::calib {

struct Valley {
  std::vector<double> direction;  // unit vector in parameter space (major axis)
  double extent = 0;              // length of the 95% region along it, inside the bounds
};

struct RegionReport {
  std::vector<double> estimate;
  std::vector<std::pair<double, double>> interval95;
  std::vector<double> half_width95;  // 1.96 sqrt(C_jj), unclipped
  std::vector<bool> identifiable;
  std::vector<int> decimals;  // precision the interval supports
  Eigen::VectorXd eigenvalues;  // ascending
  Eigen::MatrixXd eigenvectors;
  double axis_ratio = 1;
  double chi2_quantile = 0;  // chi2_{n, 0.95}
  std::optional<Valley> valley;
  std::vector<std::string> warnings;
};

double chi2_95(std::size_t dof);
int supported_decimals(double half_width);
double round_to(double x, int decimals);

RegionReport analyse_region(const Box& box, const std::vector<double>& estimate, const Eigen::MatrixXd& cov,
                            double fraction = 0.10, double ratio = 10.0);

/// The warnings' wording, shared by every region that reports them: "NAME is not identifiable
/// from these targets: its 95% interval [lo, hi] spans P% of its bounds (threshold F%)", and a
/// direction as "+0.71 mu_s -0.71 mu_r".
std::string not_identifiable_warning(const std::string& name, double lo, double hi, double range, double fraction);
std::string direction_text(const Box& box, const std::vector<double>& d);

/// Is q inside the 95% ellipse around the estimate?
bool in_region(const RegionReport& r, const Eigen::MatrixXd& cov, const std::vector<double>& q);

}  // namespace cs::calib
