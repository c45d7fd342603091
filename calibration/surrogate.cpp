// cargoslip calibration: polynomial response surfaces and the Ceres inverse problem
// (see surrogate.h).
#include "calibration/surrogate.h"

#include <ceres/ceres.h>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cs::calib {

static void exponents(std::size_t n, int degree, std::vector<int>& cur, std::size_t j, int left,
                      std::vector<std::vector<int>>& out) {
  if (j == n) {
    out.push_back(cur);
    return;
  }
  for (int a = 0; a <= left; ++a) {
    cur[j] = a;
    exponents(n, degree, cur, j + 1, left - a, out);
  }
  cur[j] = 0;
}

std::size_t ResponseSurface::terms_for(std::size_t n, int degree) {
  std::vector<std::vector<int>> e;
  std::vector<int> cur(n, 0);
  exponents(n, degree, cur, 0, degree, e);
  return e.size();
}

Eigen::VectorXd ResponseSurface::basis(const std::vector<double>& p) const {
  std::size_t n = box_.size();
  std::vector<double> u(n);
  for (std::size_t j = 0; j < n; ++j) u[j] = box_.to_unit(j, p[j]);
  Eigen::VectorXd b(exps_.size());
  for (std::size_t t = 0; t < exps_.size(); ++t) {
    double v = 1;
    for (std::size_t j = 0; j < n; ++j) v *= std::pow(u[j], exps_[t][j]);
    b[t] = v;
  }
  return b;
}

ResponseSurface ResponseSurface::fit(const Box& box, const std::vector<std::vector<double>>& p,
                                     const std::vector<double>& y, const std::vector<double>& w, int degree,
                                     double ridge) {
  ResponseSurface s;
  s.box_ = box;
  s.degree_ = degree;
  std::vector<int> cur(box.size(), 0);
  exponents(box.size(), degree, cur, 0, degree, s.exps_);
  const std::size_t m = p.size(), t = s.exps_.size();
  Eigen::MatrixXd X(m, t);
  Eigen::VectorXd Y(m), W(m);
  for (std::size_t i = 0; i < m; ++i) {
    X.row(i) = s.basis(p[i]).transpose();
    Y[i] = y[i];
    W[i] = w[i];
  }
  Eigen::MatrixXd A = X.transpose() * W.asDiagonal() * X;
  double diag = A.diagonal().mean();
  A.diagonal().array() += ridge * (diag > 0 ? diag : 1.0);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  s.coef_ = ldlt.solve(X.transpose() * W.asDiagonal() * Y);
  s.cov_unit_ = ldlt.solve(Eigen::MatrixXd::Identity(t, t));
  Eigen::VectorXd res = Y - X * s.coef_;
  double sw = W.sum(), sw2 = W.squaredNorm();
  double ess = sw2 > 0 ? sw * sw / sw2 : 0;  // effective number of points
  double wss = (W.array() * res.array().square()).sum();
  double dof = ess - static_cast<double>(t);
  s.rms_ = (sw > 0 && dof > 0.5) ? std::sqrt(wss / sw * ess / dof) : std::sqrt(sw > 0 ? wss / sw : 0.0);
  s.rms_dof_ = std::max(0.0, dof);
  return s;
}

double ResponseSurface::value(const std::vector<double>& p) const { return basis(p).dot(coef_); }

std::vector<double> ResponseSurface::gradient(const std::vector<double>& p) const {
  std::size_t n = box_.size();
  std::vector<double> u(n), g(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) u[j] = box_.to_unit(j, p[j]);
  for (std::size_t t = 0; t < exps_.size(); ++t) {
    for (std::size_t j = 0; j < n; ++j) {
      if (exps_[t][j] == 0) continue;
      double v = exps_[t][j] * std::pow(u[j], exps_[t][j] - 1);
      for (std::size_t i = 0; i < n; ++i)
        if (i != j) v *= std::pow(u[i], exps_[t][i]);
      g[j] += coef_[t] * v * 2.0 / (box_.hi[j] - box_.lo[j]);
    }
  }
  return g;
}

double ResponseSurface::standard_error(const std::vector<double>& p) const {
  Eigen::VectorXd b = basis(p);
  // Var(fhat) = s^2 b^T (X^T W X)^-1 b for weights that are relative (s from the residuals)
  double q = b.dot(cov_unit_ * b);
  return rms_ * std::sqrt(std::max(0.0, q));
}

namespace {

class InverseCost : public ceres::CostFunction {
 public:
  explicit InverseCost(const InverseProblem& p) : p_(p) {
    set_num_residuals(static_cast<int>(p.surfaces.size() + p.box.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p.box.size()));
  }
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    const std::size_t n = p_.box.size(), m = p_.surfaces.size();
    std::vector<double> p(x[0], x[0] + n);
    for (std::size_t k = 0; k < m; ++k) {
      r[k] = (p_.surfaces[k]->value(p) - p_.measured[k]) / p_.sigma[k];
      if (jac && jac[0]) {
        auto g = p_.surfaces[k]->gradient(p);
        for (std::size_t j = 0; j < n; ++j) jac[0][k * n + j] = g[j] / p_.sigma[k];
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      double range = p_.box.hi[j] - p_.box.lo[j], s = p_.prior_width * range;
      r[m + j] = (p[j] - 0.5 * (p_.box.lo[j] + p_.box.hi[j])) / s;
      if (jac && jac[0])
        for (std::size_t i = 0; i < n; ++i) jac[0][(m + j) * n + i] = (i == j) ? 1.0 / s : 0.0;
    }
    return true;
  }

 private:
  const InverseProblem& p_;
};

}  // namespace

double surrogate_chi2(const InverseProblem& prob, const std::vector<double>& p) {
  double c = 0;
  for (std::size_t k = 0; k < prob.surfaces.size(); ++k) {
    double r = (prob.surfaces[k]->value(p) - prob.measured[k]) / prob.sigma[k];
    c += r * r;
  }
  return c;
}

InverseSolution solve_inverse(const InverseProblem& prob, const std::vector<std::vector<double>>& starts) {
  const std::size_t n = prob.box.size();
  InverseSolution best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (const auto& s0 : starts) {
    std::vector<double> x = s0;
    ceres::Problem problem;
    problem.AddResidualBlock(new InverseCost(prob), nullptr, x.data());
    for (std::size_t j = 0; j < n; ++j) {
      problem.SetParameterLowerBound(x.data(), static_cast<int>(j), prob.box.lo[j]);
      problem.SetParameterUpperBound(x.data(), static_cast<int>(j), prob.box.hi[j]);
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = 200;
    opt.function_tolerance = 1e-12;
    opt.parameter_tolerance = 1e-12;
    opt.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(opt, &problem, &sum);
    if (sum.final_cost < best_cost) {
      best_cost = sum.final_cost;
      best_x = x;
    }
  }
  if (best_x.empty()) throw std::runtime_error("surrogate: no start points");
  best.p = best_x;
  best.chi2 = surrogate_chi2(prob, best.p);
  best.dof = static_cast<int>(prob.surfaces.size()) - static_cast<int>(n);
  // Covariance at the optimum (no bounds: the bounds are only where the search may go).
  {
    std::vector<double> x = best.p;
    ceres::Problem problem;
    problem.AddResidualBlock(new InverseCost(prob), nullptr, x.data());
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.min_reciprocal_condition_number = 1e-30;
    copt.null_space_rank = 0;
    ceres::Covariance cov(copt);
    std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    best.covariance = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
      cov.GetCovarianceBlock(x.data(), x.data(), c.data());
      best.covariance = c;
      best.covariance_ok = c.allFinite();
    }
  }
  if (best.dof > 0) best.inflation = std::max(1.0, best.chi2 / best.dof);
  if (best.covariance_ok) best.covariance *= best.inflation;
  return best;
}

}  // namespace cs::calib
