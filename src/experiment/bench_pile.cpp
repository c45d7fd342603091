// cargoslip experiment: the pile benchmark of `cargoslip bench --scenario pile` (see bench_pile.h).
#include "experiment/bench_pile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "common/angle_units.h"
#include "common/error.h"
#include "dem/simulation.h"
#include "experiment/bench_common.h"
#include "experiment/insertion.h"
#include "io/state_file.h"

namespace cs::experiment {
using dem::Vec3;
namespace fs = std::filesystem;

namespace {

// The hold's loading (shared/spec/cargo-hold.md): the stream's radius, rate and entry speed, the
// spout's clearance above the pile and its region's height; the pile's starting cone at the
// paper's repose angle; how long the stream runs before the timing starts (its front falls the
// 2 m clearance and more in 0.5 s), so the timed steps see grains hitting the pile.
constexpr double kStreamRadius = 0.6;          // [m]
constexpr double kMassRate = 16000.0 / 3.6;    // [kg/s] = 16,000 t/h
constexpr double kEntrySpeed = 3.0;            // [m/s] downwards
constexpr double kClearance = 2.0, kRegionHeight = 1.0;  // [m]
constexpr double kBatchPeriod = 0.05;          // [s]
constexpr double kConeDeg = 35.0;              // the paper's 33-35 deg after loading
constexpr double kStreamLead = 0.6;            // [s] of stream before the timing starts

struct Pile {
  dem::MaterialTable mats;
  dem::Settings settings;
  dem::WallGroup box;
  double r = 0, cone_radius = 0, cone_height = 0, half = 0;
};

// The hold's ore and walls (experiments/hold-d150.toml's materials): Y 1e7, nu 0.3, e 0.3,
// mu_s 0.7, mu_r 0.6; walls mu 0.3 with the particle's rolling friction. The time step and skin
// scale with the grain as the ladder's do (1e-4 s and d/4 at 50 mm).
Pile make_pile(const BenchPileOptions& o) {
  Pile p;
  p.mats = ore_and_walls();
  p.r = 0.5 * o.diameter;
  // The loose lattice (1.05 d) the pile starts from fills a cone of N a^3.
  const double a = 2.1 * p.r, tan_c = std::tan(deg2rad(kConeDeg));
  p.cone_radius = std::cbrt(3.0 * static_cast<double>(o.particles) * a * a * a / (kPi * tan_c));
  p.cone_height = p.cone_radius * tan_c;
  p.half = p.cone_radius + 8 * p.r;
  p.settings.threads = o.threads;
  p.settings.dt = 1e-4 * o.diameter / 0.05;
  p.settings.skin = 0.5 * p.r;
  p.settings.domain_lo = Vec3(-p.half - 0.1, -p.half - 0.1, -0.1);
  p.settings.domain_hi = Vec3(p.half + 0.1, p.half + 0.1, p.cone_height + kClearance + kRegionHeight + 1.0);
  p.box.name = "box";
  p.box.material = 1;
  p.box.planes = {{Vec3::Zero(), Vec3::UnitZ()},
                  {Vec3(-p.half, 0, 0), Vec3::UnitX()},
                  {Vec3(p.half, 0, 0), -Vec3::UnitX()},
                  {Vec3(0, -p.half, 0), Vec3::UnitY()},
                  {Vec3(0, p.half, 0), -Vec3::UnitY()}};
  return p;
}

// The lattice points inside the cone, layer by layer from the floor, each layer from the axis
// outwards; the first N of them (the cone widened until it holds N).
std::vector<Vec3> cone_lattice(long n, const Pile& p) {
  const double a = 2.1 * p.r, tan_c = std::tan(deg2rad(kConeDeg));
  for (double grow = 1.0;; grow *= 1.03) {
    const double R = p.cone_radius * grow, H = R * tan_c;
    std::vector<Vec3> pts;
    const int m = static_cast<int>(std::ceil(R / a));
    for (int k = 0; p.r + k * a <= H && static_cast<long>(pts.size()) < n; ++k) {
      const double z = p.r + k * a, rmax = (H - z) / tan_c - p.r;
      std::vector<Vec3> layer;
      for (int j = -m; j <= m; ++j)
        for (int i = -m; i <= m; ++i) {
          const Vec3 x(i * a, j * a, z);
          if (x.head<2>().norm() <= rmax && std::fabs(x.x()) < p.half - a && std::fabs(x.y()) < p.half - a)
            layer.push_back(x);
        }
      std::stable_sort(layer.begin(), layer.end(),
                       [](const Vec3& u, const Vec3& v) { return u.head<2>().squaredNorm() < v.head<2>().squaredNorm(); });
      for (const Vec3& x : layer)
        if (static_cast<long>(pts.size()) < n) pts.push_back(x);
    }
    if (static_cast<long>(pts.size()) == n) return pts;
  }
}

FeedSpec stream_feed(double apex) {
  FeedSpec f;
  f.region.lo = Vec3(-kStreamRadius, -kStreamRadius, apex + kClearance);
  f.region.hi = Vec3(kStreamRadius, kStreamRadius, apex + kClearance + kRegionHeight);
  f.mass_rate = kMassRate;
  f.charge_mass = std::numeric_limits<double>::max();
  f.velocity = Vec3(0, 0, -kEntrySpeed);
  f.batch_period = kBatchPeriod;
  return f;
}

// The highest particle centre within the stream's radius of the axis (the apex under the stream).
double apex_height(const dem::Particles& p) {
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i].head<2>().norm() <= kStreamRadius) top = std::max(top, p.x[i].z());
  return top;
}

struct Stream {
  BoxInserter feed;
  std::int64_t next_batch = 0;
  Stream(double apex, const BenchPileOptions& o)
      : feed(stream_feed(apex), ParticleSpec{o.diameter, 4800.0}, std::numeric_limits<std::size_t>::max() / 2, 0,
             o.seed) {
    const double rr = kStreamRadius - 0.5 * o.diameter;
    feed.accept = [rr](const Vec3& c) { return c.x() * c.x() + c.y() * c.y() <= rr * rr; };
  }
  /// Steps `steps` with the stream inserting a batch at the start of each batch period (counted
  /// from the call; the cached state ends on a period's boundary); returns the particle-steps.
  double run(dem::Simulation& sim, long steps) {
    const long batch_steps = std::lround(kBatchPeriod / sim.settings().dt);
    double ps = 0;
    for (long done = 0; done < steps;) {
      if (done % batch_steps == 0) feed.insert_batch(sim, next_batch++);
      const long n = std::min(steps - done, batch_steps - done % batch_steps);
      ps += static_cast<double>(sim.particles().size()) * n;
      sim.step(n);
      done += n;
    }
    return ps;
  }
};

std::string cache_name(const BenchPileOptions& o) {
  char b[160];
  std::snprintf(b, sizeof b, "pile-N%ld-d%.4g-seed%u-settle%.4g-lead%.4g.state.h5", o.particles, o.diameter, o.seed,
                o.settle_time, kStreamLead);
  return b;
}

// The settled pile with the stream running for kStreamLead: the state (the stream's feed in the
// attachment), built here or read from the cache.
dem::EngineState loading_pile(const BenchPileOptions& o, const Pile& p, BenchPileResult& out, std::string& feed_state) {
  const fs::path file = o.cache_dir.empty() ? fs::path() : fs::path(o.cache_dir) / cache_name(o);
  if (!file.empty() && fs::exists(file)) {
    out.from_cache = true;
    out.cache_file = file.string();
    return io::load_state(file, &feed_state);
  }
  dem::Simulation sim(p.settings, p.mats);
  sim.add_wall_group(p.box);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> jit(-0.02 * p.r, 0.02 * p.r);
  for (const Vec3& x : cone_lattice(o.particles, p))
    sim.add_particle(x + Vec3(jit(rng), jit(rng), jit(rng)), Vec3::Zero(), Vec3::Zero(), p.r, 0);
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(std::lround(o.settle_time / p.settings.dt));
  out.kinetic_energy_start = sim.stats().kinetic_energy;
  const double apex = apex_height(sim.particles());  // of the pile, before the stream's grains are over it
  Stream stream(apex, o);
  stream.run(sim, std::lround(kStreamLead / p.settings.dt));
  out.settle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dem::EngineState st = sim.save_state();
  nlohmann::json fs_json = {{"feed", stream.feed.state()},
                            {"next_batch", stream.next_batch},
                            {"apex", apex},
                            {"pile_kinetic_energy_J", out.kinetic_energy_start}};
  feed_state = fs_json.dump();
  if (!file.empty()) {
    fs::create_directories(file.parent_path());
    io::save_state(file, st, feed_state);
    out.cache_file = file.string();
  }
  return st;
}

}  // namespace

BenchPileResult run_bench_pile(const BenchPileOptions& o) {
  require(o.particles > 0, "--particles", o.particles, "must be positive");
  require(o.steps > 0, "--steps", o.steps, "must be positive");
  require(o.threads >= 0, "--threads", o.threads, "must be >= 0");
  require(std::isfinite(o.diameter) && o.diameter > 0, "--diameter", o.diameter, "must be positive");
  require(std::isfinite(o.settle_time) && o.settle_time >= 0, "--settle-time", o.settle_time, "must be >= 0");
  const Pile p = make_pile(o);
  BenchPileResult out;
  out.options = o;
  out.dt = p.settings.dt;
  out.pile_radius = p.cone_radius;
  out.pile_height = p.cone_height;
  out.box_half_width = p.half;
  std::string attachment;
  dem::EngineState st = loading_pile(o, p, out, attachment);
  const nlohmann::json cached = nlohmann::json::parse(attachment);
  out.kinetic_energy_start = cached.at("pile_kinetic_energy_J").get<double>();

  dem::Simulation sim(p.settings, p.mats);
  sim.add_wall_group(p.box);
  sim.load_state(st);
  st = dem::EngineState{};
  if (!o.write_data.empty())
    write_liggghts_data(o.write_data, sim, p.settings.domain_lo, p.settings.domain_hi, "cargoslip bench pile");
  const double apex = cached.at("apex").get<double>();
  out.stream_bottom = apex + kClearance;
  Stream stream(apex, o);
  stream.feed.restore(cached.at("feed"));
  stream.next_batch = cached.at("next_batch").get<std::int64_t>();
  out.particles_start = sim.particles().size();
  const std::size_t inserted0 = stream.feed.inserted();
  const std::int64_t builds0 = sim.neighbour_builds();
  const double build_s0 = sim.neighbour_build_seconds();
  const double c1 = cpu_seconds_now();
  const auto t1 = std::chrono::steady_clock::now();
  out.particle_steps = stream.run(sim, o.steps);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  out.cpu_seconds = cpu_seconds_now() - c1;
  out.particles_end = sim.particles().size();
  out.inserted = stream.feed.inserted() - inserted0;
  out.neighbour_builds = sim.neighbour_builds() - builds0;
  out.list_build_seconds = sim.neighbour_build_seconds() - build_s0;
  out.state_digest = state_digest(sim);
  out.pairs = sim.pair_count();
  out.contacts = sim.contact_count();
  out.particle_steps_per_second = out.particle_steps / out.wall_seconds;
  const int nthreads = o.threads > 0 ? o.threads : 1;
  out.resident_bytes = resident_bytes_now();
  out.accounted_bytes = static_cast<double>(out.particles_end) * dem::Simulation::bytes_per_particle(nthreads) +
                        static_cast<double>(out.pairs) * dem::Simulation::bytes_per_pair();
  return out;
}

nlohmann::json BenchPileResult::to_json() const {
  return {{"scenario", "pile"},
          {"particles", options.particles},
          {"particles_start", particles_start},
          {"particles_end", particles_end},
          {"inserted", inserted},
          {"threads", options.threads},
          {"steps", options.steps},
          {"dt", dt},
          {"diameter", options.diameter},
          {"pile_radius_m", pile_radius},
          {"pile_height_m", pile_height},
          {"box_half_width_m", box_half_width},
          {"stream", {{"radius_m", kStreamRadius}, {"region_bottom_m", stream_bottom}, {"region_height_m", kRegionHeight},
                      {"batch_period_s", kBatchPeriod}, {"mass_rate_t_h", kMassRate * 3.6}, {"entry_speed_m_s", kEntrySpeed},
                      {"clearance_m", kClearance}, {"lead_s", kStreamLead}}},
          {"kinetic_energy_pile_J", kinetic_energy_start},
          {"from_cache", from_cache},
          {"cache_file", cache_file},
          {"settle_seconds", settle_seconds},
          {"wall_seconds", wall_seconds},
          {"cpu_seconds", cpu_seconds},
          {"particle_steps", particle_steps},
          {"neighbour_builds", neighbour_builds},
          {"list_build_seconds", list_build_seconds},
          {"state_digest", state_digest},
          {"pairs", pairs},
          {"contacts", contacts},
          {"particle_steps_per_second", particle_steps_per_second},
          {"resident_bytes", resident_bytes},
          {"accounted_bytes", accounted_bytes}};
}

}  // namespace cs::experiment
