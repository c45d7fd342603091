// cargoslip DEM engine: integration, neighbour list, pair and wall contacts. See simulation.h.
#include "dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "common/error.h"
#include "dem/pair_batch.h"

namespace cs::dem {

namespace {
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

inline std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}
}  // namespace

// ---------------------------------------------------------------- time step
double rayleigh_time(double r, double rho, double Y, double nu) {
  const double G = Y / (2.0 * (1.0 + nu));
  return kPi * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

double hertz_contact_time(double r, double rho, double Y, double nu, double v) {
  // Two equal spheres: m* = m/2, R* = r/2, Y* = Y / (2 (1 - nu^2)); t_c = 2.87 (m*^2 / (R* Y*^2 v))^(1/5).
  const double m = rho * 4.0 / 3.0 * kPi * r * r * r;
  const double ms = m / 2, Rs = r / 2, Ys = Y / (2.0 * (1.0 - nu * nu));
  return 2.87 * std::pow(ms * ms / (Rs * Ys * Ys * v), 0.2);
}

std::string TimeStepReport::describe() const {
  std::ostringstream os;
  os << "dt = " << dt << " s = " << 100.0 * fraction_rayleigh() << "% of the Rayleigh time (" << rayleigh
     << " s), " << 100.0 * fraction_hertz() << "% of the Hertz contact time at " << impact_speed << " m/s ("
     << hertz << " s)";
  return os.str();
}

// ---------------------------------------------------------------- set-up
Simulation::Simulation(const Settings& s, const MaterialTable& materials) : settings_(s), materials_(materials) {
  require(std::isfinite(s.dt) && s.dt > 0, "dt", s.dt, "must be positive");
  for (int a = 0; a < 3; ++a)
    require(s.domain_hi[a] > s.domain_lo[a], "domain.hi[" + std::to_string(a) + "]", s.domain_hi[a],
            "must exceed domain.lo");
  require(materials.size() > 0, "materials", 0, "at least one material is needed");
  box_len_ = s.domain_hi - s.domain_lo;
  const int nmat = materials_.size();
  coef_.resize(static_cast<std::size_t>(nmat) * nmat);
  for (int a = 0; a < nmat; ++a)
    for (int b = 0; b < nmat; ++b) coef_[a * nmat + b] = &materials_.pair(a, b);
  nt_ = s.threads > 0 ? s.threads : omp_get_max_threads();
  // The largest distance from any axis point to the domain corners bounds wall motion.
  wall_reach_ = 0;
}

std::int64_t Simulation::add_particle(const Vec3& x, const Vec3& v, const Vec3& w, double r, int mat) {
  require(std::isfinite(r) && r > 0, "particle radius", r, "must be positive");
  require(mat >= 0 && mat < materials_.size(), "particle material", mat, "unknown material index");
  require(x.allFinite(), "particle position", x.transpose(), "must be finite");
  for (int a = 0; a < 3; ++a)
    require(x[a] >= settings_.domain_lo[a] && x[a] <= settings_.domain_hi[a], "particle position",
            x.transpose(), "outside the domain");
  const std::int64_t pid = next_id_++;
  const std::size_t i = p_.add(pid, x, v, w, r, materials_.material(mat).density, mat);
  p_.f[i] = p_.mass[i] * settings_.gravity;
  prev_index_.push_back(kNone);
  need_build_ = true;
  return pid;
}

void Simulation::remove_particles(const std::vector<char>& flag) {
  require(flag.size() == p_.size(), "remove_particles flag size", flag.size(), "must equal the particle count");
  std::size_t w = 0;
  for (std::size_t r = 0; r < flag.size(); ++r)
    if (!flag[r]) prev_index_[w++] = prev_index_[r];
  prev_index_.resize(w);
  p_.remove_flagged(flag);
  // Pair histories and wall slots are carried through prev_index_ at the next build.
  need_build_ = true;
}

int Simulation::add_wall_group(const WallGroup& g) {
  require(g.material >= 0 && g.material < materials_.size(), "wall group '" + g.name + "' material", g.material,
          "unknown material index");
  WallGroup c = g;
  for (auto& pl : c.planes) {
    require(pl.normal.norm() > 0, "wall group '" + g.name + "' plane normal", pl.normal.transpose(), "is zero");
    pl.normal.normalize();
  }
  for (const auto& t : c.triangles)
    require((t.b - t.a).cross(t.c - t.a).norm() > 0, "wall group '" + g.name + "' triangle", t.a.transpose(),
            "is degenerate (zero area)");
  if (c.motion.moving()) {
    require(c.motion.axis.norm() > 0, "wall group '" + g.name + "' rotation axis", c.motion.axis.transpose(),
            "is zero");
    c.motion.axis.normalize();
    for (int k = 0; k < 8; ++k) {
      Vec3 corner(k & 1 ? settings_.domain_hi[0] : settings_.domain_lo[0],
                  k & 2 ? settings_.domain_hi[1] : settings_.domain_lo[1],
                  k & 4 ? settings_.domain_hi[2] : settings_.domain_lo[2]);
      wall_reach_ = std::max(wall_reach_, (corner - c.motion.axis_point).norm());
    }
  }
  groups_.push_back(std::move(c));
  world_.emplace_back();
  reconstruct_ = false;
  update_walls(time_);
  need_build_ = true;
  return static_cast<int>(groups_.size()) - 1;
}

int Simulation::find_wall_group(const std::string& name) const {
  for (int k = 0; k < wall_group_count(); ++k)
    if (groups_[k].name == name) return k;
  return -1;
}

void Simulation::set_wall_active(int k, bool active) {
  groups_.at(k).active = active;
  need_build_ = true;
  // After load_state the saved list would be reproduced; a changed wall set needs a real build
  // (the saved contact histories are still carried over, by particle ids).
  reconstruct_ = false;
}

TimeStepReport Simulation::check_time_step(double impact_speed) const {
  TimeStepReport rep;
  rep.dt = settings_.dt;
  rep.impact_speed = impact_speed;
  rep.rayleigh = std::numeric_limits<double>::infinity();
  rep.hertz = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Material& m = materials_.material(p_.material[i]);
    rep.rayleigh = std::min(rep.rayleigh, rayleigh_time(p_.radius[i], m.density, m.youngs_modulus, m.poisson_ratio));
    rep.hertz = std::min(rep.hertz, hertz_contact_time(p_.radius[i], m.density, m.youngs_modulus, m.poisson_ratio,
                                                       impact_speed));
  }
  if (!settings_.allow_unsafe_dt && std::isfinite(rep.rayleigh) &&
      settings_.dt > settings_.max_dt_fraction * rep.rayleigh) {
    std::ostringstream os;
    os << "dt = " << settings_.dt << " s: above the stability limit " << settings_.max_dt_fraction
       << " x Rayleigh time = " << settings_.max_dt_fraction * rep.rayleigh << " s (" << rep.describe()
       << "); reduce dt or set the explicit override";
    throw InputError(os.str());
  }
  return rep;
}

// ---------------------------------------------------------------- walls
void Simulation::update_walls(double t) {
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const WallGroup& G = groups_[g];
    WorldGroup& W = world_[g];
    const RigidMotion& m = G.motion;
    W.R.setIdentity();
    W.omega.setZero();
    W.vel.setZero();
    W.pivot = m.axis_point;
    Vec3 trans = Vec3::Zero();
    if (m.angle) {
      W.R = Eigen::AngleAxisd(m.angle(t), m.axis).toRotationMatrix();
      W.omega = m.axis * (m.angular_rate ? m.angular_rate(t) : 0.0);
    }
    if (m.translation) {
      trans = m.translation(t);
      W.vel = m.velocity ? m.velocity(t) : Vec3::Zero();
    }
    W.shift = trans;
    W.pivot = m.axis_point + trans;
    auto tf = [&](const Vec3& x) -> Vec3 { return W.R * (x - m.axis_point) + m.axis_point + trans; };
    W.planes.resize(G.planes.size());
    for (std::size_t k = 0; k < G.planes.size(); ++k) {
      W.planes[k].point = tf(G.planes[k].point);
      W.planes[k].normal = W.R * G.planes[k].normal;
    }
    W.triangles.resize(G.triangles.size());
    W.normals.resize(G.triangles.size());
    W.box_lo.resize(G.triangles.size());
    W.box_hi.resize(G.triangles.size());
    for (std::size_t k = 0; k < G.triangles.size(); ++k) {
      const WallTriangle& T = G.triangles[k];
      WallTriangle& Tw = W.triangles[k];
      Tw = {tf(T.a), tf(T.b), tf(T.c), T.surface};
      W.normals[k] = (Tw.b - Tw.a).cross(Tw.c - Tw.a).normalized();
      W.box_lo[k] = Tw.a.cwiseMin(Tw.b).cwiseMin(Tw.c);
      W.box_hi[k] = Tw.a.cwiseMax(Tw.b).cwiseMax(Tw.c);
    }
  }
}

Vec3 Simulation::wall_velocity(int g, const Vec3& p) const {
  const WorldGroup& W = world_[g];
  return W.vel + W.omega.cross(p - W.pivot);
}

double Simulation::max_wall_displacement(double t) const {
  double d = 0;
  for (const auto& G : groups_) {
    if (!G.active || !G.motion.moving()) continue;
    double dg = 0;
    if (G.motion.angle) dg += std::fabs(G.motion.angle(t) - G.motion.angle(wall_time_at_build_)) * wall_reach_;
    if (G.motion.translation) dg += (G.motion.translation(t) - G.motion.translation(wall_time_at_build_)).norm();
    d = std::max(d, dg);
  }
  return d;
}

// ---------------------------------------------------------------- periodic helpers
Vec3 Simulation::minimum_image(Vec3 d) const {
  for (int a = 0; a < 3; ++a)
    if (settings_.periodic[a]) d[a] -= box_len_[a] * std::nearbyint(d[a] / box_len_[a]);
  return d;
}

void Simulation::wrap(Vec3& x) const {
  for (int a = 0; a < 3; ++a)
    if (settings_.periodic[a]) {
      if (x[a] < settings_.domain_lo[a]) x[a] += box_len_[a];
      else if (x[a] >= settings_.domain_hi[a]) x[a] -= box_len_[a];
    }
}

// ---------------------------------------------------------------- neighbour list
void Simulation::rebuild(bool sort_allowed) {
  const double t_start = omp_get_wtime();
  const std::size_t n = p_.size();
  rmax_ = 0;
  for (double r : p_.radius) rmax_ = std::max(rmax_, r);
  const double rmax = rmax_;
  if (skin_ <= 0) skin_ = settings_.skin > 0 ? settings_.skin : (rmax > 0 ? 0.5 * rmax : 1e-3);
  const double cutoff = 2 * rmax + skin_;
  for (int a = 0; a < 3; ++a) {
    if (settings_.periodic[a])
      require(box_len_[a] >= 2 * cutoff, "periodic domain length on axis " + std::to_string(a), box_len_[a],
              "must be at least twice the neighbour cutoff");
    ncell_[a] = std::max(1, static_cast<int>(std::floor(box_len_[a] / std::max(cutoff, 1e-12))));
    ncell_[a] = std::min(ncell_[a], 1 << 10);
    cell_size_[a] = box_len_[a] / ncell_[a];
  }
  // Cell of every particle.
  cell_of_.resize(n);
  auto cell_index = [&](const Vec3& x) {
    std::uint32_t c = 0;
    for (int a = 2; a >= 0; --a) {
      int k = static_cast<int>(std::floor((x[a] - settings_.domain_lo[a]) / cell_size_[a]));
      k = std::clamp(k, 0, ncell_[a] - 1);
      c = c * ncell_[a] + k;
    }
    return c;
  };
  // Sort particles by cell from time to time (memory order follows space).
  const bool do_sort = sort_allowed && settings_.sort_every > 0 && (builds_ % settings_.sort_every == 0) && n > 0;
  if (do_sort) {
    for (std::size_t i = 0; i < n; ++i) cell_of_[i] = cell_index(p_.x[i]);
    const std::size_t nc = static_cast<std::size_t>(ncell_[0]) * ncell_[1] * ncell_[2];
    cell_start_.assign(nc + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(n);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    p_.permute(order_);
    std::vector<std::uint32_t> prev(n);
    for (std::size_t k = 0; k < n; ++k) prev[k] = prev_index_[order_[k]];
    prev_index_.swap(prev);
  }
  assign_skins();
  build_lists(p_.x);
  x0_ = p_.x;
  wall_time_at_build_ = time_;
  ++builds_;
  need_build_ = false;
  build_seconds_ += omp_get_wtime() - t_start;
}

void Simulation::assign_skins() {
  // s_i = clamp(|v_i| dt skin_steps, s0, s_cap), s0 = skin/2: a particle at speed |v_i| crosses
  // its share in skin_steps steps. s_cap keeps a fast particle's reach r_i + r_j + s_i + s_j
  // within two cells (the scan below) and, on a periodic axis, within half the box (one image).
  const std::size_t n = p_.size();
  const double s0 = 0.5 * skin_;
  const double rmax = rmax_;
  double s_cap = s0 * std::max(1.0, settings_.skin_cap);
  for (int a = 0; a < 3; ++a) {
    s_cap = std::min(s_cap, cell_size_[a] - rmax);  // 2 rmax + 2 s_cap <= 2 cells
    if (settings_.periodic[a]) s_cap = std::min(s_cap, 0.25 * box_len_[a] - rmax);
  }
  s_cap = std::max(s_cap, s0);
  const double per_speed = settings_.dt * std::max(0, settings_.skin_steps);
  sk_.resize(n);
  inv_sk2_.resize(n);
  fast_.resize(n);
  sk_max_ = s0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::clamp(p_.v[i].norm() * per_speed, s0, s_cap);
    sk_[i] = s;
    inv_sk2_[i] = 1.0 / (s * s);
    fast_[i] = s > s0;
    sk_max_ = std::max(sk_max_, s);
  }
}

void Simulation::build_lists(const std::vector<Vec3>& xs) {
  const std::size_t n = p_.size();
  const double rmax = rmax_;  // (set by rebuild or load_state)
  auto cell_coords = [&](const Vec3& x, int* k) {
    for (int a = 0; a < 3; ++a)
      k[a] = std::clamp(static_cast<int>(std::floor((x[a] - settings_.domain_lo[a]) / cell_size_[a])), 0,
                        ncell_[a] - 1);
  };
  const std::size_t nc = static_cast<std::size_t>(ncell_[0]) * ncell_[1] * ncell_[2];
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    int k[3];
    cell_coords(xs[i], k);
    cell_of_[i] = (static_cast<std::uint32_t>(k[2]) * ncell_[1] + k[1]) * ncell_[0] + k[0];
  }
  cell_start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  {
    std::vector<std::uint32_t>& fill = cell_fill_;
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Old lists (for history transfer), indexed by the previous build's indices.
  // (Kept as members and swapped, so their memory is reused build after build: fresh
  // allocations of this size cost a page fault per 4 KiB.)
  std::vector<std::uint32_t>& old_row = old_row_;
  old_row.swap(row_);
  std::vector<std::uint32_t>& old_j = old_j_;
  old_j.swap(pair_j_);
  std::vector<ContactHistory>& old_h = old_h_;
  old_h.swap(pair_h_);

  const std::size_t old_n = old_row.empty() ? 0 : old_row.size() - 1;

  // Saved contacts (restart): by particle ids.
  std::unordered_map<std::uint64_t, const SavedContact*> saved;
  std::unordered_map<std::int64_t, std::uint32_t> index_of_id;
  const bool from_saved = !pending_contacts_.empty();
  if (from_saved) {
    saved.reserve(pending_contacts_.size() * 2);
    for (const auto& c : pending_contacts_) saved[pair_key(c.a, c.b)] = &c;
  }

  const int T = nt_;
  scratch_j_.resize(T);
  scratch_w_.resize(T);
  row_.assign(n + 1, 0);
  wrow_.assign(n + 1, 0);
  std::vector<std::size_t> chunk_pairs(T + 1, 0), chunk_walls(T + 1, 0);
  const double skin = skin_;
  const double sk_max = sk_max_;
  const bool any_periodic = settings_.periodic[0] || settings_.periodic[1] || settings_.periodic[2];

#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
    const std::size_t lo = n * t / nth, hi = n * (t + 1) / nth;
    auto& J = scratch_j_[t];
    auto& Wc = scratch_w_[t];
    J.clear();
    Wc.clear();
    for (std::size_t i = lo; i < hi; ++i) {
      int k[3];
      cell_coords(xs[i], k);
      const double ri = p_.radius[i];
      const double si = sk_[i];
      const bool fast = fast_[i];
      std::uint32_t cnt = 0;
      // Distinct neighbour cells, in increasing index (periodic wrap may alias when there are few
      // cells). A pair of two particles at the base share s0 lies within one cell; a pair with a
      // fast particle (s_i > s0) is found by the fast one's scan, within two cells.
      int reach[3] = {1, 1, 1};
      if (fast)
        for (int a = 0; a < 3; ++a)
          reach[a] = std::min(2, static_cast<int>(std::ceil((ri + rmax + si + sk_max) / cell_size_[a])));
      int cells[125];
      int ncells = 0;
      if (!any_periodic) {
        // In increasing cell index order already (z, then y, then x), no aliasing.
        for (int z = std::max(0, k[2] - reach[2]); z <= std::min(ncell_[2] - 1, k[2] + reach[2]); ++z)
          for (int y = std::max(0, k[1] - reach[1]); y <= std::min(ncell_[1] - 1, k[1] + reach[1]); ++y)
            for (int x = std::max(0, k[0] - reach[0]); x <= std::min(ncell_[0] - 1, k[0] + reach[0]); ++x)
              cells[ncells++] = (z * ncell_[1] + y) * ncell_[0] + x;
      } else {
      for (int dz = -reach[2]; dz <= reach[2]; ++dz)
        for (int dy = -reach[1]; dy <= reach[1]; ++dy)
          for (int dx = -reach[0]; dx <= reach[0]; ++dx) {
            int q[3] = {k[0] + dx, k[1] + dy, k[2] + dz};
            bool ok = true;
            for (int a = 0; a < 3; ++a) {
              if (q[a] < 0 || q[a] >= ncell_[a]) {
                if (settings_.periodic[a]) q[a] = ((q[a] % ncell_[a]) + ncell_[a]) % ncell_[a];
                else ok = false;
              }
            }
            if (!ok) continue;
            const int c = (q[2] * ncell_[1] + q[1]) * ncell_[0] + q[0];
            bool dup = false;
            for (int m = 0; m < ncells; ++m) dup |= cells[m] == c;
            if (!dup) cells[ncells++] = c;
          }
      std::sort(cells, cells + ncells);
      }
      if (!fast) {
        for (int m = 0; m < ncells; ++m) {
          const int c = cells[m];
          // A cell's particles are listed in increasing index (the counting sort above), and
          // this half of the list keeps j > i only: skip a cell whose last particle is <= i, and
          // go straight to the first j > i in the others. Fast j: found by j's own scan.
          const std::uint32_t e = cell_start_[c + 1];
          std::uint32_t s = cell_start_[c];
          if (s == e || order_[e - 1] <= i) continue;
          while (order_[s] <= i) ++s;
          for (; s < e; ++s) {
            const std::uint32_t j = order_[s];
            if (fast_[j]) continue;
            const double cut = ri + p_.radius[j] + skin;
            const Vec3 dij = any_periodic ? minimum_image(xs[i] - xs[j]) : Vec3(xs[i] - xs[j]);
            if (dij.squaredNorm() < cut * cut) {
              J.push_back(j);
              ++cnt;
            }
          }
        }
      } else {
        // A fast particle lists its pairs with every particle at the base share and with the
        // fast ones after it (so each pair once); its row may hold j < i.
        for (int m = 0; m < ncells; ++m) {
          const int c = cells[m];
          for (std::uint32_t s = cell_start_[c], e = cell_start_[c + 1]; s < e; ++s) {
            const std::uint32_t j = order_[s];
            if (j == i || (fast_[j] && j < i)) continue;
            const double cut = ri + p_.radius[j] + (si + sk_[j]);
            const Vec3 dij = any_periodic ? minimum_image(xs[i] - xs[j]) : Vec3(xs[i] - xs[j]);
            if (dij.squaredNorm() < cut * cut) {
              J.push_back(j);
              ++cnt;
            }
          }
        }
      }
      // Keep each row sorted by j so memory is walked in order.
      std::sort(J.end() - cnt, J.end());
      row_[i + 1] = cnt;
      // Wall candidates: a wall's gap below s_i + s0 (ri + skin for a particle at the base share:
      // s0 + s0 is skin exactly).
      const double wall_reach = ri + (si + 0.5 * skin);
      std::uint32_t wc = 0;
      for (std::size_t g = 0; g < groups_.size(); ++g) {
        if (!groups_[g].active) continue;
        const WorldGroup& W = world_[g];
        for (std::size_t e = 0; e < W.planes.size(); ++e) {
          const double d = (xs[i] - W.planes[e].point).dot(W.planes[e].normal);
          if (d < wall_reach) {
            Wc.push_back(wall_key(static_cast<int>(g), static_cast<int>(e)));
            ++wc;
          }
        }
        const std::size_t np = W.planes.size();
        const double reach = wall_reach;
        for (std::size_t e = 0; e < W.triangles.size(); ++e) {
          // A particle farther than the reach from the triangle's bounding box along an axis is
          // farther than that from the triangle: no closest point needed (an exact test).
          const Vec3& blo = W.box_lo[e];
          const Vec3& bhi = W.box_hi[e];
          if ((xs[i].array() <= blo.array() - reach).any() || (xs[i].array() >= bhi.array() + reach).any()) continue;
          const WallTriangle& Tr = W.triangles[e];
          const Vec3 cp = closest_point_on_triangle(xs[i], Tr.a, Tr.b, Tr.c);
          if ((xs[i] - cp).squaredNorm() < wall_reach * wall_reach) {
            Wc.push_back(wall_key(static_cast<int>(g), static_cast<int>(np + e)));
            ++wc;
          }
        }
      }
      wrow_[i + 1] = wc;
    }
    chunk_pairs[t + 1] = J.size();
    chunk_walls[t + 1] = Wc.size();
#pragma omp barrier
#pragma omp single
    {
      for (int q = 0; q < nth; ++q) {
        chunk_pairs[q + 1] += chunk_pairs[q];
        chunk_walls[q + 1] += chunk_walls[q];
      }
      for (std::size_t i = 0; i < n; ++i) {
        row_[i + 1] += row_[i];
        wrow_[i + 1] += wrow_[i];
      }
      pair_i_.resize(chunk_pairs[nth]);
      pair_j_.resize(chunk_pairs[nth]);
      pair_h_.resize(chunk_pairs[nth]);
      pair_live_.resize(chunk_pairs[nth]);
      wcand_.resize(chunk_walls[nth]);
    }
    std::copy(J.begin(), J.end(), pair_j_.begin() + chunk_pairs[t]);
    std::copy(Wc.begin(), Wc.end(), wcand_.begin() + chunk_walls[t]);
  }

  // First index of every pair, and the history carried over from the last build.
#pragma omp parallel for schedule(static) num_threads(T)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = row_[i]; k < row_[i + 1]; ++k) {
      pair_i_[k] = static_cast<std::uint32_t>(i);
      const std::uint32_t j = pair_j_[k];
      ContactHistory h;
      if (from_saved) {
        auto it = saved.find(pair_key(p_.id[i], p_.id[j]));
        if (it != saved.end()) h = it->second->h;
        else if ((it = saved.find(pair_key(p_.id[j], p_.id[i]))) != saved.end()) {
          h.shear = -it->second->h.shear;
          h.roll = -it->second->h.roll;
        }
      } else {
        const std::uint32_t oi = prev_index_[i], oj = prev_index_[j];
        if (oi != kNone && oj != kNone && oi < old_n && oj < old_n) {
          // The old pair sits in row oi (same orientation) or row oj (flipped: the history is
          // relative to the first particle). Rows are sorted by j.
          auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
            const auto first = old_j.begin() + old_row[a], last = old_j.begin() + old_row[a + 1];
            const auto it = std::lower_bound(first, last, b);
            return it != last && *it == b ? it - old_j.begin() : -1;
          };
          if (const std::int64_t q = find(oi, oj); q >= 0) {
            h = old_h[q];
          } else if (const std::int64_t r = find(oj, oi); r >= 0) {
            h = old_h[r];
            h.shear = -h.shear;
            h.roll = -h.roll;
          }
        }
      }
      pair_h_[k] = h;
      pair_live_[k] = !(h.shear.isZero(0) && h.roll.isZero(0));
    }
  }
  // Per-thread force and torque accumulators (sized here, never in the hot loop).
  thread_maxq_.assign(T, 0.0);
  thread_out_.assign(T, 0);
  acc_f_.resize(T);
  acc_t_.resize(T);
  for (int q = 0; q < T; ++q) {
    acc_f_[q].resize(n);
    acc_t_[q].resize(n);
  }

  // Wall contact slots follow their particle.
  if (from_saved) {
    wslots_.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) index_of_id[p_.id[i]] = static_cast<std::uint32_t>(i);
    std::vector<int> used(n, 0);
    for (const auto& c : pending_contacts_) {
      if (c.b >= 0) continue;
      auto it = index_of_id.find(c.a);
      if (it == index_of_id.end()) continue;
      int& u = used[it->second];
      if (u < kWallSlots) wslots_[it->second][u++] = {-(c.b + 1), c.h};
    }
    pending_contacts_.clear();
  } else {
    // Without a sort the particles only moved down (removals) or were appended: move the slots
    // forward in place (slot o >= i is read before it is overwritten). A sort permutes: copy.
    const std::size_t old_size = wslots_.size();
    bool forward = true;
    for (std::size_t i = 0; i < n && forward; ++i) forward = prev_index_[i] == kNone || prev_index_[i] >= i;
    if (forward) {
      if (wslots_.size() < n) wslots_.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t o = prev_index_[i];
        if (o == kNone || o >= old_size) wslots_[i] = {};
        else if (o != i) wslots_[i] = wslots_[o];
      }
      wslots_.resize(n);
    } else {
      std::vector<std::array<WallContact, kWallSlots>> old_ws;
      old_ws.swap(wslots_);
      wslots_.assign(n, {});
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t o = prev_index_[i];
        if (o != kNone && o < old_ws.size()) wslots_[i] = old_ws[o];
      }
    }
  }
  // A particle with no wall candidates in this list has no wall contact while the list lasts:
  // its slots are cleared now, once, so the force pass need not look at them (a strided read of
  // every particle's slots, each step, was 7 % of a step on a 20,000-sphere bed).
  for (std::size_t i = 0; i < n; ++i)
    if (wrow_[i + 1] == wrow_[i] && wslots_[i][0].key >= 0) wslots_[i] = {};
  build_ids_ = p_.id;
  prev_index_.resize(n);
  for (std::size_t i = 0; i < n; ++i) prev_index_[i] = static_cast<std::uint32_t>(i);
  balance_threads(xs);
}

void Simulation::balance_threads(const std::vector<Vec3>& xs) {
  // Relative costs measured with callgrind on a settled bed: a listed pair that is not touching
  // ~1, a touching pair ~6; a particle's sum over the accumulators ~1, each wall candidate ~4.
  const int T = nt_;
  const std::size_t n = p_.size(), np = pair_j_.size();
  if (T == 1) {  // one thread: everything is its share
    pair_split_ = {0, np};
    part_split_ = {0, n};
    acc_lo_.assign(1, 0);
    acc_hi_.assign(1, n);
    used_lo_.assign(1, 0);
    used_hi_.assign(1, 0);
    return;
  }
  auto split = [T](std::vector<std::size_t>& out, std::size_t count, auto weight) {
    out.assign(T + 1, count);
    out[0] = 0;
    double total = 0;
    for (std::size_t k = 0; k < count; ++k) total += weight(k);
    double acc = 0;
    int t = 1;
    for (std::size_t k = 0; k < count && t < T; ++k) {
      acc += weight(k);
      while (t < T && acc >= total * t / T) out[t++] = k + 1;
    }
  };
  split(pair_split_, np, [&](std::size_t k) {
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    const double rs = p_.radius[i] + p_.radius[j];
    return minimum_image(xs[i] - xs[j]).squaredNorm() < rs * rs ? 6.0 : 1.0;
  });
  split(part_split_, n, [&](std::size_t i) { return 1.0 + 4.0 * (wrow_[i + 1] - wrow_[i]); });
  // The particles each thread's pairs touch (rows ascend, so the first is its first row's i).
  acc_lo_.assign(T, 0);
  acc_hi_.assign(T, 0);
  for (int t = 0; t < T; ++t) {
    const std::size_t k_lo = pair_split_[t], k_hi = pair_split_[t + 1];
    if (k_lo >= k_hi) continue;
    // (rows ascend; a fast particle's row may reach below its i)
    std::uint32_t lo = pair_i_[k_lo], hi = pair_i_[k_hi - 1];
    for (std::size_t k = k_lo; k < k_hi; ++k) {
      lo = std::min(lo, pair_j_[k]);
      hi = std::max(hi, pair_j_[k]);
    }
    acc_lo_[t] = lo;
    acc_hi_[t] = static_cast<std::size_t>(hi) + 1;
  }
  used_lo_.assign(T, 0);
  used_hi_.assign(T, 0);
}

// ---------------------------------------------------------------- forces
template <bool Periodic>
[[gnu::always_inline]] inline void Simulation::kick_drift_one(std::size_t i, int kicks, double& maxq, bool& out) {
  // Velocity Verlet (LIGGGHTS' nve/sphere): v += dt/2 F/m, omega += dt/2 T/I (once to close the
  // last step, once more to open this one: the same two additions as two passes, so the same
  // bits), then x += dt v.
  const double dt = settings_.dt;
  Vec3* const px = p_.x.data();
  Vec3* const pv = p_.v.data();
  Vec3* const pw = p_.omega.data();
  const Vec3 f = p_.f[i], t = p_.torque[i];
  const double hm = 0.5 * dt * p_.inv_mass[i], hI = 0.5 * dt * p_.inv_inertia[i];
  Vec3 v = pv[i], w = pw[i];
  for (int k = 0; k < kicks; ++k) {
    v += hm * f;
    w += hI * t;
  }
  pv[i] = v;
  pw[i] = w;
  Vec3 x = px[i] + dt * v;
  if constexpr (!Periodic) {
    maxq = std::max(maxq, (x - x0_[i]).squaredNorm() * inv_sk2_[i]);
    out |= (x.array() < settings_.domain_lo.array()).any() || (x.array() > settings_.domain_hi.array()).any();
  } else {
    wrap(x);
    maxq = std::max(maxq, minimum_image(x - x0_[i]).squaredNorm() * inv_sk2_[i]);
    for (int a = 0; a < 3; ++a)
      out |= !settings_.periodic[a] && (x[a] < settings_.domain_lo[a] || x[a] > settings_.domain_hi[a]);
  }
  px[i] = x;
}

void Simulation::kick_drift() {
  const std::size_t n = p_.size();
  const bool periodic = settings_.periodic[0] || settings_.periodic[1] || settings_.periodic[2];
  double maxq = 0;
  bool out = false;
#pragma omp parallel for schedule(static) num_threads(nt_) reduction(max : maxq) reduction(|| : out)
  for (std::size_t i = 0; i < n; ++i) {
    if (periodic) kick_drift_one<true>(i, 1, maxq, out);
    else kick_drift_one<false>(i, 1, maxq, out);
  }
  drift_maxq_ = maxq;
  drift_out_ = out;
}

void Simulation::compute_forces(AfterForces after) {
  const std::size_t n = p_.size();
  const std::size_t np = pair_j_.size();
  const double dt = settings_.dt;
  const bool no_attr = settings_.forbid_attraction;
  const int nmat = materials_.size();
  const PairCoefficients* const* coef = coef_.data();
  const bool periodic = settings_.periodic[0] || settings_.periodic[1] || settings_.periodic[2];
  const Vec3* x = p_.x.data();
  const Vec3* v = p_.v.data();
  const Vec3* w = p_.omega.data();
  const double* rad = p_.radius.data();
  const double* mass = p_.mass.data();
  const std::int32_t* mat = p_.material.data();

  std::fill(thread_maxq_.begin(), thread_maxq_.end(), 0.0);  // (a thread OpenMP does not start
  std::fill(thread_out_.begin(), thread_out_.end(), 0);         //  leaves its entry at zero)
#pragma omp parallel num_threads(nt_)
  {
    // Each thread accumulates its static share of the pairs into its own arrays (no locks, no
    // atomics); the sum over threads is taken in thread order, so a given thread count always
    // gives the same bits.
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
    const bool balanced = nth == nt_ && pair_split_.size() == static_cast<std::size_t>(nt_) + 1 &&
                          pair_split_.back() == np && part_split_.back() == n;
    Vec3* F = acc_f_[t].data();
    Vec3* M = acc_t_[t].data();
    // Only the particles this thread's pairs touch, [acc_lo_, acc_hi_), are zeroed and summed:
    // with particles sorted by cell a thread's pairs reach little beyond its own rows.
    const std::size_t a_lo = balanced ? acc_lo_[t] : 0, a_hi = balanced ? acc_hi_[t] : n;
    used_lo_[t] = a_lo;
    used_hi_[t] = a_hi;
    std::fill(F + a_lo, F + a_hi, Vec3::Zero());
    std::fill(M + a_lo, M + a_hi, Vec3::Zero());
    const std::size_t k_lo = balanced ? pair_split_[t] : np * t / nth;
    const std::size_t k_hi = balanced ? pair_split_[t + 1] : np * (t + 1) / nth;
    // Touching pairs go through the contact law a batch at a time (pair_batch.h); the batch's
    // forces are added in pair order, as one pair at a time would add them.
    PairBatch batch;
    auto flush = [&] {
      batch.evaluate(dt, no_attr);
      for (int b = 0; b < batch.size; ++b) {
        const std::uint32_t i = batch.i[b], j = batch.j[b];
        const Vec3 f(batch.fx[b], batch.fy[b], batch.fz[b]);
        const Vec3 nxF(batch.nfx[b], batch.nfy[b], batch.nfz[b]);
        const Vec3 mr(batch.mx[b], batch.my[b], batch.mz[b]);
        F[i] += f;
        F[j] -= f;
        M[i] += -batch.cri[b] * nxF + mr;
        M[j] += -batch.crj[b] * nxF - mr;
        ContactHistory& h = pair_h_[batch.k[b]];
        h.shear = Vec3(batch.sx[b], batch.sy[b], batch.sz[b]);
        h.roll = Vec3(batch.rx[b], batch.ry[b], batch.rz[b]);
      }
      batch.size = 0;
    };
    // Two passes over each chunk of listed pairs. The first only tests contact and writes the
    // touching pairs' indices into a compact list (the index stored whatever the outcome, the count
    // advanced by it: no branch on the outcome, which is close to a coin toss in a dense pile, so
    // the loads of many pairs are in flight at once); a separated pair's history is dropped there
    // (a branch taken only when a contact ends). The second gathers the touching pairs into the
    // batch. Same pairs, same order, same arithmetic: the same bits as one pass.
    constexpr std::size_t kChunk = 256;
    std::uint32_t touching[kChunk];
    for (std::size_t k0 = k_lo; k0 < k_hi; k0 += kChunk) {
      const std::size_t k1 = std::min(k0 + kChunk, k_hi);
      std::size_t nt = 0;
      for (std::size_t k = k0; k < k1; ++k) {
        const std::uint32_t i = pair_i_[k], j = pair_j_[k];
        Vec3 d = x[i] - x[j];
        if (periodic) d = minimum_image(d);
        const double rs = rad[i] + rad[j];
        const bool touch = d.squaredNorm() < rs * rs;
        touching[nt] = static_cast<std::uint32_t>(k);
        nt += touch;
        // Separated: the history is dropped (written only if there is one to drop).
        const unsigned drop = static_cast<unsigned>(!touch) & static_cast<unsigned>(pair_live_[k]);
        if (drop) {
          pair_h_[k].reset();
          pair_live_[k] = 0;
        }
      }
      for (std::size_t q = 0; q < nt; ++q) {
        const std::uint32_t k = touching[q];
        const std::uint32_t i = pair_i_[k], j = pair_j_[k];
        Vec3 d = x[i] - x[j];
        if (periodic) d = minimum_image(d);
        const double r2 = d.squaredNorm();
        pair_live_[k] = 1;
        batch.add(k, i, j, d, r2, rad[i], rad[j], mass[i], mass[j], v[i] - v[j], w[i], w[j], pair_h_[k],
                  *coef[mat[i] * nmat + mat[j]]);
        if (batch.full()) flush();
      }
    }
    flush();
#pragma omp barrier
    const std::size_t i_lo = balanced ? part_split_[t] : n * t / nth;
    const std::size_t i_hi = balanced ? part_split_[t + 1] : n * (t + 1) / nth;
    double maxq = 0;
    bool out = false;
    // Wall contacts go through the contact law a batch at a time too (pair_batch.h); a particle's
    // contacts are never split between two batches, and each particle's wall forces are summed
    // in contact order and added to its pair forces, as one contact at a time would add them.
    WallBatch walls;
    auto flush_walls = [&] {
      walls.evaluate(dt, no_attr);
      for (int b = 0; b < walls.size;) {
        const std::uint32_t i = walls.p[b];
        Vec3 fw = Vec3::Zero(), tw = Vec3::Zero();
        for (; b < walls.size && walls.p[b] == i; ++b) {
          fw += Vec3(walls.fx[b], walls.fy[b], walls.fz[b]);
          tw += -walls.cr[b] * Vec3(walls.nfx[b], walls.nfy[b], walls.nfz[b]) +
                Vec3(walls.mx[b], walls.my[b], walls.mz[b]);
          if (walls.slot[b] >= 0) {
            ContactHistory& h = wslots_[i][walls.slot[b]].h;
            h.shear = Vec3(walls.sx[b], walls.sy[b], walls.sz[b]);
            h.roll = Vec3(walls.rx[b], walls.ry[b], walls.rz[b]);
          }
        }
        p_.f[i] += fw;
        p_.torque[i] += tw;
      }
      walls.size = 0;
    };
    for (std::size_t i = i_lo; i < i_hi; ++i) {
      Vec3 f = mass[i] * settings_.gravity;
      Vec3 tq = Vec3::Zero();
      for (int q = 0; q < nth; ++q) {
        if (i < used_lo_[q] || i >= used_hi_[q]) continue;
        f += acc_f_[q][i];
        tq += acc_t_[q][i];
      }
      p_.f[i] = f;
      p_.torque[i] = tq;
      if (wrow_[i + 1] > wrow_[i]) {  // (no candidates: slots cleared at the build)
        if (!walls.has_room(kMaxWallHits)) flush_walls();
        gather_wall_contacts(i, walls);
      }
    }
    flush_walls();
    // The forces of this thread's particles are complete and no other thread reads their state
    // from here on: integrate them in the same parallel region (their data still in cache).
    if (after == AfterForces::kCloseKick) {
      for (std::size_t i = i_lo; i < i_hi; ++i) {
        p_.v[i] += (0.5 * dt * p_.inv_mass[i]) * p_.f[i];
        p_.omega[i] += (0.5 * dt * p_.inv_inertia[i]) * p_.torque[i];
      }
    } else if (after == AfterForces::kKickDrift) {
      if (periodic)
        for (std::size_t i = i_lo; i < i_hi; ++i) kick_drift_one<true>(i, 2, maxq, out);
      else
        for (std::size_t i = i_lo; i < i_hi; ++i) kick_drift_one<false>(i, 2, maxq, out);
    }
    thread_maxq_[t] = maxq;
    thread_out_[t] = out;
  }
  if (after == AfterForces::kKickDrift) {
    drift_maxq_ = 0;
    drift_out_ = false;
    for (int q = 0; q < nt_; ++q) {
      drift_maxq_ = std::max(drift_maxq_, thread_maxq_[q]);
      drift_out_ = drift_out_ || thread_out_[q];
    }
  }
}

[[gnu::always_inline]] inline void Simulation::add_wall_contact(std::size_t i, std::int64_t key, int g, const Vec3& n, double overlap,
                                  const Vec3& cp, const ContactHistory& hist, const PairCoefficients& c,
                                  std::int64_t* next_key, int& ns, WallBatch& batch) const {
  const double ri = p_.radius[i];
  const double cr = ri - 0.5 * overlap;  // the lever arm c_i
  const Vec3 v_rel = p_.v[i] + n.cross(cr * p_.omega[i]) - wall_velocity(g, cp);
  const int slot = ns < kWallSlots ? ns : -1;
  if (ns < kWallSlots) next_key[ns++] = key;
  batch.add(static_cast<std::uint32_t>(i), slot, n, overlap, ri, p_.mass[i], cr, v_rel, p_.omega[i], hist, c);
}

void Simulation::set_wall_slot_keys(std::array<WallContact, kWallSlots>& slots, const std::int64_t* next_key,
                                    int ns) {
  // Slots are packed from the front (their histories follow when the batch is evaluated); a slot
  // past ns only needs its key cleared (a slot whose key is -1 is never read).
  for (int s = 0; s < kWallSlots; ++s) slots[s].key = s < ns ? next_key[s] : -1;
}

void Simulation::gather_wall_contacts(std::size_t i, WallBatch& batch) {
  struct Hit {
    std::int64_t key;
    int group, surface;
    Vec3 cp, n;
    double overlap;
    bool face;
    int tri;  // triangle index in group, -1 for planes
  };
  const Vec3 xi = p_.x[i];
  const double ri = p_.radius[i];
  // Fast path: only plane candidates (the common case in boxes and chambers): each plane
  // contact is its own contact, its history found by key.
  {
    bool planes_only = true;
    for (std::uint32_t q = wrow_[i]; q < wrow_[i + 1] && planes_only; ++q) {
      const std::int64_t key = wcand_[q];
      planes_only = static_cast<std::size_t>(key & 0xffffffff) < world_[key >> 32].planes.size();
    }
    if (planes_only) {
      std::array<WallContact, kWallSlots>& slots = wslots_[i];
      std::int64_t next_key[kWallSlots];
      int ns = 0, nh = 0;
      for (std::uint32_t q = wrow_[i]; q < wrow_[i + 1]; ++q) {
        const std::int64_t key = wcand_[q];
        const int g = static_cast<int>(key >> 32);
        const WallPlane& P = world_[g].planes[key & 0xffffffff];
        const double dist = (xi - P.point).dot(P.normal);
        if (dist >= ri || nh >= kMaxWallHits) continue;
        ++nh;
        ContactHistory hist;
        for (int s = 0; s < kWallSlots; ++s)
          if (slots[s].key == key) {
            hist = slots[s].h;
            break;
          }
        add_wall_contact(i, key, g, P.normal, ri - dist, xi - dist * P.normal, hist,
                         *coef_[p_.material[i] * materials_.size() + groups_[g].material], next_key, ns, batch);
      }
      set_wall_slot_keys(slots, next_key, ns);
      return;
    }
  }
  constexpr int kMaxHits = kMaxWallHits;
  Hit hits[kMaxHits];
  int nh = 0;
  // 1. Geometric contacts with the candidates: planes and triangle face contacts in candidate
  //    order, then the triangles' edge and vertex contacts (each closest point computed once).
  struct Near {
    std::int64_t key;
    int g, tri;
    Vec3 cp, dvec;
    double dist;
  };
  Near edge[kMaxHits];
  int nedge = 0;
  auto accept_triangle = [&](const Near& c, bool face) {
    const WorldGroup& W = world_[c.g];
    const WallTriangle& Tr = W.triangles[c.tri];
    // A contact whose point lies on a triangle of the same surface already accepted (faces
    // first) is the same contact seen from a neighbouring triangle: skip it.
    for (int h = 0; h < nh; ++h) {
      if (hits[h].group != c.g || hits[h].surface != Tr.surface || hits[h].tri < 0) continue;
      const WallTriangle& O = W.triangles[hits[h].tri];
      if ((closest_point_on_triangle(c.cp, O.a, O.b, O.c) - c.cp).squaredNorm() <= 1e-18 + 1e-12 * ri * ri) return;
    }
    if (nh >= kMaxHits) return;
    hits[nh++] = {c.key, c.g, Tr.surface, c.cp, c.dvec / c.dist, ri - c.dist, face, c.tri};
  };
  for (std::uint32_t q = wrow_[i]; q < wrow_[i + 1]; ++q) {
    const std::int64_t key = wcand_[q];
    const int g = static_cast<int>(key >> 32), e = static_cast<int>(key & 0xffffffff);
    const WorldGroup& W = world_[g];
    const int npl = static_cast<int>(W.planes.size());
    if (e < npl) {
      const WallPlane& P = W.planes[e];
      const double dist = (xi - P.point).dot(P.normal);
      if (dist >= ri || nh >= kMaxHits) continue;
      hits[nh++] = {key, g, -1 - e, xi - dist * P.normal, P.normal, ri - dist, true, -1};
      continue;
    }
    const WallTriangle& Tr = W.triangles[e - npl];
    const Vec3 cp = closest_point_on_triangle(xi, Tr.a, Tr.b, Tr.c);
    const Vec3 dvec = xi - cp;
    const double d2 = dvec.squaredNorm();
    if (d2 >= ri * ri || d2 == 0.0) continue;
    // Face contact: the closest point lies strictly inside the triangle (normal along the face
    // normal, kept per triangle by update_walls).
    const Vec3& fn = W.normals[e - npl];
    const double dist = std::sqrt(d2);
    const Near c{key, g, e - npl, cp, dvec, dist};
    if (std::fabs(std::fabs(dvec.dot(fn)) - dist) <= 1e-9 * ri) accept_triangle(c, true);
    else if (nedge < kMaxHits) edge[nedge++] = c;
  }
  for (int m = 0; m < nedge; ++m) accept_triangle(edge[m], false);
  // 2. Histories: same element; else inherit from a vanished contact of the same surface
  //    (a sphere rolling from one triangle onto its neighbour keeps its history).
  std::array<WallContact, kWallSlots>& slots = wslots_[i];
  const std::array<WallContact, kWallSlots>& old = slots;  // read before store_wall_slots below
  bool used[kWallSlots] = {false, false, false, false, false, false};
  int slot_of_hit[kMaxHits];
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
    const int npl = static_cast<int>(world_[g].planes.size());
    return e < npl ? -1 - e : world_[g].triangles[e - npl].surface;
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
  // 3. The contacts into the batch for the shared contact law (R* = R_i, m* = m_i).
  const PairCoefficients* coef_cache = nullptr;
  int coef_mat = -1;
  int nslot = 0;
  std::int64_t next_key[kWallSlots];
  for (int h = 0; h < nh; ++h) {
    const Hit& H = hits[h];
    const int wm = groups_[H.group].material;
    if (wm != coef_mat) {
      coef_cache = &materials_.pair(p_.material[i], wm);
      coef_mat = wm;
    }
    ContactHistory hist;
    if (slot_of_hit[h] >= 0) hist = old[slot_of_hit[h]].h;
    add_wall_contact(i, H.key, H.group, H.n, H.overlap, H.cp, hist, *coef_cache, next_key, nslot, batch);
  }
  set_wall_slot_keys(slots, next_key, nslot);
}

// ---------------------------------------------------------------- stepping
void Simulation::remove_out_of_domain() {
  std::vector<char> flag(p_.size(), 0);
  std::size_t nout = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!settings_.periodic[a] && (p_.x[i][a] < settings_.domain_lo[a] || p_.x[i][a] > settings_.domain_hi[a])) {
        flag[i] = 1;
        ++nout;
        break;
      }
  if (nout == 0) return;
  lost_ += static_cast<std::int64_t>(nout);
  remove_particles(flag);
}

void Simulation::step(std::int64_t nsteps) {
  if (nsteps <= 0) return;
  if (!dt_checked_ && !p_.empty()) {
    check_time_step();
    dt_checked_ = true;
  }
  if (need_build_) {
    update_walls(time_);
    if (reconstruct_) {
      // Reproduce the list of the saved run: built from the saved build positions,
      // with the walls where they were then.
      update_walls(wall_time_at_build_);
      build_lists(x0_);
      update_walls(time_);
      reconstruct_ = false;
      need_build_ = false;
    } else {
      rebuild();
    }
  }
  if (!forces_valid_) {
    compute_forces();
    forces_valid_ = true;
  }
  // Velocity Verlet, one step per force pass: the first step's opening half kick and drift are
  // a pass of their own; after that every force pass ends, particle by particle, with the
  // closing half kick of its step and the opening half kick and drift of the next (or, in the
  // last step, the closing half kick alone).
  kick_drift();
  for (std::int64_t s = 0; s < nsteps; ++s) {
    time_ += settings_.dt;
    update_walls(time_);
    if (drift_out_) remove_out_of_domain();
    // No contact can be missed while every particle has moved less than its share s_i of the skin
    // (a pair was listed unless its gap exceeded s_i + s_j) and every wall point less than
    // s0 + (1 - R) s_i, s0 = skin/2, R = max |dx_i| / s_i (a wall was listed unless its gap
    // exceeded s_i + s0; s_i >= s0, so (2 - R) s0 bounds that for all i).
    const double R = std::sqrt(drift_maxq_);
    const double s0 = 0.5 * skin_;
    if (need_build_ || R > 1 || R * s0 + max_wall_displacement(time_) > 2 * s0) rebuild();
    compute_forces(s + 1 < nsteps ? AfterForces::kKickDrift : AfterForces::kCloseKick);
    ++step_;
  }
}

// ---------------------------------------------------------------- queries
std::size_t Simulation::fast_particles() const {
  std::size_t c = 0;
  for (std::uint8_t f : fast_) c += f;
  return c;
}

std::size_t Simulation::contact_count() const {
  std::size_t c = 0;
  for (std::size_t k = 0; k < pair_j_.size(); ++k) {
    const Vec3 d = minimum_image(p_.x[pair_i_[k]] - p_.x[pair_j_[k]]);
    const double rs = p_.radius[pair_i_[k]] + p_.radius[pair_j_[k]];
    c += d.squaredNorm() < rs * rs;
  }
  return c;
}

Stats Simulation::stats() const {
  // Fixed chunks summed in a fixed order: the same result for any thread count.
  Stats s;
  s.particles = p_.size();
  const std::size_t n = p_.size();
  constexpr std::size_t kChunks = 64;
  std::array<double, kChunks> ke{}, sum_v{}, mass{}, max_v{};
#pragma omp parallel for schedule(static) num_threads(nt_)
  for (std::size_t c = 0; c < kChunks; ++c) {
    const std::size_t lo = n * c / kChunks, hi = n * (c + 1) / kChunks;
    for (std::size_t i = lo; i < hi; ++i) {
      const double v2 = p_.v[i].squaredNorm();
      const double I = 0.4 * p_.mass[i] * p_.radius[i] * p_.radius[i];
      ke[c] += 0.5 * p_.mass[i] * v2 + 0.5 * I * p_.omega[i].squaredNorm();
      const double sp = std::sqrt(v2);
      sum_v[c] += sp;
      max_v[c] = std::max(max_v[c], sp);
      mass[c] += p_.mass[i];
    }
  }
  double tv = 0;
  for (std::size_t c = 0; c < kChunks; ++c) {
    s.kinetic_energy += ke[c];
    tv += sum_v[c];
    s.mass += mass[c];
    s.max_speed = std::max(s.max_speed, max_v[c]);
  }
  s.mean_speed = n ? tv / n : 0;
  return s;
}

std::size_t Simulation::bytes_per_particle(int threads) {
  // Particle arrays (x, v, omega, f, torque, radius, mass, 1/m, 1/I, id, material), build
  // positions, the skin share (s_i, 1/s_i^2, fast flag), CSR rows (and the previous build's), cell
  // index and order, previous index, build ids, wall rows, wall slots, one wall candidate (list
  // and build scratch: 2 x 8 B; most particles have none, those at a wall one to three), and the
  // per-thread force/torque accumulators.
  return 5 * sizeof(Vec3) + 4 * sizeof(double) + sizeof(std::int64_t) + sizeof(std::int32_t) + sizeof(Vec3) +
         2 * sizeof(double) + sizeof(std::uint8_t) +
         6 * sizeof(std::uint32_t) + sizeof(std::int64_t) + sizeof(std::uint32_t) +
         kWallSlots * sizeof(WallContact) + 2 * sizeof(std::int64_t) +
         static_cast<std::size_t>(std::max(threads, 1)) * 2 * sizeof(Vec3);
}
std::size_t Simulation::bytes_per_pair() {
  // pair_i, pair_j, history, the previous build's j and history (kept for the transfer), and the
  // build's per-thread scratch j.
  return 4 * sizeof(std::uint32_t) + 2 * sizeof(ContactHistory) + sizeof(std::uint8_t);
}

// ---------------------------------------------------------------- restart
EngineState Simulation::save_state() const {
  EngineState s;
  s.time = time_;
  s.step = step_;
  s.next_id = next_id_;
  s.particles = p_;
  s.builds = builds_;
  s.lost = lost_;
  s.wall_time_at_build = wall_time_at_build_;
  for (const auto& g : groups_) s.wall_active.push_back(g.active ? 1 : 0);
  if (need_build_) {
    // x_at_build stays empty: the next step builds afresh (particles were added or removed, or
    // walls switched). The contact histories still travel, by particle ids: from the last list,
    // or, if no list was built since a load, those the loaded state brought.
    if (pair_j_.empty() && wslots_.empty()) {
      s.contacts = pending_contacts_;
      return s;
    }
  } else {
    s.x_at_build = x0_;
    s.skin_at_build = sk_;
  }
  for (std::size_t k = 0; k < pair_j_.size(); ++k) {
    const ContactHistory& h = pair_h_[k];
    if (h.shear.isZero(0) && h.roll.isZero(0)) continue;
    s.contacts.push_back({build_ids_[pair_i_[k]], build_ids_[pair_j_[k]], h});
  }
  for (std::size_t i = 0; i < wslots_.size(); ++i)
    for (const auto& c : wslots_[i])
      if (c.key >= 0) s.contacts.push_back({build_ids_[i], -(c.key + 1), c.h});
  return s;
}

void Simulation::load_state(const EngineState& s) {
  require(s.wall_active.size() == groups_.size(), "restart state wall groups", s.wall_active.size(),
          "do not match the experiment's " + std::to_string(groups_.size()) + " wall groups");
  time_ = s.time;
  step_ = s.step;
  next_id_ = s.next_id;
  p_ = s.particles;
  builds_ = s.builds;
  lost_ = s.lost;
  wall_time_at_build_ = s.wall_time_at_build;
  for (std::size_t g = 0; g < groups_.size(); ++g) groups_[g].active = s.wall_active[g] != 0;
  prev_index_.assign(p_.size(), kNone);
  row_.clear();
  pair_j_.clear();
  pair_h_.clear();
  pair_live_.clear();
  wslots_.clear();
  pending_contacts_ = s.contacts;
  need_build_ = true;
  dt_checked_ = false;
  forces_valid_ = s.step > 0;  // the saved forces are those of the saved positions
  if (!s.x_at_build.empty()) {
    require(s.x_at_build.size() == p_.size(), "restart state x_at_build", s.x_at_build.size(),
            "does not match the particle count");
    x0_ = s.x_at_build;
    reconstruct_ = true;
    // The skin and cell grid must be those of the saved run.
    rmax_ = 0;
    for (double r : p_.radius) rmax_ = std::max(rmax_, r);
    const double rmax = rmax_;
    skin_ = settings_.skin > 0 ? settings_.skin : (rmax > 0 ? 0.5 * rmax : 1e-3);
    const double cutoff = 2 * rmax + skin_;
    for (int a = 0; a < 3; ++a) {
      ncell_[a] = std::min(std::max(1, static_cast<int>(std::floor(box_len_[a] / std::max(cutoff, 1e-12)))), 1 << 10);
      cell_size_[a] = box_len_[a] / ncell_[a];
    }
    // The skins of that build (a state without them: skin/2 for every particle, the one skin of
    // the engines before the per-particle skin).
    const std::size_t n = p_.size();
    if (!s.skin_at_build.empty())
      require(s.skin_at_build.size() == n, "restart state skin_at_build", s.skin_at_build.size(),
              "does not match the particle count");
    sk_ = s.skin_at_build.empty() ? std::vector<double>(n, 0.5 * skin_) : s.skin_at_build;
    inv_sk2_.resize(n);
    fast_.resize(n);
    sk_max_ = 0.5 * skin_;
    for (std::size_t i = 0; i < n; ++i) {
      require(sk_[i] >= 0.5 * skin_ && std::isfinite(sk_[i]), "restart state skin_at_build", sk_[i],
              "must be at least half the skin");
      inv_sk2_[i] = 1.0 / (sk_[i] * sk_[i]);
      fast_[i] = sk_[i] > 0.5 * skin_;
      sk_max_ = std::max(sk_max_, sk_[i]);
    }
  }
  update_walls(time_);
}

}  // namespace cs::dem
