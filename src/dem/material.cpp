#include "dem/material.h"

#include <cmath>

#include "common/error.h"
#include "dem/vec.h"

namespace cs::dem {

double effective_youngs(double Y1, double nu1, double Y2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / Y1 + (1 - nu2 * nu2) / Y2);
}
double effective_shear(double Y1, double nu1, double Y2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / Y1 + 2 * (2 - nu2) * (1 + nu2) / Y2);
}
double beta_from_restitution(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

void validate(const Material& m) {
  const std::string p = "material '" + m.name + "' ";
  require(std::isfinite(m.youngs_modulus) && m.youngs_modulus > 0, p + "youngs_modulus", m.youngs_modulus,
          "must be positive");
  require(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5, p + "poisson_ratio", m.poisson_ratio,
          "must be in [0, 0.5)");
  require(std::isfinite(m.density) && m.density > 0, p + "density", m.density, "must be positive");
  require(m.restitution > 0 && m.restitution <= 1, p + "restitution", m.restitution, "must be in (0, 1]");
  require(std::isfinite(m.friction) && m.friction >= 0, p + "friction", m.friction, "must be >= 0");
  require(std::isfinite(m.rolling_friction) && m.rolling_friction >= 0, p + "rolling_friction",
          m.rolling_friction, "must be >= 0");
}

int MaterialTable::add(const Material& m) {
  validate(m);
  materials_.push_back(m);
  rebuild();
  return size() - 1;
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  return -1;
}

void MaterialTable::set_pair(int a, int b, double e, double mu, double mu_r) {
  require(a >= 0 && a < size(), "material pair index", a, "unknown material");
  require(b >= 0 && b < size(), "material pair index", b, "unknown material");
  const std::string p = "pair (" + materials_[a].name + ", " + materials_[b].name + ") ";
  require(e > 0 && e <= 1, p + "restitution", e, "must be in (0, 1]");
  require(std::isfinite(mu) && mu >= 0, p + "friction", mu, "must be >= 0");
  require(std::isfinite(mu_r) && mu_r >= 0, p + "rolling_friction", mu_r, "must be >= 0");
  overrides_.push_back({a, b, e, mu, mu_r});
  rebuild();
}

void MaterialTable::set_rolling_torque_in_tangent_plane(bool on) {
  rolling_tangent_plane_ = on;
  rebuild();
}

void MaterialTable::rebuild() {
  n_ = size();
  table_.assign(n_ * n_, {});
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) {
      const Material &A = materials_[a], &B = materials_[b];
      PairCoefficients& c = table_[a * n_ + b];
      c.Ystar = effective_youngs(A.youngs_modulus, A.poisson_ratio, B.youngs_modulus, B.poisson_ratio);
      c.Gstar = effective_shear(A.youngs_modulus, A.poisson_ratio, B.youngs_modulus, B.poisson_ratio);
      // Defaults: the pair takes its restitution from the lower-numbered material; friction
      // and rolling friction likewise. Walls are usually given explicit pairs.
      const Material& D = a <= b ? A : B;
      c.restitution = D.restitution;
      c.mu = D.friction;
      c.mu_r = D.rolling_friction;
    }
  for (const auto& o : overrides_)
    for (auto [x, y] : {std::pair{o.a, o.b}, std::pair{o.b, o.a}}) {
      PairCoefficients& c = table_[x * n_ + y];
      c.restitution = o.e;
      c.mu = o.mu;
      c.mu_r = o.mu_r;
    }
  for (auto& c : table_) {
    c.rolling_torque_in_tangent_plane = rolling_tangent_plane_;
    c.beta = beta_from_restitution(c.restitution);
    c.law = ContactModel::from(c);
  }
}

}  // namespace cs::dem
