// cargoslip DEM: particle-wall contacts, their candidates, histories and batches (see
// wall_contacts.h).
#include "dem/wall_contacts.h"

#include <cmath>
#include <unordered_map>

#include "dem/engine_state.h"
#include "dem/pair_batch.h"

namespace cs::dem {

namespace {

/// A particle's geometric contact with one wall element.
struct Hit {
  std::int64_t key;
  int group, surface;  // surface: the triangle's surface, -1 - e for plane e
  Vec3 cp, n;          // contact point, unit normal (wall to particle)
  double overlap;
  bool face;
  int tri;  // triangle index in group, -1 for planes
};

/// A triangle within a particle's radius: the closest point and the distance to it.
struct NearTriangle {
  std::int64_t key;
  int g, tri;
  Vec3 cp, dvec;
  double dist;
};

/// One wall contact of particle i (wall element key, group g, normal n, overlap, contact point cp)
/// into the batch, with its history; its key into the next of the ns slots kept.
[[gnu::always_inline]] inline void add_contact(std::size_t i, std::int64_t key, int g, const Vec3& n, double overlap,
                                               const Vec3& cp, const ContactHistory& hist, const PairCoefficients& c,
                                               std::int64_t* next_key, int& ns, const WallContactInputs& in,
                                               WallBatch& batch) {
  const Particles& p = in.particles;
  const double ri = p.radius[i];
  const double cr = ri - 0.5 * overlap;  // the lever arm c_i
  const Vec3 v_rel = p.v[i] + n.cross(cr * p.omega[i]) - in.moved.velocity(g, cp);
  // The relative rotation: the particle's spin (LIGGGHTS 3.8) or its spin less the wall's.
  const Vec3 w_rel = in.materials.wall_spin_subtracted() ? Vec3(p.omega[i] - in.moved.groups[g].omega) : p.omega[i];
  const int slot = ns < kWallSlots ? ns : -1;
  if (ns < kWallSlots) next_key[ns++] = key;
  batch.add(static_cast<std::uint32_t>(i), slot, n, overlap, ri, p.mass[i], cr, v_rel, w_rel, hist, c);
}

void set_slot_keys(WallSlots& slots, const std::int64_t* next_key, int ns) {
  // Slots are packed from the front (their histories follow when the batch is evaluated); a slot
  // past ns only needs its key cleared (a slot whose key is -1 is never read).
  for (int s = 0; s < kWallSlots; ++s) slots[s].key = s < ns ? next_key[s] : -1;
}

/// The geometric contacts of particle i with its candidates: planes and triangle face contacts in
/// candidate order, then the triangles' edge and vertex contacts (each closest point computed
/// once). Returns how many (at most kMaxWallHits).
int find_hits(std::size_t i, const std::int64_t* cand, const std::int64_t* cand_end, const WallContactInputs& in,
              Hit* hits) {
  const Vec3 xi = in.particles.x[i];
  const double ri = in.particles.radius[i];
  int nh = 0;
  NearTriangle edge[kMaxWallHits];
  int nedge = 0;
  auto accept_triangle = [&](const NearTriangle& c, bool face) {
    const MovedWallGroup& W = in.moved.groups[c.g];
    const WallTriangle& Tr = W.triangles[c.tri];
    // A contact whose point lies on a triangle of the same surface already accepted (faces
    // first) is the same contact seen from a neighbouring triangle: skip it.
    for (int h = 0; h < nh; ++h) {
      if (hits[h].group != c.g || hits[h].surface != Tr.surface || hits[h].tri < 0) continue;
      const WallTriangle& O = W.triangles[hits[h].tri];
      if ((closest_point_on_triangle(c.cp, O.a, O.b, O.c) - c.cp).squaredNorm() <= 1e-18 + 1e-12 * ri * ri) return;
    }
    if (nh >= kMaxWallHits) return;
    hits[nh++] = {c.key, c.g, Tr.surface, c.cp, c.dvec / c.dist, ri - c.dist, face, c.tri};
  };
  for (const std::int64_t* q = cand; q < cand_end; ++q) {
    const std::int64_t key = *q;
    const int g = static_cast<int>(key >> 32), e = static_cast<int>(key & 0xffffffff);
    const MovedWallGroup& W = in.moved.groups[g];
    const int npl = static_cast<int>(W.planes.size());
    if (e < npl) {
      const WallPlane& P = W.planes[e];
      const double dist = (xi - P.point).dot(P.normal);
      if (dist >= ri || nh >= kMaxWallHits) continue;
      hits[nh++] = {key, g, -1 - e, xi - dist * P.normal, P.normal, ri - dist, true, -1};
      continue;
    }
    const WallTriangle& Tr = W.triangles[e - npl];
    const Vec3 cp = closest_point_on_triangle(xi, Tr.a, Tr.b, Tr.c);
    const Vec3 dvec = xi - cp;
    const double d2 = dvec.squaredNorm();
    if (d2 >= ri * ri || d2 == 0.0) continue;
    // Face contact: the closest point lies strictly inside the triangle (normal along the face
    // normal, kept per triangle by MovedWalls::update).
    const Vec3& fn = W.normals[e - npl];
    const double dist = std::sqrt(d2);
    const NearTriangle c{key, g, e - npl, cp, dvec, dist};
    if (std::fabs(std::fabs(dvec.dot(fn)) - dist) <= 1e-9 * ri) accept_triangle(c, true);
    else if (nedge < kMaxWallHits) edge[nedge++] = c;
  }
  for (int m = 0; m < nedge; ++m) accept_triangle(edge[m], false);
  return nh;
}

/// Each hit's slot in `old` (-1: a new contact): the same element; else a vanished contact of
/// the same surface, whose history it inherits (a sphere rolling from one triangle onto its
/// neighbour keeps its history).
void match_slots(const WallSlots& old, const Hit* hits, int nh, const MovedWalls& moved, int* slot_of_hit) {
  bool used[kWallSlots] = {false, false, false, false, false, false};
  for (int h = 0; h < nh; ++h) {
    slot_of_hit[h] = -1;
    for (int s = 0; s < kWallSlots; ++s)
      if (!used[s] && old[s].key == hits[h].key) {
        slot_of_hit[h] = s;
        used[s] = true;
        break;
      }
  }
  auto surface_of = [&](std::int64_t key, int& g) {
    g = static_cast<int>(key >> 32);
    const int e = static_cast<int>(key & 0xffffffff);
    const int npl = static_cast<int>(moved.groups[g].planes.size());
    return e < npl ? -1 - e : moved.groups[g].triangles[e - npl].surface;
  };
  for (int h = 0; h < nh; ++h) {
    if (slot_of_hit[h] >= 0 || hits[h].tri < 0) continue;
    for (int s = 0; s < kWallSlots; ++s) {
      if (used[s] || old[s].key < 0) continue;
      int g;
      const int surf = surface_of(old[s].key, g);
      if (g == hits[h].group && surf == hits[h].surface) {
        slot_of_hit[h] = s;
        used[s] = true;
        break;
      }
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- candidates (list build)
std::uint32_t WallContacts::find_candidates(const Vec3& x, double reach, const std::vector<WallGroup>& walls,
                                            const MovedWalls& moved, std::vector<std::int64_t>& out) {
  std::uint32_t wc = 0;
  for (std::size_t g = 0; g < walls.size(); ++g) {
    if (!walls[g].active) continue;
    const MovedWallGroup& W = moved.groups[g];
    for (std::size_t e = 0; e < W.planes.size(); ++e) {
      const double d = (x - W.planes[e].point).dot(W.planes[e].normal);
      if (d < reach) {
        out.push_back(wall_element_key(static_cast<int>(g), static_cast<int>(e)));
        ++wc;
      }
    }
    const std::size_t np = W.planes.size();
    for (std::size_t e = 0; e < W.triangles.size(); ++e) {
      // A particle farther than the reach from the triangle's bounding box along an axis is
      // farther than that from the triangle: no closest point needed (an exact test).
      const Vec3& blo = W.box_lo[e];
      const Vec3& bhi = W.box_hi[e];
      if ((x.array() <= blo.array() - reach).any() || (x.array() >= bhi.array() + reach).any()) continue;
      const WallTriangle& Tr = W.triangles[e];
      const Vec3 cp = closest_point_on_triangle(x, Tr.a, Tr.b, Tr.c);
      if ((x - cp).squaredNorm() < reach * reach) {
        out.push_back(wall_element_key(static_cast<int>(g), static_cast<int>(np + e)));
        ++wc;
      }
    }
  }
  return wc;
}

// ---------------------------------------------------------------- slots (list build)
std::size_t WallContacts::assign_slot_indices() {
  const std::size_t n = row.empty() ? 0 : row.size() - 1;
  slot_of.resize(n);
  std::int32_t m = 0;
  for (std::size_t i = 0; i < n; ++i) slot_of[i] = has_candidates(i) ? m++ : kNoSlots;
  return static_cast<std::size_t>(m);
}

void WallContacts::carry_slots(const std::vector<std::uint32_t>& prev_index, std::uint32_t none) {
  old_slot_of_.swap(slot_of);
  old_slots_.swap(slots);
  slots.assign(assign_slot_indices(), {});
  const std::size_t n = slot_of.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (slot_of[i] == kNoSlots) continue;
    const std::uint32_t o = prev_index[i];
    if (o != none && o < old_slot_of_.size() && old_slot_of_[o] != kNoSlots) slots[slot_of[i]] = old_slots_[old_slot_of_[o]];
  }
}

void WallContacts::restore_slots(const std::vector<SavedContact>& saved, const std::vector<std::int64_t>& ids) {
  slots.assign(assign_slot_indices(), {});
  const std::size_t n = ids.size();
  std::unordered_map<std::int64_t, std::uint32_t> index_of_id;
  for (std::size_t i = 0; i < n; ++i)
    if (slot_of[i] != kNoSlots) index_of_id[ids[i]] = static_cast<std::uint32_t>(i);
  std::vector<int> used(n, 0);
  for (const auto& c : saved) {
    if (c.b >= 0) continue;
    auto it = index_of_id.find(c.a);
    if (it == index_of_id.end()) continue;
    int& u = used[it->second];
    if (u < kWallSlots) slots_of(it->second)[u++] = {-(c.b + 1), c.h};
  }
}

// ---------------------------------------------------------------- contacts (force pass)
[[gnu::always_inline]] inline void WallContacts::gather_planes(std::size_t i, const WallContactInputs& in,
                                                               WallBatch& batch) {
  const Vec3 xi = in.particles.x[i];
  const double ri = in.particles.radius[i];
  const int nmat = in.materials.size();
  WallSlots& s_i = slots_of(i);
  std::int64_t next_key[kWallSlots];
  int ns = 0, nh = 0;
  for (std::uint32_t q = row[i]; q < row[i + 1]; ++q) {
    const std::int64_t key = keys[q];
    const int g = static_cast<int>(key >> 32);
    const WallPlane& P = in.moved.groups[g].planes[key & 0xffffffff];
    const double dist = (xi - P.point).dot(P.normal);
    if (dist >= ri || nh >= kMaxWallHits) continue;
    ++nh;
    ContactHistory hist;
    for (int s = 0; s < kWallSlots; ++s)
      if (s_i[s].key == key) {
        hist = s_i[s].h;
        break;
      }
    add_contact(i, key, g, P.normal, ri - dist, xi - dist * P.normal, hist,
                *in.pair_table[in.particles.material[i] * nmat + in.walls[g].material], next_key, ns, in, batch);
  }
  set_slot_keys(s_i, next_key, ns);
}

void WallContacts::gather(std::size_t i, const WallContactInputs& in, WallBatch& batch) {
  // Fast path: only plane candidates (the common case in boxes and chambers): each plane
  // contact is its own contact, its history found by key.
  bool planes_only = true;
  for (std::uint32_t q = row[i]; q < row[i + 1] && planes_only; ++q) {
    const std::int64_t key = keys[q];
    planes_only = static_cast<std::size_t>(key & 0xffffffff) < in.moved.groups[key >> 32].planes.size();
  }
  if (planes_only) {
    gather_planes(i, in, batch);
    return;
  }
  // 1. Geometric contacts. 2. Histories.
  Hit hits[kMaxWallHits];
  const int nh = find_hits(i, keys.data() + row[i], keys.data() + row[i + 1], in, hits);
  WallSlots& s_i = slots_of(i);
  const WallSlots& old = s_i;  // read before set_slot_keys below
  int slot_of_hit[kMaxWallHits];
  match_slots(old, hits, nh, in.moved, slot_of_hit);
  // 3. The contacts into the batch for the shared contact law (R* = R_i, m* = m_i).
  const PairCoefficients* coef_cache = nullptr;
  int coef_mat = -1;
  int nslot = 0;
  std::int64_t next_key[kWallSlots];
  for (int h = 0; h < nh; ++h) {
    const Hit& H = hits[h];
    const int wm = in.walls[H.group].material;
    if (wm != coef_mat) {
      coef_cache = &in.materials.pair(in.particles.material[i], wm);
      coef_mat = wm;
    }
    ContactHistory hist;
    if (slot_of_hit[h] >= 0) hist = old[slot_of_hit[h]].h;
    add_contact(i, H.key, H.group, H.n, H.overlap, H.cp, hist, *coef_cache, next_key, nslot, in, batch);
  }
  set_slot_keys(s_i, next_key, nslot);
}

}  // namespace cs::dem
