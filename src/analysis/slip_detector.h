// cargoslip analysis: the cargo-slip detector. From particle states (positions, velocities) and the
// hold's pose at that time (roll angle and rate about the roll axis) it forms each particle's
// velocity relative to the rotating hold, v_rel = v - omega x (x - axis_point), omega = rate * axis;
// a particle has "slipped" when |v_rel| exceeds the speed threshold. The onset of cargo slip is the
// first time at which the slipped mass exceeds the mass threshold and stays above it for the
// duration threshold (so a few surface grains rolling, or a short transient, do not count).
// Reads states only; never changes a simulation.
#pragma once
#include <array>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace cs::analysis {

using Vec3 = Eigen::Vector3d;

/// The hold's rigid rotation at one time: angle theta about `axis` (unit) through `axis_point`,
/// and its rate. A hold-frame point x_h is at R(theta)(x_h - p) + p in the world.
struct HoldPose {
  double angle = 0;  // [rad]
  double rate = 0;   // [rad/s]
  Vec3 axis_point = Vec3::Zero();
  Vec3 axis = -Vec3::UnitY();  // anticlockwise looking forward (+y) is positive about -y
  Vec3 omega() const { return rate * axis; }
};

/// World position -> hold frame: x_h = R(-theta)(x - p) + p.
Vec3 to_hold_frame(const HoldPose& pose, const Vec3& x);
/// Velocity relative to the hold (world components): v - omega x (x - p).
Vec3 velocity_relative_to_hold(const HoldPose& pose, const Vec3& x, const Vec3& v);

/// Which particles move faster than `speed` relative to the hold.
std::vector<char> slipped_flags(const std::vector<Vec3>& x, const std::vector<Vec3>& v, const HoldPose& pose,
                                double speed);
/// Their total mass.
double slipped_mass(const std::vector<Vec3>& x, const std::vector<Vec3>& v, const std::vector<double>& mass,
                    const HoldPose& pose, double speed);

/// What counts as cargo slip.
struct SlipRule {
  double speed = 0.1;         // [m/s] relative to the hold
  double mass = 0;            // [kg] slipped mass that must be exceeded
  double duration = 0.25;     // [s] the slipped mass must stay above `mass` this long
  nlohmann::json to_json() const;
};

/// The rule's one-at-a-time variants that every onset is reported beside: the rule itself, then
/// each of speed, mass and duration halved and doubled (factors on the rule's values).
struct SlipRuleVariant {
  const char* name;
  double speed, mass, duration;
};
inline constexpr std::array<SlipRuleVariant, 7> kSlipRuleVariants{{{"rule", 1, 1, 1},
                                                                   {"speed x0.5", 0.5, 1, 1},
                                                                   {"speed x2", 2, 1, 1},
                                                                   {"mass x0.5", 1, 0.5, 1},
                                                                   {"mass x2", 1, 2, 1},
                                                                   {"duration x0.5", 1, 1, 0.5},
                                                                   {"duration x2", 1, 1, 2}}};

struct SlipOnset {
  bool found = false;
  double time = std::numeric_limits<double>::quiet_NaN();   // [s]
  double angle = std::numeric_limits<double>::quiet_NaN();  // hold angle then [rad]
  std::size_t index = 0;                                    // sample index
  /// Not found because the slipped mass never fell to the threshold after the roll's start (the
  /// spin-up never ended: the cargo moved relative to the hold throughout), as opposed to a mass
  /// that never stayed above it long enough. The two mean opposite things and are reported apart.
  bool above_throughout = false;
  /// Set by find_onset_above_baseline only: the slipped mass taken as the spin-up's residue [kg]
  /// (NaN otherwise), and the time at which the spin-up was taken to end.
  double baseline = std::numeric_limits<double>::quiet_NaN();
  double spin_up_end = std::numeric_limits<double>::quiet_NaN();
  nlohmann::json to_json() const;  // degrees at the edge; {"found": false, "reason": ...} when not found
};

/// First sample i (with time >= t_from) where mass[i] > threshold and every later sample with
/// time <= time[i] + duration also exceeds it (and the series reaches time[i] + duration).
/// skip_start_transient: the search begins only at the first sample after t_from (time > t_from:
/// the sample at t_from is the state before the hold moved) whose mass is at or below the threshold, so a slipped mass already above it when the search starts (the cargo
/// spinning up when the hold starts rolling at its full rate) is not an onset.
SlipOnset find_onset(const std::vector<double>& time, const std::vector<double>& angle,
                     const std::vector<double>& mass, double threshold, double duration,
                     double t_from = -std::numeric_limits<double>::infinity(), bool skip_start_transient = false);

/// The fallback detector (decision of 2026-12-22, made after the first ladder run, in which the
/// slipped mass never fell to the threshold after the roll's start, so that find_onset found none;
/// find_onset stays the primary answer and this one is always reported beside it, never instead of it).
/// The spin-up is taken to end at the first local minimum, between t_from + duration and t_until,
/// of the slipped mass's trailing running mean over `duration`; that running mean is the baseline.
/// The onset is the first later sample whose mass exceeds baseline + threshold and stays above it
/// for the duration (as find_onset). Not found (found = false) where the running mean has no
/// minimum before t_until (it still falls at the roll out's end) or the mass never rises so.
SlipOnset find_onset_above_baseline(const std::vector<double>& time, const std::vector<double>& angle,
                                    const std::vector<double>& mass, double threshold, double duration,
                                    double t_from, double t_until);

/// A time series of slipped mass at the rule's speed and at speed x0.5 and x2 (for the rule's
/// sensitivity), fed one state at a time.
class SlipMonitor {
 public:
  static constexpr std::array<double, 3> kSpeedFactors{0.5, 1.0, 2.0};
  explicit SlipMonitor(const SlipRule& rule) : rule_(rule) {}
  /// Add a state at `time` with the hold at `pose`; returns the slipped mass at the rule's speed.
  double add(double time, const std::vector<Vec3>& x, const std::vector<Vec3>& v, const std::vector<double>& mass,
             const HoldPose& pose);
  /// Put back the samples that add() recorded before a checkpoint (a run resumed from it): each
  /// sample's time, hold angle and slipped mass at each speed factor; replaces what it holds.
  void restore(std::vector<double> time, std::vector<double> angle, std::array<std::vector<double>, 3> mass) {
    for (const auto& m : mass)
      if (m.size() != time.size() || angle.size() != time.size())
        throw std::invalid_argument("SlipMonitor::restore: times, angles and masses differ in length");
    time_ = std::move(time);
    angle_ = std::move(angle);
    mass_ = std::move(mass);
  }
  const SlipRule& rule() const { return rule_; }
  std::size_t size() const { return time_.size(); }
  const std::vector<double>& time() const { return time_; }
  const std::vector<double>& angle() const { return angle_; }
  /// Slipped mass at speed factor k (0: x0.5, 1: x1, 2: x2).
  const std::vector<double>& mass(int k = 1) const { return mass_[k]; }
  /// Onset under the rule scaled by the given factors (speed factor must be one of kSpeedFactors),
  /// searched from t_from with the start transient skipped (see find_onset).
  SlipOnset onset(double t_from, double speed_factor = 1, double mass_factor = 1, double duration_factor = 1) const;
  /// The fallback onset (find_onset_above_baseline, the spin-up's end searched before t_until),
  /// under the rule scaled by the given factors.
  SlipOnset onset_above_baseline(double t_from, double t_until, double speed_factor = 1, double mass_factor = 1,
                                 double duration_factor = 1) const;
  /// The onset under the rule and with each threshold x0.5 and x2 (one at a time); where t_until >
  /// t_from, each variant also carries the fallback onset ("onset_above_baseline").
  nlohmann::json sensitivity(double t_from, double t_until = -std::numeric_limits<double>::infinity()) const;

 private:
  SlipRule rule_;
  std::vector<double> time_, angle_;
  std::array<std::vector<double>, 3> mass_;
};

}  // namespace cs::analysis
