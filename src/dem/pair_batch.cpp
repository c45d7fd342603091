// cargoslip DEM: the pair batch's SIMD loop (see pair_batch.h).
#include "dem/pair_batch.h"

namespace cs::dem {

void PairBatch::evaluate(double dt, bool forbid_attraction) {
#pragma GCC ivdep
  for (int b = 0; b < size; ++b) {
    const double r = std::sqrt(r2[b]);
    const double rs = ri[b] + rj[b];
    ContactKinematicsT<Lane3> kin;
    kin.n = Lane3(dx[b], dy[b], dz[b]) / r;
    kin.overlap = rs - r;
    const double ci = ri[b] - 0.5 * kin.overlap, cj = rj[b] - 0.5 * kin.overlap;
    kin.Reff = ri[b] * rj[b] / rs;
    kin.meff = mi[b] * mj[b] / (mi[b] + mj[b]);
    const Lane3 wi(wix[b], wiy[b], wiz[b]), wj(wjx[b], wjy[b], wjz[b]);
    kin.v_rel = Lane3(dvx[b], dvy[b], dvz[b]) + kin.n.cross(ci * wi + cj * wj);
    kin.w_rel = wi - wj;
    PairCoefficients c;
    c.Ystar = Ystar[b], c.Gstar = Gstar[b], c.damping_n = damping_n[b], c.damping_t = damping_t[b];
    c.mu = mu[b], c.mu_r = mu_r[b];
    ContactHistoryT<Lane3> h;
    h.shear = Lane3(sx[b], sy[b], sz[b]);
    h.roll = Lane3(rx[b], ry[b], rz[b]);
    ContactResultT<Lane3> res = ContactModel::evaluate(kin, c, dt, forbid_attraction, h);  // (not const: see
                                                                                        // contact_model.h)
    const Lane3 nxF = kin.n.cross(res.tangential);
    fx[b] = res.force.x(), fy[b] = res.force.y(), fz[b] = res.force.z();
    nfx[b] = nxF.x(), nfy[b] = nxF.y(), nfz[b] = nxF.z();
    mx[b] = res.roll_torque.x(), my[b] = res.roll_torque.y(), mz[b] = res.roll_torque.z();
    cri[b] = ci, crj[b] = cj;
    sx[b] = h.shear.x(), sy[b] = h.shear.y(), sz[b] = h.shear.z();
    rx[b] = h.roll.x(), ry[b] = h.roll.y(), rz[b] = h.roll.z();
  }
}

void WallBatch::evaluate(double dt, bool forbid_attraction) {
#pragma GCC ivdep
  for (int b = 0; b < size; ++b) {
    ContactKinematicsT<Lane3> kin;
    kin.n = Lane3(nx[b], ny[b], nz[b]);
    kin.overlap = overlap[b];
    kin.Reff = reff[b];
    kin.meff = meff[b];
    kin.v_rel = Lane3(vx[b], vy[b], vz[b]);
    kin.w_rel = Lane3(wx[b], wy[b], wz[b]);
    PairCoefficients c;
    c.Ystar = Ystar[b], c.Gstar = Gstar[b], c.damping_n = damping_n[b], c.damping_t = damping_t[b];
    c.mu = mu[b], c.mu_r = mu_r[b];
    ContactHistoryT<Lane3> h;
    h.shear = Lane3(sx[b], sy[b], sz[b]);
    h.roll = Lane3(rx[b], ry[b], rz[b]);
    ContactResultT<Lane3> res = ContactModel::evaluate(kin, c, dt, forbid_attraction, h);
    const Lane3 nxF = kin.n.cross(res.tangential);
    fx[b] = res.force.x(), fy[b] = res.force.y(), fz[b] = res.force.z();
    nfx[b] = nxF.x(), nfy[b] = nxF.y(), nfz[b] = nxF.z();
    mx[b] = res.roll_torque.x(), my[b] = res.roll_torque.y(), mz[b] = res.roll_torque.z();
    sx[b] = h.shear.x(), sy[b] = h.shear.y(), sz[b] = h.shear.z();
    rx[b] = h.roll.x(), ry[b] = h.roll.y(), rz[b] = h.roll.z();
  }
}

}  // namespace cs::dem
