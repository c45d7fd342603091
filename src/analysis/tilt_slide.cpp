// cargoslip analysis: the tilting box's slide (see tilt_slide.h).
#include "analysis/tilt_slide.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/angle_units.h"

namespace cs::analysis {

SlipOnset find_slide(const SlipMonitor& m, double t_from, double t_to, double sf, double mf, double df) {
  SlipOnset o = m.onset(t_from, sf, mf, df);
  if (o.found && o.time > t_to + 1e-12) {
    SlipOnset none;  // began after the box left the search range
    return none;
  }
  return o;
}

namespace {
nlohmann::json angle_or_null(const SlipOnset& o) {
  return o.found ? nlohmann::json(rad2deg(o.angle)) : nlohmann::json(nullptr);
}

nlohmann::json variant_json(const SlipMonitor& m, const SlipOnset& o, double sf, double mf, double df) {
  return {{"speed_m_s", m.rule().speed * sf},
          {"mass_kg", m.rule().mass * mf},
          {"duration_s", m.rule().duration * df},
          {"found", o.found},
          {"slide_angle_deg", angle_or_null(o)},
          {"time_s", o.found ? nlohmann::json(o.time) : nlohmann::json(nullptr)}};
}
}  // namespace

nlohmann::json slide_rule_grid(const SlipMonitor& m, double t_from, double t_to) {
  constexpr double kFactors[3] = {0.5, 1.0, 2.0};
  nlohmann::json grid = nlohmann::json::array();
  int found = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double sf : kFactors)
    for (double mf : kFactors)
      for (double df : kFactors) {
        const SlipOnset o = find_slide(m, t_from, t_to, sf, mf, df);
        grid.push_back(variant_json(m, o, sf, mf, df));
        if (!o.found) continue;
        ++found;
        lo = std::min(lo, rad2deg(o.angle));
        hi = std::max(hi, rad2deg(o.angle));
      }
  nlohmann::json one = nlohmann::json::array();
  auto add = [&](const char* what, double sf, double mf, double df) {
    nlohmann::json v = variant_json(m, find_slide(m, t_from, t_to, sf, mf, df), sf, mf, df);
    v["variant"] = what;
    one.push_back(v);
  };
  for (const SlipRuleVariant& v : kSlipRuleVariants) add(v.name, v.speed, v.mass, v.duration);
  const bool any = found > 0;
  return {{"grid", "speed, mass and duration each x0.5, x1, x2 (27 rules)"},
          {"rules", grid},
          {"found_in", found},
          {"of", 27},
          {"angle_min_deg", any ? nlohmann::json(lo) : nlohmann::json(nullptr)},
          {"angle_max_deg", any ? nlohmann::json(hi) : nlohmann::json(nullptr)},
          {"angle_spread_deg", any ? nlohmann::json(hi - lo) : nlohmann::json(nullptr)},
          {"one_at_a_time", one}};
}

double read_angle(double angle, double resolution) { return std::round(angle / resolution) * resolution; }

std::vector<ProfileBin> box_surface_profile(const std::vector<Vec3>& x_box, const std::vector<double>& radius,
                                            const Region& region) {
  io::ParticleFrame f;
  f.x = x_box;
  f.radius = radius;
  f.id.resize(x_box.size());
  for (std::size_t i = 0; i < f.id.size(); ++i) f.id[i] = static_cast<std::int64_t>(i);
  return free_surface(f, region).profile;
}

double profile_slope(const std::vector<ProfileBin>& bins) {
  if (bins.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double sx = 0, sz = 0;
  for (const auto& b : bins) sx += b.x, sz += b.z;
  const double n = static_cast<double>(bins.size()), mx = sx / n, mz = sz / n;
  double sxx = 0, sxz = 0;
  for (const auto& b : bins) sxx += (b.x - mx) * (b.x - mx), sxz += (b.x - mx) * (b.z - mz);
  return sxx > 0 ? std::atan(sxz / sxx) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cs::analysis
