// cargoslip analysis: the cargo-slip detector (see slip_detector.h).
#include "analysis/slip_detector.h"
#include "common/angle_units.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace cs::analysis {

static double deg(double r) { return rad2deg(r); }

Vec3 to_hold_frame(const HoldPose& pose, const Vec3& x) {
  const Eigen::Matrix3d Rinv = Eigen::AngleAxisd(-pose.angle, pose.axis.normalized()).toRotationMatrix();
  return Rinv * (x - pose.axis_point) + pose.axis_point;
}

Vec3 velocity_relative_to_hold(const HoldPose& pose, const Vec3& x, const Vec3& v) {
  return v - pose.omega().cross(x - pose.axis_point);
}

std::vector<char> slipped_flags(const std::vector<Vec3>& x, const std::vector<Vec3>& v, const HoldPose& pose,
                                double speed) {
  if (x.size() != v.size()) throw std::invalid_argument("slipped_flags: positions and velocities differ in length");
  std::vector<char> f(x.size());
  const double s2 = speed * speed;
  for (std::size_t i = 0; i < x.size(); ++i) f[i] = velocity_relative_to_hold(pose, x[i], v[i]).squaredNorm() > s2;
  return f;
}

double slipped_mass(const std::vector<Vec3>& x, const std::vector<Vec3>& v, const std::vector<double>& mass,
                    const HoldPose& pose, double speed) {
  if (x.size() != v.size() || x.size() != mass.size())
    throw std::invalid_argument("slipped_mass: positions, velocities and masses differ in length");
  double m = 0;
  const double s2 = speed * speed;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (velocity_relative_to_hold(pose, x[i], v[i]).squaredNorm() > s2) m += mass[i];
  return m;
}

nlohmann::json SlipRule::to_json() const {
  return {{"speed_relative_to_hold_m_s", speed},
          {"mass_kg", mass},
          {"duration_s", duration},
          {"rule", "onset = first time at which the mass of particles moving faster than speed_relative_to_hold_m_s "
                   "relative to the rotating hold (|v - omega x (x - axis_point)|) exceeds mass_kg and stays above "
                   "it for duration_s; the search starts at the roll's start, once the slipped mass has first "
                   "been at or below mass_kg (the cargo spinning up when the hold starts rolling is no slip)"}};
}

nlohmann::json SlipOnset::to_json() const {
  nlohmann::json j;
  if (!found)
    j = {{"found", false},
         {"reason", above_throughout ? "the slipped mass stayed above the threshold from the roll's start on: no "
                                       "onset can be told from the spin-up (the cargo moved relative to the hold "
                                       "throughout)"
                                     : "the slipped mass never stayed above the threshold for the duration"}};
  else
    j = {{"found", true}, {"time_s", time}, {"roll_angle_deg", deg(angle)}};
  if (std::isfinite(baseline)) {
    j["baseline_kg"] = baseline;
    j["spin_up_end_s"] = spin_up_end;
  }
  return j;
}

SlipOnset find_onset(const std::vector<double>& t, const std::vector<double>& a, const std::vector<double>& m,
                     double threshold, double duration, double t_from, bool skip_start_transient) {
  SlipOnset o;
  const std::size_t n = t.size();
  if (a.size() != n || m.size() != n) throw std::invalid_argument("find_onset: series differ in length");
  std::size_t i0 = 0;
  while (i0 < n && t[i0] < t_from) ++i0;
  if (skip_start_transient) {
    // The sample at the roll's start is the state before the hold moved: the spin-up transient
    // follows it, so it must not count as the "at or below" sample that ends the transient.
    while (i0 < n && t[i0] <= t_from) ++i0;
    while (i0 < n && m[i0] > threshold) ++i0;
    if (i0 == n && n > 0 && t[n - 1] > t_from) o.above_throughout = true;
  }
  for (std::size_t i = i0; i < n; ++i) {
    if (!(m[i] > threshold)) continue;
    bool stays = true;
    std::size_t j = i;
    for (; j < n && t[j] <= t[i] + duration + 1e-12; ++j)
      if (!(m[j] > threshold)) {
        stays = false;
        break;
      }
    if (!stays) continue;
    if (j == n && t[n - 1] < t[i] + duration - 1e-12) break;  // the series ends before the duration is up
    o.found = true;
    o.time = t[i];
    o.angle = a[i];
    o.index = i;
    return o;
  }
  return o;
}

SlipOnset find_onset_above_baseline(const std::vector<double>& t, const std::vector<double>& a,
                                    const std::vector<double>& m, double threshold, double duration, double t_from,
                                    double t_until) {
  const std::size_t n = t.size();
  if (a.size() != n || m.size() != n) throw std::invalid_argument("find_onset_above_baseline: series differ in length");
  // Trailing running mean over (t_i - duration, t_i], from the first sample after t_from.
  std::size_t i0 = 0;
  while (i0 < n && t[i0] <= t_from) ++i0;
  std::vector<double> rm(n, std::numeric_limits<double>::quiet_NaN());
  {
    std::size_t lo = i0;
    double sum = 0;
    for (std::size_t i = i0; i < n; ++i) {
      sum += m[i];
      while (t[lo] <= t[i] - duration - 1e-12) sum -= m[lo++];
      if (t[i] >= t_from + duration - 1e-12) rm[i] = sum / static_cast<double>(i - lo + 1);
    }
  }
  // First local minimum of the running mean before t_until.
  std::size_t imin = n;
  for (std::size_t i = i0; i + 1 < n && t[i + 1] <= t_until + 1e-12; ++i) {
    if (!std::isfinite(rm[i]) || !std::isfinite(rm[i + 1])) continue;
    if (rm[i + 1] >= rm[i]) {
      imin = i;
      break;
    }
  }
  SlipOnset o;
  if (imin == n) {
    o.above_throughout = true;  // the spin-up had not ended by t_until
    return o;
  }
  const double base = rm[imin];
  std::vector<double> shifted(n);
  for (std::size_t i = 0; i < n; ++i) shifted[i] = m[i] - base;
  o = find_onset(t, a, shifted, threshold, duration, t[imin], false);
  o.baseline = base;
  o.spin_up_end = t[imin];
  return o;
}

double SlipMonitor::add(double time, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                        const std::vector<double>& mass, const HoldPose& pose) {
  if (x.size() != v.size() || x.size() != mass.size())
    throw std::invalid_argument("SlipMonitor::add: positions, velocities and masses differ in length");
  std::array<double, 3> m{0, 0, 0};
  std::array<double, 3> s2;
  for (int k = 0; k < 3; ++k) s2[k] = std::pow(rule_.speed * kSpeedFactors[k], 2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w2 = velocity_relative_to_hold(pose, x[i], v[i]).squaredNorm();
    for (int k = 0; k < 3; ++k)
      if (w2 > s2[k]) m[k] += mass[i];
  }
  time_.push_back(time);
  angle_.push_back(pose.angle);
  for (int k = 0; k < 3; ++k) mass_[k].push_back(m[k]);
  return m[1];
}

// Which of kSpeedFactors `sf` is (its mass series' index).
static int speed_index(double sf, const char* who) {
  for (int q = 0; q < 3; ++q)
    if (std::fabs(SlipMonitor::kSpeedFactors[q] - sf) < 1e-12) return q;
  throw std::invalid_argument(std::string(who) + ": speed factor must be 0.5, 1 or 2");
}

SlipOnset SlipMonitor::onset(double t_from, double sf, double mf, double df) const {
  const int k = speed_index(sf, "SlipMonitor::onset");
  return find_onset(time_, angle_, mass_[k], rule_.mass * mf, rule_.duration * df, t_from, true);
}

SlipOnset SlipMonitor::onset_above_baseline(double t_from, double t_until, double sf, double mf, double df) const {
  const int k = speed_index(sf, "SlipMonitor::onset_above_baseline");
  return find_onset_above_baseline(time_, angle_, mass_[k], rule_.mass * mf, rule_.duration * df, t_from, t_until);
}

nlohmann::json SlipMonitor::sensitivity(double t_from, double t_until) const {
  nlohmann::json j = nlohmann::json::array();
  auto add = [&](const std::string& what, double sf, double mf, double df) {
    const SlipOnset o = onset(t_from, sf, mf, df);
    nlohmann::json r = {{"variant", what},
                        {"speed_m_s", rule_.speed * sf},
                        {"mass_kg", rule_.mass * mf},
                        {"duration_s", rule_.duration * df},
                        {"onset", o.to_json()}};
    if (t_until > t_from)
      r["onset_above_baseline"] = onset_above_baseline(t_from, t_until, sf, mf, df).to_json();
    j.push_back(r);
  };
  for (const SlipRuleVariant& v : kSlipRuleVariants) add(v.name, v.speed, v.mass, v.duration);
  return j;
}

}  // namespace cs::analysis
