// The tilting box's slide detector (analysis/tilt_slide.h, issue 33, acceptance 1) on constructed
// motion: a bed of grains at rest in a box tilting at the Code's 0.3 deg/s, from which a block of
// grains is slid at a known tilt angle, is found to slide at that angle; grains rolling one by one
// down the surface are not a slide; a slide after the search range is not reported; the rule grid,
// the Code's reading to 0.5 deg and the profile's slope.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <Eigen/Geometry>

#include "analysis/tilt_slide.h"
#include "common/angle_units.h"

namespace {
using namespace cs::analysis;
using cs::deg2rad;
using cs::rad2deg;

constexpr double kRate = deg2rad(0.3);  // [rad/s]
constexpr double kSample = 0.05;        // [s]
constexpr double kD = 0.05;             // grain diameter [m]
constexpr int kNx = 24, kNy = 16, kNz = 12;

HoldPose pose_at(double t) {
  HoldPose p;
  p.angle = kRate * t;
  p.rate = kRate;
  p.axis_point = Vec3::Zero();
  p.axis = -Vec3::UnitY();
  return p;
}

// A bed of kNx x kNy x kNz grains in the box frame; `relative(i, layer, t)` gives grain i's velocity
// relative to the box, in the box frame. Fed to a monitor at every sample until `t_end`.
SlipMonitor monitor_of(const std::function<Vec3(int, int, double)>& relative, double t_end, double mass_fraction) {
  std::vector<Vec3> xb;
  std::vector<int> layer;
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        xb.emplace_back((i + 0.5) * kD, (j + 0.5) * kD, (k + 0.5) * kD);
        layer.push_back(k);
      }
  const std::vector<double> mass(xb.size(), 0.314159);
  const double total = 0.314159 * xb.size();
  SlipMonitor m(SlipRule{0.05, mass_fraction * total, 0.5});
  for (double t = 0; t <= t_end + 1e-9; t += kSample) {
    const HoldPose p = pose_at(t);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(p.angle, p.axis).toRotationMatrix();
    std::vector<Vec3> x(xb.size()), v(xb.size());
    for (std::size_t n = 0; n < xb.size(); ++n) {
      x[n] = R * xb[n];
      v[n] = p.omega().cross(x[n]) + R * relative(static_cast<int>(n), layer[n], t);
    }
    m.add(t, x, v, mass, p);
  }
  return m;
}

const double kTimeAt50 = deg2rad(50.0) / kRate;

TEST(TiltSlideDetector, BlockSlidFromAKnownTiltAngleIsDetectedAtThatAngle) {
  const double slide_deg = 35.0, t_slide = deg2rad(slide_deg) / kRate;
  // The top four layers (a third of the bed) slide down the slope (towards the hinge, -x) at 0.2 m/s.
  const SlipMonitor m = monitor_of(
      [&](int, int layer, double t) -> Vec3 { return t >= t_slide && layer >= kNz - 4 ? Vec3(-0.2, 0, 0) : Vec3::Zero(); },
      kTimeAt50, 0.1);
  const SlipOnset o = find_slide(m, 0, kTimeAt50);
  ASSERT_TRUE(o.found);
  EXPECT_NEAR(rad2deg(o.angle), slide_deg, rad2deg(kRate * kSample) + 1e-9);
  EXPECT_DOUBLE_EQ(rad2deg(read_angle(o.angle, deg2rad(0.5))), 35.0);
}

TEST(TiltSlideDetector, GrainsRollingIndividuallyOnTheSurfaceAreNotASlide) {
  // One grain in twenty of the top layer rolls down at 0.5 m/s throughout; from 30 deg a different
  // handful of surface grains breaks loose every second and rolls for half a second.
  const int top = kNz - 1;
  const SlipMonitor m = monitor_of(
      [&](int n, int layer, double t) -> Vec3 {
        if (layer != top) return Vec3::Zero();
        if (n % 20 == 0) return Vec3(-0.5, 0, 0);
        const int second = static_cast<int>(t);
        if (rad2deg(kRate * t) > 30 && n % 7 == second % 7 && t - second < 0.5) return Vec3(-0.3, 0, 0);
        return Vec3::Zero();
      },
      kTimeAt50, 0.1);
  EXPECT_FALSE(find_slide(m, 0, kTimeAt50).found);
  // Even the whole surface layer moving at once (8 % of a bed 12 grains deep) is under the rule's 10 %.
  const SlipMonitor layer = monitor_of(
      [&](int, int l, double t) -> Vec3 { return l == top && t > 60 ? Vec3(-0.3, 0, 0) : Vec3::Zero(); }, kTimeAt50, 0.1);
  EXPECT_FALSE(find_slide(layer, 0, kTimeAt50).found);
}

TEST(TiltSlideDetector, ASlideAfterTheSearchRangeIsNotReported) {
  const double t_slide = deg2rad(45.0) / kRate;
  const SlipMonitor m = monitor_of(
      [&](int, int layer, double t) -> Vec3 { return t >= t_slide && layer >= kNz - 4 ? Vec3(-0.2, 0, 0) : Vec3::Zero(); },
      kTimeAt50, 0.1);
  EXPECT_TRUE(find_slide(m, 0, kTimeAt50).found);
  EXPECT_FALSE(find_slide(m, 0, deg2rad(40.0) / kRate).found);
}

TEST(TiltSlideDetector, RuleGridGivesEveryRulesAngleAndTheirRange) {
  const double t_slide = deg2rad(35.0) / kRate;
  const SlipMonitor m = monitor_of(
      [&](int, int layer, double t) -> Vec3 { return t >= t_slide && layer >= kNz - 4 ? Vec3(-0.2, 0, 0) : Vec3::Zero(); },
      kTimeAt50, 0.1);
  const nlohmann::json g = slide_rule_grid(m, 0, kTimeAt50);
  EXPECT_EQ(g["rules"].size(), 27u);
  EXPECT_EQ(g["found_in"].get<int>(), 27);  // a third of the bed at 0.2 m/s passes every rule of the grid
  EXPECT_NEAR(g["angle_min_deg"].get<double>(), 35.0, 0.02);
  EXPECT_LT(g["angle_spread_deg"].get<double>(), 0.02);
  ASSERT_EQ(g["one_at_a_time"].size(), 7u);
  EXPECT_EQ(g["one_at_a_time"][0]["variant"], "rule");
}

TEST(TiltSlideDetector, ReadToTheCodesHalfDegree) {
  EXPECT_DOUBLE_EQ(rad2deg(read_angle(deg2rad(35.2), deg2rad(0.5))), 35.0);
  EXPECT_DOUBLE_EQ(rad2deg(read_angle(deg2rad(35.3), deg2rad(0.5))), 35.5);
}

TEST(TiltSlideDetector, ProfileSlopeOfAStraightSurface) {
  std::vector<ProfileBin> bins;
  for (int k = 0; k < 10; ++k) bins.push_back({0.1 * k, 0.5 - std::tan(deg2rad(12.0)) * 0.1 * k, 0, 3});
  EXPECT_NEAR(rad2deg(profile_slope(bins)), -12.0, 1e-9);
  EXPECT_TRUE(std::isnan(profile_slope({bins[0]})));
}

}  // namespace
