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
    apply_law(b, kin, dt, forbid_attraction);
    cri[b] = ci, crj[b] = cj;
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
    apply_law(b, kin, dt, forbid_attraction);
  }
}

}  // namespace cs::dem
