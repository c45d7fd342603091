// cargoslip analysis: the tilting box's slide (the IMSBC Code, Appendix 2, 2.1: the box is tilted
// until the material slides in bulk; the result is the box top's angle to the horizontal then).
// The detector is the hold's slip detector (slip_detector.h) with the box as the rotating frame:
// the slide is the first time the mass moving faster than the rule's speed relative to the box
// exceeds the rule's mass and stays above it for the rule's duration, searched while the box is
// inside the slide angle's search range. Here also: the rule's sensitivity over a grid of rules,
// the Code's reading of the angle, and the rule-free surface profile in the box frame.
// Reads states only.
#pragma once
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/free_surface.h"
#include "analysis/slip_detector.h"

namespace cs::analysis {

/// The slide under the monitor's rule scaled by the factors (speed factor one of
/// SlipMonitor::kSpeedFactors), searched from t_from (the box at the search range's bottom) and
/// found only if it begins by t_to (the box at the range's top).
SlipOnset find_slide(const SlipMonitor& m, double t_from, double t_to, double speed_factor = 1,
                     double mass_factor = 1, double duration_factor = 1);

/// The slide angle over the grid of rules speed x {0.5, 1, 2}, mass x {0.5, 1, 2}, duration
/// x {0.5, 1, 2} (27 rules): each rule's angle, how many found one, the range of the angles found,
/// and the one-at-a-time variants (the rule, then each threshold x0.5 and x2) as the hold reports them.
nlohmann::json slide_rule_grid(const SlipMonitor& m, double t_from, double t_to);

/// An angle as the Code reads it: to the nearest multiple of `resolution` (Appendix 2, 2.1: 0.5 deg).
double read_angle(double angle, double resolution);

/// The free surface across the box's length in the box frame: for each bin along x (one grain
/// wide), the median and the highest of the column tops across the width (free_surface.h), of the
/// grains inside `region` (box-frame positions x_box); strays (flying grains) are left out.
std::vector<ProfileBin> box_surface_profile(const std::vector<Vec3>& x_box, const std::vector<double>& radius,
                                            const Region& region);

/// The profile's inclination to the box top [rad]: the least-squares line through the bins' median
/// tops (z against x, box frame); NaN with fewer than two bins. Positive: the surface rises towards
/// the box's high end (x = length).
double profile_slope(const std::vector<ProfileBin>& bins);

}  // namespace cs::analysis
