// cargoslip experiment: random non-overlapping insertion in a box (see insertion.h).
#include "experiment/insertion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/error.h"

namespace cs::experiment {
using dem::Vec3;

std::vector<Vec3> place_spheres(const Box& region, double radius, std::size_t n, const std::vector<Vec3>& ex,
                                const std::vector<double>& er, std::int64_t max_attempts, std::mt19937_64& rng,
                                const std::function<bool(const Vec3&)>& accept) {
  const Vec3 lo = region.lo + Vec3::Constant(radius), hi = region.hi - Vec3::Constant(radius);
  // Only the existing spheres that can touch the region matter.
  std::vector<Vec3> near_x;
  std::vector<double> near_r;
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const Vec3 d = (ex[i] - ex[i].cwiseMax(region.lo).cwiseMin(region.hi));
    if (d.norm() < er[i]) {
      near_x.push_back(ex[i]);
      near_r.push_back(er[i]);
    }
  }
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z());
  std::vector<Vec3> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    bool placed = false;
    for (std::int64_t a = 0; a < max_attempts && !placed; ++a) {
      const double x = ux(rng), y = uy(rng), z = uz(rng);  // fixed draw order: deterministic
      const Vec3 c(x, y, z);
      bool ok = !accept || accept(c);
      for (std::size_t i = 0; i < near_x.size() && ok; ++i) ok = (c - near_x[i]).squaredNorm() >= std::pow(radius + near_r[i], 2);
      for (std::size_t i = 0; i < out.size() && ok; ++i) ok = (c - out[i]).squaredNorm() >= 4 * radius * radius;
      if (ok) {
        out.push_back(c);
        placed = true;
      }
    }
    if (!placed) {
      std::ostringstream os;
      os << "feed.region_lo/region_hi = [" << region.lo.transpose() << "] .. [" << region.hi.transpose()
         << "]: cannot place particle " << k + 1 << " of a batch of " << n << " without overlap in " << max_attempts
         << " tries (" << near_x.size() << " particles already in the region); the region is too small for the rate";
      throw InputError(os.str());
    }
  }
  return out;
}

BoxInserter::BoxInserter(const FeedSpec& feed, const ParticleSpec& particle, std::size_t total, int material,
                         std::uint64_t seed)
    : feed_(feed), particle_(particle), total_(total), material_(material), rng_(seed) {}

std::size_t BoxInserter::target_after_batch(std::int64_t k) const {
  const double due = feed_.mass_rate * feed_.batch_period * static_cast<double>(k + 1) / particle_.mass();
  const auto n = static_cast<std::size_t>(std::floor(due + 1e-9));
  return std::min(n, total_);
}

std::int64_t BoxInserter::batches_needed() const {
  std::int64_t k = static_cast<std::int64_t>(
      std::floor(static_cast<double>(total_) * particle_.mass() / (feed_.mass_rate * feed_.batch_period)));
  while (k > 0 && target_after_batch(k - 1) >= total_) --k;
  while (target_after_batch(k) < total_) ++k;
  return k + 1;
}

std::size_t BoxInserter::insert_batch(dem::Simulation& sim, std::int64_t k) {
  const std::size_t target = target_after_batch(k);
  if (target <= inserted_) return 0;
  const std::size_t n = target - inserted_;
  if (region_update) feed_.region = region_update(sim);
  const auto& p = sim.particles();
  auto pos = place_spheres(feed_.region, particle_.radius(), n, p.x, p.radius, feed_.max_attempts, rng_, accept);
  for (const Vec3& x : pos) sim.add_particle(x, feed_.velocity, feed_.angular_velocity, particle_.radius(), material_);
  inserted_ += n;
  return n;
}

nlohmann::json BoxInserter::state() const {
  std::ostringstream os;
  os << rng_;
  return {{"inserted", inserted_}, {"rng", os.str()}};
}

void BoxInserter::restore(const nlohmann::json& state) {
  inserted_ = state.at("inserted").get<std::size_t>();
  std::istringstream is(state.at("rng").get<std::string>());
  is >> rng_;
  if (!is) throw std::runtime_error("checkpoint: the feed's generator state cannot be read");
}

}  // namespace cs::experiment
