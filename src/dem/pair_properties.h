// cargoslip DEM: what a pair of materials gives a contact law, before any sub-model turns it into
// coefficients of its own (contact_model.h): the effective moduli and the damping ratio of the
// paper's Eqs. (15)-(17), and the pair's restitution, friction and rolling friction.
//   1/Y* = (1-nu1^2)/Y1 + (1-nu2^2)/Y2                       Eq. (16)
//   1/G* = 2(2-nu1)(1+nu1)/Y1 + 2(2-nu2)(1+nu2)/Y2            Eq. (17), standard form (the paper
//                                                              prints (2+nu)(1-nu), a typo)
//   beta = ln e / sqrt(ln^2 e + pi^2)                          Eq. (15)
#pragma once

namespace cs::dem {

struct PairProperties {
  double Ystar = 0, Gstar = 0;  // Eqs. (16), (17) [Pa]
  double beta = 0;              // Eq. (15), <= 0
  double restitution = 1;       // e in (0, 1]
  double mu = 0, mu_r = 0;      // Coulomb friction, rolling friction
  // EPSD2's stored rolling torque: kept as stored (false: LIGGGHTS 3.8's rolling_model_epsd2.h)
  // or first turned into the contact's current tangent plane (true; contact_model.h).
  bool rolling_torque_in_tangent_plane = false;
};

double effective_youngs(double Y1, double nu1, double Y2, double nu2);
double effective_shear(double Y1, double nu1, double Y2, double nu2);
double beta_from_restitution(double e);

}  // namespace cs::dem
