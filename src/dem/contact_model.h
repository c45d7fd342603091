// cargoslip DEM: the granular contact law, one small piece per concern (as LAMMPS'
// src/GRANULAR/ GranularModel): normal (Hertz), tangential (Mindlin with history and Coulomb
// truncation), rolling (EPSD2). Particle pairs and particle-wall contacts share it: a wall
// contact has R* = R_particle and m* = m_particle (wall radius and mass infinite).
// The paper's Eqs. (8)-(14) and (20), as LIGGGHTS 3.8 codes them
// (pair_style gran model hertz tangential history rolling_friction epsd2).
//
// Each sub-model owns what it needs, as LAMMPS' GRANULAR sub-models do: its Coefficients (doubles
// only, formed once per material pair from PairProperties by from(), and visited field by field
// so the batches can keep them in lanes), kCoefficients of them, and, where it carries memory from
// step to step, its History<V> (kHistory doubles: visit, flip for a pair seen the other way round,
// is_zero). A new sub-model is a struct in this file (or its own header) and one line where the
// law is composed (GranularModel<...> below); the batches, the histories' transfer at list
// builds and the restart file follow from the counts and the visits.
#pragma once
#include <cmath>

#include "dem/lane3.h"
#include "dem/pair_properties.h"
#include "dem/vec.h"

namespace cs::dem {

/// a where c holds, else b, component by component. The sub-models choose with selects, not
/// branches, so that the batch loop over pairs (pair_batch.h) runs as SIMD; both sides are
/// computed, and the side not chosen may hold a quotient by zero, never used.
template <class V>
[[gnu::always_inline]] inline V select(bool c, const V& a, const V& b) {
  return V(c ? a.x() : b.x(), c ? a.y() : b.y(), c ? a.z() : b.z());
}

// Every type and sub-model below is templated on the 3-vector type V: Lane3 for the SIMD lanes
// of both batches, PairBatch for particle pairs and WallBatch for particle-wall contacts
// (pair_batch.h: the engine evaluates every contact there); Vec3 (Eigen) for the stored
// contact histories (ContactHistory) and for the one-contact-at-a-time law the tests check the
// lanes against (tests/dem/contact_law_test.cpp). The arithmetic is the same.

/// What a contact law needs to know about one contact at one instant.
/// n points from the partner (j, or the wall) to particle i; forces returned act on i.
template <class V>
struct ContactKinematicsT {
  V n;              // unit normal, from j to i
  double overlap;   // delta_n > 0
  double Reff;      // R* (Eq. 18); R_i for a wall
  double meff;      // m* (Eq. 19); m_i for a wall
  V v_rel;          // relative velocity of the contact points, i minus j (translation + spin)
  V w_rel;          // omega_i - omega_j (omega_i for a wall)
};

/// The result: force on i, and the rolling torque on i (the tangential force's torque is
/// formed by the caller from the contact radii).
template <class V>
struct ContactResultT {
  V force;        // Fn n + Ft
  V tangential;   // Ft alone (for the lever-arm torque)
  V roll_torque;  // -M_r on i; +M_r on j
  double normal_force;
};

using ContactKinematics = ContactKinematicsT<Vec3>;
using ContactResult = ContactResultT<Vec3>;

/// Calls f on each component of a 3-vector, x, y, z (a history or a coefficient set is read and
/// written lane by lane through such visits: pair_batch.h, state_file.cpp).
template <class V, class F>
[[gnu::always_inline]] inline void visit3(V& v, F&& f) {
  f(v[0]);
  f(v[1]);
  f(v[2]);
}

/// Hertz normal force, Eqs. (9) and (13): Sn = 2 Y* sqrt(R* dn), kn = 4/3 Y* sqrt(R* dn), the
/// elastic part kn dn (the dashpot is the damping piece's).
struct HertzNormal {
  struct Coefficients {
    double Ystar = 0;
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) { f(Ystar); }
  };
  static constexpr int kCoefficients = 1;
  static Coefficients from(const PairProperties& p) { return {p.Ystar}; }

  /// The elastic force kn dn, sqrt(R* dn), and sqrt(m* sqrt(R* dn)): the last one serves both
  /// dashpots, since gamma_n = 2 sqrt(5/6)|beta| sqrt(2 Y* m*) (R* dn)^(1/4) and gamma_t likewise
  /// with 8 G* (ViscoelasticDamping).
  struct Out { double Fe; double sqrt_Rd; double sqrt_m_sqrt_Rd; };
  template <class V>
  [[gnu::always_inline]] static inline Out force(const ContactKinematicsT<V>& k, const Coefficients& c) {
    const double sqrt_Rd = std::sqrt(k.Reff * k.overlap);
    const double q = std::sqrt(k.meff * sqrt_Rd);
    const double kn = (4.0 / 3.0) * c.Ystar * sqrt_Rd;
    return {kn * k.overlap, sqrt_Rd, q};
  }
};

/// Viscoelastic damping of the normal and the tangential spring, Eqs. (10), (12)-(15), as
/// LIGGGHTS' hertz model: gamma_n = 2 sqrt(5/6) |beta| sqrt(Sn m*), Sn = 2 Y* sqrt(R* dn);
/// gamma_t = 2 sqrt(5/6) |beta| sqrt(St m*), St = 8 G* sqrt(R* dn); beta from the restitution
/// (Eq. 15). Both as a coefficient times sqrt(m* sqrt(R* dn)) (HertzNormal::Out).
struct ViscoelasticDamping {
  struct Coefficients {
    double damping_n = 0;  // 2 sqrt(5/6) |beta| sqrt(2 Y*)
    double damping_t = 0;  // 2 sqrt(5/6) |beta| sqrt(8 G*)
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) {
      f(damping_n);
      f(damping_t);
    }
  };
  static constexpr int kCoefficients = 2;
  static Coefficients from(const PairProperties& p) {
    const double d = 2.0 * std::sqrt(5.0 / 6.0) * std::fabs(p.beta);
    return {d * std::sqrt(2.0 * p.Ystar), d * std::sqrt(8.0 * p.Gstar)};
  }
  [[gnu::always_inline]] static inline double gamma_n(const Coefficients& c, double sqrt_m_sqrt_Rd) {
    return c.damping_n * sqrt_m_sqrt_Rd;
  }
  [[gnu::always_inline]] static inline double gamma_t(const Coefficients& c, double sqrt_m_sqrt_Rd) {
    return c.damping_t * sqrt_m_sqrt_Rd;
  }
};

/// Mindlin tangential force with history, Eqs. (11), (12), (14) and Coulomb truncation, as
/// LIGGGHTS' tangential_model_history.h: xi += vt dt, projected onto the tangent plane;
/// Ft = -kt xi - gamma_t vt; if kt|xi| > mu|Fn| the spring force is scaled to mu|Fn| (no
/// dashpot) and xi is reset to match it.
struct MindlinTangentialHistory {
  struct Coefficients {
    double Gstar = 0, mu = 0;
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) {
      f(Gstar);
      f(mu);
    }
  };
  static constexpr int kCoefficients = 2;
  static Coefficients from(const PairProperties& p) { return {p.Gstar, p.mu}; }

  /// The tangential displacement xi (3 doubles).
  static constexpr int kHistory = 3;
  template <class V>
  struct History {
    V shear = V::Zero();
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) { visit3(shear, f); }
    void flip() { shear = -shear; }  // the pair seen from the other particle
    bool is_zero() const { return shear.x() == 0 && shear.y() == 0 && shear.z() == 0; }
  };

  /// gamma_t: the damping piece's tangential coefficient at this contact.
  template <class V>
  [[gnu::always_inline]] static inline V force(const ContactKinematicsT<V>& k, const Coefficients& c,
                                               const V& vt, const HertzNormal::Out& nf, double Fn, double gamma_t,
                                               double dt, History<V>& h, double& kt_out) {
    V& shear = h.shear;
    shear += vt * dt;
    shear -= shear.dot(k.n) * k.n;
    const double kt = 8.0 * c.Gstar * nf.sqrt_Rd;
    kt_out = kt;
    const V Ft_spring = -kt * shear;
    const double Ft_shear2 = kt * kt * shear.squaredNorm();
    const double Ft_friction = c.mu * std::fabs(Fn);
    const bool slip = Ft_shear2 > Ft_friction * Ft_friction;
    // Coulomb: the spring force scaled to mu |Fn|, no dashpot, xi reset to match.
    const V Ft_slip = Ft_spring * (Ft_friction / std::sqrt(Ft_shear2));
    // Sticking: the spring and the dashpot, gamma_t vt (Eqs. 12, 14)
    const V Ft_stick = Ft_spring - gamma_t * vt;
    shear = select<V>(slip, -Ft_slip / kt, shear);
    return select<V>(slip, Ft_slip, Ft_stick);
  }
};

/// EPSD2 rolling resistance, Eq. (20) as LIGGGHTS' rolling_model_epsd2.h: the relative
/// angular velocity without its normal (torsion) part; M = M_prev + kr w_r dt, kr = kt R*^2;
/// |M| limited to mu_r R* |Fn| and the limited value stored; no viscous part.
/// Returns the torque on i (-M).
///
/// LIGGGHTS 3.8 adds to the stored M_prev as it is: when the contact's normal turns (a grain
/// rolling over another, a box tilting), M_prev keeps a part along the new normal, which twists
/// the grain about its contact and which nothing resists (one contact's friction exerts no torque
/// along its own normal), so a grain resting on one contact in a turning box spins up without
/// bound (results/tilt/README.md: 1.8e4 rad/s). With `tangent_plane` = 1 (the material table's
/// rolling_torque_in_tangent_plane) M_prev is first turned into the current tangent plane,
/// M_prev - (M_prev . n) n, as the tangential displacement is (Eq. 11 and its projection, above);
/// with 0 the result is LIGGGHTS' bit for bit (a select, not a product).
struct Epsd2Rolling {
  struct Coefficients {
    double mu_r = 0;
    double tangent_plane = 0;  // 1: the stored torque projected into the tangent plane first
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) {
      f(mu_r);
      f(tangent_plane);
    }
  };
  static constexpr int kCoefficients = 2;
  static Coefficients from(const PairProperties& p) {
    return {p.mu_r, p.rolling_torque_in_tangent_plane ? 1.0 : 0.0};
  }

  /// The stored rolling torque M_r (3 doubles).
  static constexpr int kHistory = 3;
  template <class V>
  struct History {
    V roll = V::Zero();
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) { visit3(roll, f); }
    void flip() { roll = -roll; }
    bool is_zero() const { return roll.x() == 0 && roll.y() == 0 && roll.z() == 0; }
  };

  template <class V>
  [[gnu::always_inline]] static inline V torque(const ContactKinematicsT<V>& k, const Coefficients& c, double kt,
                                                double Fn, double dt, History<V>& h) {
    V& roll = h.roll;
    const V wr_t = k.w_rel - k.w_rel.dot(k.n) * k.n;
    const double kr = kt * k.Reff * k.Reff;
    const V roll_prev = select<V>(c.tangent_plane != 0.0, roll - roll.dot(k.n) * k.n, roll);
    const V M_spring = roll_prev + wr_t * (dt * kr);
    const double M_mag2 = M_spring.squaredNorm();
    const double M_max = std::fabs(Fn) * k.Reff * c.mu_r;
    const V M = select<V>(M_mag2 > M_max * M_max, M_spring * (M_max / std::sqrt(M_mag2)), M_spring);
    const bool rolling = c.mu_r > 0.0;  // mu_r = 0: no rolling resistance, no history
    roll = select<V>(rolling, M, roll);
    return select<V>(rolling, -M, V::Zero());
  }
};

/// A granular model composed of one sub-model per concern. Its coefficients are the sub-models'
/// (formed once per material pair), its history theirs side by side (tangential, then rolling).
template <class Normal, class Damping, class Tangential, class Rolling>
struct GranularModel {
  struct Coefficients {
    typename Normal::Coefficients normal;
    typename Damping::Coefficients damping;
    typename Tangential::Coefficients tangential;
    typename Rolling::Coefficients rolling;
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) {
      normal.visit(f);
      damping.visit(f);
      tangential.visit(f);
      rolling.visit(f);
    }
  };
  static constexpr int kCoefficients =
      Normal::kCoefficients + Damping::kCoefficients + Tangential::kCoefficients + Rolling::kCoefficients;
  static Coefficients from(const PairProperties& p) {
    return {Normal::from(p), Damping::from(p), Tangential::from(p), Rolling::from(p)};
  }

  template <class V>
  struct History : Tangential::template History<V>, Rolling::template History<V> {
    using T = typename Tangential::template History<V>;
    using R = typename Rolling::template History<V>;
    template <class F>
    [[gnu::always_inline]] void visit(F&& f) {
      T::visit(f);
      R::visit(f);
    }
    void flip() {
      T::flip();
      R::flip();
    }
    bool is_zero() const { return T::is_zero() && R::is_zero(); }
    void reset() { *this = History(); }
  };
  static constexpr int kHistory = Tangential::kHistory + Rolling::kHistory;

  template <class V>
  [[gnu::always_inline]] static inline ContactResultT<V> evaluate(const ContactKinematicsT<V>& k,
                                                                  const Coefficients& c, double dt,
                                                                  bool forbid_attraction, History<V>& h) {
    const double vn = k.v_rel.dot(k.n);
    const V vt = k.v_rel - vn * k.n;
    const auto nf = Normal::force(k, c.normal);
    // Fn = kn dn - gamma_n vn (Eq. 9), never attracting where forbidden.
    const double Fn_signed = nf.Fe - Damping::gamma_n(c.damping, nf.sqrt_m_sqrt_Rd) * vn;
    const double Fn = forbid_attraction && Fn_signed < 0 ? 0.0 : Fn_signed;
    double kt = 0;
    // (Not const: GCC's scalar replacement passes over const aggregates, and then the batch
    // loop of pair_batch.h does not vectorise.)
    V Ft = Tangential::force(k, c.tangential, vt, nf, Fn, Damping::gamma_t(c.damping, nf.sqrt_m_sqrt_Rd), dt, h, kt);
    V Mr = Rolling::torque(k, c.rolling, kt, Fn, dt, h);
    return {Fn * k.n + Ft, Ft, Mr, Fn};
  }
};

/// The model of the paper (and the default).
using HertzMindlinEpsd2 = GranularModel<HertzNormal, ViscoelasticDamping, MindlinTangentialHistory, Epsd2Rolling>;
using ContactModel = HertzMindlinEpsd2;

/// The history one contact carries from step to step (ContactModel::kHistory doubles: today the
/// tangential displacement xi and the rolling torque M_r).
template <class V>
using ContactHistoryT = ContactModel::History<V>;
using ContactHistory = ContactHistoryT<Vec3>;

}  // namespace cs::dem
