// cargoslip DEM engine: set-up, the step (the force pass with the integration fused in) and the
// queries. See simulation.h; the neighbour list, the wall contacts and save/load live in files
// of their own.
#include "dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "dem/pair_batch.h"

namespace cs::dem {

// ---------------------------------------------------------------- set-up
Simulation::Simulation(const Settings& s, const MaterialTable& materials) : settings_(s), materials_(materials) {
  require(std::isfinite(s.dt) && s.dt > 0, "dt", s.dt, "must be positive");
  for (int a = 0; a < 3; ++a)
    require(s.domain_hi[a] > s.domain_lo[a], "domain.hi[" + std::to_string(a) + "]", s.domain_hi[a],
            "must exceed domain.lo");
  require(materials.size() > 0, "materials", 0, "at least one material is needed");
  box_ = DomainBox(s.domain_lo, s.domain_hi, s.periodic);
  const int nmat = materials_.size();
  pair_coefficients_.resize(static_cast<std::size_t>(nmat) * nmat);
  for (int a = 0; a < nmat; ++a)
    for (int b = 0; b < nmat; ++b) pair_coefficients_[a * nmat + b] = &materials_.pair(a, b);
  threads_ = s.threads > 0 ? s.threads : omp_get_max_threads();
}

std::int64_t Simulation::add_particle(const Vec3& x, const Vec3& v, const Vec3& w, double r, int mat) {
  require(std::isfinite(r) && r > 0, "particle radius", r, "must be positive");
  require(mat >= 0 && mat < materials_.size(), "particle material", mat, "unknown material index");
  require(x.allFinite(), "particle position", x.transpose(), "must be finite");
  for (int a = 0; a < 3; ++a)
    require(x[a] >= settings_.domain_lo[a] && x[a] <= settings_.domain_hi[a], "particle position",
            x.transpose(), "outside the domain");
  const std::int64_t pid = next_id_++;
  const std::size_t i = particles_.add(pid, x, v, w, r, materials_.material(mat).density, mat);
  particles_.f[i] = particles_.mass[i] * settings_.gravity;
  list_.particle_added();
  need_build_ = true;
  return pid;
}

void Simulation::remove_particles(const std::vector<char>& flag) {
  require(flag.size() == particles_.size(), "remove_particles flag size", flag.size(),
          "must equal the particle count");
  list_.particles_removed(flag);
  particles_.remove_flagged(flag);
  // Pair histories and wall slots are carried through the list's prev_index at the next build.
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
  }
  moved_walls_.add(c, box_);
  walls_.push_back(std::move(c));
  reconstruct_ = false;
  moved_walls_.update(walls_, time_);
  need_build_ = true;
  return static_cast<int>(walls_.size()) - 1;
}

int Simulation::find_wall_group(const std::string& name) const {
  for (int k = 0; k < wall_group_count(); ++k)
    if (walls_[k].name == name) return k;
  return -1;
}

void Simulation::set_wall_active(int k, bool active) {
  walls_.at(k).active = active;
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
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = materials_.material(p.material[i]);
    rep.rayleigh = std::min(rep.rayleigh, rayleigh_time(p.radius[i], m.density, m.youngs_modulus, m.poisson_ratio));
    rep.hertz = std::min(rep.hertz, hertz_contact_time(p.radius[i], m.density, m.youngs_modulus, m.poisson_ratio,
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

// ---------------------------------------------------------------- neighbour list
void Simulation::rebuild(bool sort_allowed) {
  const double t_start = omp_get_wtime();
  list_.configure(particles_, settings_, box_, false);
  list_.check_periodic_length(box_);
  // Sort particles by cell from time to time (memory order follows space).
  if (sort_allowed && settings_.sort_every > 0 && (builds_ % settings_.sort_every == 0) && !particles_.empty())
    list_.sort_by_cell(particles_);
  list_.skins.assign(particles_.v, list_.skin, list_.largest_radius, settings_, list_.grid, box_);
  build_lists(particles_.x);
  list_.x_at_build = particles_.x;
  wall_time_at_build_ = time_;
  ++builds_;
  need_build_ = false;
  build_seconds_ += omp_get_wtime() - t_start;
}

void Simulation::build_lists(const std::vector<Vec3>& xs) {
  list_.build(xs, list_inputs(), wall_contacts_, threads_);
  accumulators_.prepare(threads_, particles_.size());
}

void Simulation::ForceAccumulators::prepare(int threads, std::size_t n) {
  max_drift2.assign(threads, 0.0);
  left_domain.assign(threads, 0);
  sums.resize(threads);
  for (int q = 0; q < threads; ++q) sums[q].resize(n);
  used_lo.assign(threads, 0);
  used_hi.assign(threads, 0);
}

// ---------------------------------------------------------------- integration
template <bool Periodic>
[[gnu::always_inline]] inline void Simulation::kick_drift_one(std::size_t i, int kicks, double& maxq, bool& out) {
  // Velocity Verlet (LIGGGHTS' nve/sphere): v += dt/2 F/m, omega += dt/2 T/I (once to close the
  // last step, once more to open this one: the same two additions as two passes, so the same
  // bits), then x += dt v.
  const double dt = settings_.dt;
  Particles& p = particles_;
  Vec3* const px = p.x.data();
  Vec3* const pv = p.v.data();
  Vec3* const pw = p.omega.data();
  const Vec3 f = p.f[i], t = p.torque[i];
  const double hm = 0.5 * dt * p.inv_mass[i], hI = 0.5 * dt * p.inv_inertia[i];
  Vec3 v = pv[i], w = pw[i];
  for (int k = 0; k < kicks; ++k) {
    v += hm * f;
    w += hI * t;
  }
  pv[i] = v;
  pw[i] = w;
  Vec3 x = px[i] + dt * v;
  const Vec3* const x0 = list_.x_at_build.data();
  const double* const inv_s2 = list_.skins.inv_share2.data();
  if constexpr (!Periodic) {
    maxq = std::max(maxq, (x - x0[i]).squaredNorm() * inv_s2[i]);
    out |= (x.array() < settings_.domain_lo.array()).any() || (x.array() > settings_.domain_hi.array()).any();
  } else {
    box_.wrap(x);
    maxq = std::max(maxq, box_.minimum_image(x - x0[i]).squaredNorm() * inv_s2[i]);
    for (int a = 0; a < 3; ++a)
      out |= !settings_.periodic[a] && (x[a] < settings_.domain_lo[a] || x[a] > settings_.domain_hi[a]);
  }
  px[i] = x;
}

void Simulation::kick_drift() {
  const std::size_t n = particles_.size();
  const bool periodic = box_.any_periodic();
  double maxq = 0;
  bool out = false;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : maxq) reduction(|| : out)
  for (std::size_t i = 0; i < n; ++i) {
    if (periodic) kick_drift_one<true>(i, 1, maxq, out);
    else kick_drift_one<false>(i, 1, maxq, out);
  }
  drift_.max_drift2 = maxq;
  drift_.left_domain = out;
}

[[gnu::always_inline]] inline void Simulation::integrate_share(AfterForces after, std::size_t i_lo, std::size_t i_hi,
                                                               double& maxq, bool& out) {
  Particles& p = particles_;
  const double dt = settings_.dt;
  if (after == AfterForces::kCloseKick) {
    for (std::size_t i = i_lo; i < i_hi; ++i) {
      p.v[i] += (0.5 * dt * p.inv_mass[i]) * p.f[i];
      p.omega[i] += (0.5 * dt * p.inv_inertia[i]) * p.torque[i];
    }
  } else if (after == AfterForces::kKickDrift) {
    if (box_.any_periodic())
      for (std::size_t i = i_lo; i < i_hi; ++i) kick_drift_one<true>(i, 2, maxq, out);
    else
      for (std::size_t i = i_lo; i < i_hi; ++i) kick_drift_one<false>(i, 2, maxq, out);
  }
}

// ---------------------------------------------------------------- forces
[[gnu::always_inline]] inline void Simulation::flush_pairs(PairBatch& batch, double dt, bool no_attr, ForceTorque* A,
                                                           BigVector<ContactHistory>& history) {
  // The batch's forces are added in pair order, as one pair at a time would add them.
  batch.evaluate(dt, no_attr);
  for (int b = 0; b < batch.size; ++b) {
    const std::uint32_t i = batch.i[b], j = batch.j[b];
    const Vec3 f(batch.fx[b], batch.fy[b], batch.fz[b]);
    const Vec3 nxF(batch.nfx[b], batch.nfy[b], batch.nfz[b]);
    const Vec3 mr(batch.mx[b], batch.my[b], batch.mz[b]);
    A[i].f += f;
    A[j].f -= f;
    A[i].m += -batch.cri[b] * nxF + mr;
    A[j].m += -batch.crj[b] * nxF - mr;
    batch.get_history(b, history[batch.k[b]]);
  }
  batch.size = 0;
}

[[gnu::always_inline]] inline void Simulation::pair_forces(std::size_t k_lo, std::size_t k_hi, ForceTorque* A) {
  const double dt = settings_.dt;
  const bool no_attr = settings_.forbid_attraction;
  const int nmat = materials_.size();
  const PairCoefficients* const* coef = pair_coefficients_.data();
  const bool periodic = box_.any_periodic();
  const Vec3* x = particles_.x.data();
  const Vec3* v = particles_.v.data();
  const Vec3* w = particles_.omega.data();
  const double* rad = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const std::int32_t* mat = particles_.material.data();
  const std::uint32_t* pair_i = list_.pairs.first.data();
  const std::uint32_t* pair_j = list_.pairs.second.data();
  BigVector<ContactHistory>& history = list_.pairs.history;
  const ContactHistory* hist = history.data();
  std::uint8_t* live = list_.pairs.live.data();
  // Touching pairs go through the contact law a batch at a time (pair_batch.h).
  PairBatch batch;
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
      const std::uint32_t i = pair_i[k], j = pair_j[k];
      Vec3 d = x[i] - x[j];
      if (periodic) d = box_.minimum_image(d);
      const double rs = rad[i] + rad[j];
      const bool touch = d.squaredNorm() < rs * rs;
      touching[nt] = static_cast<std::uint32_t>(k);
      nt += touch;
      // The next chunk's histories are fetched while this one runs: the touching pairs' are a
      // sparse stream the hardware's prefetcher misses (their load was 18 % of the force pass on
      // a 200,000-sphere pile). A prefetch changes no arithmetic.
      __builtin_prefetch(hist + std::min(k + kChunk, k_hi - 1), 1, 3);

      // Separated: the history is dropped (written only if there is one to drop).
      const unsigned drop = static_cast<unsigned>(!touch) & static_cast<unsigned>(live[k]);
      if (drop) {
        history[k].reset();
        live[k] = 0;
      }
    }
    for (std::size_t q = 0; q < nt; ++q) {
      const std::uint32_t k = touching[q];
      const std::uint32_t i = pair_i[k], j = pair_j[k];
      Vec3 d = x[i] - x[j];
      if (periodic) d = box_.minimum_image(d);
      const double r2 = d.squaredNorm();
      live[k] = 1;
      batch.add(k, i, j, d, r2, rad[i], rad[j], mass[i], mass[j], v[i] - v[j], w[i], w[j], history[k],
                *coef[mat[i] * nmat + mat[j]]);
      if (batch.full()) flush_pairs(batch, dt, no_attr, A, history);
    }
  }
  flush_pairs(batch, dt, no_attr, A, history);
}

[[gnu::always_inline]] inline void Simulation::flush_walls(WallBatch& walls) {
  // Each particle's wall forces are summed in contact order and added to its pair forces, as one
  // contact at a time would add them.
  walls.evaluate(settings_.dt, settings_.forbid_attraction);
  for (int b = 0; b < walls.size;) {
    const std::uint32_t i = walls.p[b];
    Vec3 fw = Vec3::Zero(), tw = Vec3::Zero();
    for (; b < walls.size && walls.p[b] == i; ++b) {
      fw += Vec3(walls.fx[b], walls.fy[b], walls.fz[b]);
      tw += -walls.cr[b] * Vec3(walls.nfx[b], walls.nfy[b], walls.nfz[b]) +
            Vec3(walls.mx[b], walls.my[b], walls.mz[b]);
      if (walls.slot[b] >= 0) {
        walls.get_history(b, wall_contacts_.slots_of(i)[walls.slot[b]].h);
      }
    }
    particles_.f[i] += fw;
    particles_.torque[i] += tw;
  }
  walls.size = 0;
}

[[gnu::always_inline]] inline void Simulation::particle_forces(std::size_t i_lo, std::size_t i_hi, int nth) {
  const double* mass = particles_.mass.data();
  const WallContactInputs in = wall_inputs();
  // Wall contacts go through the contact law a batch at a time too (pair_batch.h); a particle's
  // contacts are never split between two batches.
  WallBatch walls;
  for (std::size_t i = i_lo; i < i_hi; ++i) {
    Vec3 f = mass[i] * settings_.gravity;
    Vec3 tq = Vec3::Zero();
    for (int q = 0; q < nth; ++q) {
      if (i < accumulators_.used_lo[q] || i >= accumulators_.used_hi[q]) continue;
      f += accumulators_.sums[q][i].f;
      tq += accumulators_.sums[q][i].m;
    }
    particles_.f[i] = f;
    particles_.torque[i] = tq;
    if (wall_contacts_.has_candidates(i)) {  // (no candidates: slots cleared at the build)
      if (!walls.has_room(kMaxWallHits)) flush_walls(walls);
      wall_contacts_.gather(i, in, walls);
    }
  }
  flush_walls(walls);
}

void Simulation::compute_forces(AfterForces after) {
  const std::size_t n = particles_.size();
  const std::size_t np = list_.pairs.size();
  const ThreadShares& shares = list_.shares;
  ForceAccumulators& acc = accumulators_;
  std::fill(acc.max_drift2.begin(), acc.max_drift2.end(), 0.0);  // (a thread OpenMP does not start
  std::fill(acc.left_domain.begin(), acc.left_domain.end(), 0);  //  leaves its entry at zero)
#pragma omp parallel num_threads(threads_)
  {
    // Each thread accumulates its static share of the pairs into its own arrays (no locks, no
    // atomics); the sum over threads is taken in thread order, so a given thread count always
    // gives the same bits.
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
    const bool balanced = nth == threads_ && shares.pair_split.size() == static_cast<std::size_t>(threads_) + 1 &&
                          shares.pair_split.back() == np && shares.particle_split.back() == n;
    ForceTorque* A = acc.sums[t].data();
    // Only the particles this thread's pairs touch are zeroed and summed: with particles sorted
    // by cell a thread's pairs reach little beyond its own rows.
    const std::size_t a_lo = balanced ? shares.touched_lo[t] : 0, a_hi = balanced ? shares.touched_hi[t] : n;
    acc.used_lo[t] = a_lo;
    acc.used_hi[t] = a_hi;
    std::fill(A + a_lo, A + a_hi, ForceTorque{Vec3::Zero(), Vec3::Zero()});
    const std::size_t k_lo = balanced ? shares.pair_split[t] : np * t / nth;
    const std::size_t k_hi = balanced ? shares.pair_split[t + 1] : np * (t + 1) / nth;
    pair_forces(k_lo, k_hi, A);
#pragma omp barrier
    const std::size_t i_lo = balanced ? shares.particle_split[t] : n * t / nth;
    const std::size_t i_hi = balanced ? shares.particle_split[t + 1] : n * (t + 1) / nth;
    particle_forces(i_lo, i_hi, nth);
    // The forces of this thread's particles are complete and no other thread reads their state
    // from here on: integrate them in the same parallel region (their data still in cache).
    double maxq = 0;
    bool out = false;
    integrate_share(after, i_lo, i_hi, maxq, out);
    acc.max_drift2[t] = maxq;
    acc.left_domain[t] = out;
  }
  if (after == AfterForces::kKickDrift) {
    drift_.max_drift2 = 0;
    drift_.left_domain = false;
    for (int q = 0; q < threads_; ++q) {
      drift_.max_drift2 = std::max(drift_.max_drift2, acc.max_drift2[q]);
      drift_.left_domain = drift_.left_domain || acc.left_domain[q];
    }
  }
}

// ---------------------------------------------------------------- stepping
void Simulation::remove_out_of_domain() {
  std::vector<char> flag(particles_.size(), 0);
  std::size_t nout = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (box_.outside(particles_.x[i])) {
      flag[i] = 1;
      ++nout;
    }
  if (nout == 0) return;
  lost_ += static_cast<std::int64_t>(nout);
  remove_particles(flag);
}

void Simulation::step(std::int64_t nsteps) {
  if (nsteps <= 0) return;
  if (!dt_checked_ && !particles_.empty()) {
    check_time_step();
    dt_checked_ = true;
  }
  if (need_build_) {
    moved_walls_.update(walls_, time_);
    if (reconstruct_) {
      // Reproduce the list of the saved run: built from the saved build positions,
      // with the walls where they were then.
      moved_walls_.update(walls_, wall_time_at_build_);
      build_lists(list_.x_at_build);
      moved_walls_.update(walls_, time_);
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
    moved_walls_.update(walls_, time_);
    if (drift_.left_domain) remove_out_of_domain();
    // No contact can be missed while every particle has moved less than its share s_i of the skin
    // (a pair was listed unless its gap exceeded s_i + s_j) and every wall point less than
    // s0 + (1 - R) s_i, s0 = skin/2, R = max |dx_i| / s_i (a wall was listed unless its gap
    // exceeded s_i + s0; s_i >= s0, so (2 - R) s0 bounds that for all i).
    const double R = std::sqrt(drift_.max_drift2);
    const double s0 = 0.5 * list_.skin;
    if (need_build_ || R > 1 || R * s0 + moved_walls_.max_displacement(walls_, time_, wall_time_at_build_) > 2 * s0)
      rebuild();
    compute_forces(s + 1 < nsteps ? AfterForces::kKickDrift : AfterForces::kCloseKick);
    ++step_;
  }
}

// ---------------------------------------------------------------- queries
std::size_t Simulation::contact_count() const {
  const PairList& pl = list_.pairs;
  const Particles& p = particles_;
  std::size_t c = 0;
  for (std::size_t k = 0; k < pl.size(); ++k) {
    const Vec3 d = box_.minimum_image(p.x[pl.first[k]] - p.x[pl.second[k]]);
    const double rs = p.radius[pl.first[k]] + p.radius[pl.second[k]];
    c += d.squaredNorm() < rs * rs;
  }
  return c;
}

Stats Simulation::stats() const {
  // Fixed chunks summed in a fixed order: the same result for any thread count.
  const Particles& p = particles_;
  Stats s;
  s.particles = p.size();
  const std::size_t n = p.size();
  constexpr std::size_t kChunks = 64;
  std::array<double, kChunks> ke{}, sum_v{}, mass{}, max_v{};
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t c = 0; c < kChunks; ++c) {
    const std::size_t lo = n * c / kChunks, hi = n * (c + 1) / kChunks;
    for (std::size_t i = lo; i < hi; ++i) {
      const double v2 = p.v[i].squaredNorm();
      const double I = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
      ke[c] += 0.5 * p.mass[i] * v2 + 0.5 * I * p.omega[i].squaredNorm();
      const double sp = std::sqrt(v2);
      sum_v[c] += sp;
      max_v[c] = std::max(max_v[c], sp);
      mass[c] += p.mass[i];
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
  // index and order, previous index, build ids, wall rows, the index of its wall slots (the slots
  // themselves, 336 B, only for the particles with wall candidates: not counted), one wall
  // candidate (list and build scratch: 2 x 8 B; most particles have none, those at a wall one to
  // three), and the per-thread force/torque accumulators.
  return 5 * sizeof(Vec3) + 4 * sizeof(double) + sizeof(std::int64_t) + sizeof(std::int32_t) + sizeof(Vec3) +
         2 * sizeof(double) + sizeof(std::uint8_t) +
         6 * sizeof(std::uint32_t) + sizeof(std::int64_t) + sizeof(std::uint32_t) +
         sizeof(std::int32_t) + 2 * sizeof(std::int64_t) +
         static_cast<std::size_t>(std::max(threads, 1)) * 2 * sizeof(Vec3);
}
std::size_t Simulation::bytes_per_pair() {
  // pair_i, pair_j, history, live, the build's per-thread scratch j, and the previous build's j
  // and history (held between builds unless larger than Settings::keep_old_list_bytes; during a
  // build always).
  return 4 * sizeof(std::uint32_t) + 2 * sizeof(ContactHistory) + sizeof(std::uint8_t);
}

}  // namespace cs::dem
