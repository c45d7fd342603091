// cargoslip experiment: the tilting-box experiment file (kind = "tilt_box"): the IMSBC Code's test
// for a bulk cargo's angle of repose (Appendix 2, 2.1). The sections every kind shares (domain,
// particle, materials, numerics, at_rest, phases, output, run) are read by experiment.cpp's readers,
// as for the rig and the hold; the tilting box adds the box and its floor grating, the fill (a
// pour from low height over the whole box, its region kept `clearance` above the bed, then the
// excess struck off level with the rim), the tilt about the box's lower edge at a stated rate, and
// the slide rule fixed in the file (bulk motion relative to the box).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/angle_units.h"
#include "experiment/experiment.h"
#include "geometry/tilt_box_walls.h"

namespace cs::experiment {

/// The pour: particles appear with `velocity` in a region `region_height` tall over the box's
/// footprint (a grain radius inside its walls), whose bottom is kept `clearance` above the level of
/// the bed under it (its slow grains' volume over the floor at `bed_packing`), never higher than `max_region_bottom` (above the rim by more than the excess
/// heaped over it, so the heap never reaches into the region). At the start of phase
/// `strike_phase` every particle whose centre lies above the rim is removed (struck off level).
struct TiltFill {
  double mass_rate = 100;     // [kg/s]
  double charge_mass = 4500;  // [kg]: more than the box holds (the excess is struck off)
  dem::Vec3 velocity = dem::Vec3(0, 0, -0.5);
  double region_height = 0.1, clearance = 0.1;  // [m]
  double max_region_bottom = 0.85;               // [m] above the floor
  double batch_period = 0.05;                   // [s]
  std::int64_t max_attempts = 1000;
  double bed_speed = 0.2;     // [m/s] a grain slower than this is part of the bed (the region follows it) ...
  double bed_packing = 0.6;   // ... whose level is its grains' volume over the floor at this packing fraction
  std::string strike_phase = "rest";
};

/// The tilt: from the start of phase `phase`, about the box's lower edge (the hinge, along y through
/// x = z = 0; positive raises the end x = length) at `rate` up to `max_tilt`, then held there.
struct TiltProfile {
  std::string phase = "tilt";
  double rate = deg2rad(0.3);       // [rad/s]
  double max_tilt = deg2rad(50.0);  // [rad]
  /// Angle and rate at time tau after the tilt's start (tau <= 0: level, at rest).
  double angle(double tau) const;
  double angular_rate(double tau) const;
  /// Time after the tilt's start at which the box reaches angle a (a <= max_tilt).
  double time_at(double a) const { return a / rate; }
};

/// The slide rule (analysis/tilt_slide.h), fixed in the file before any run: the bulk slides when
/// the mass moving faster than `speed` relative to the box exceeds `mass_fraction` of the box's
/// content at the tilt's start and stays above it for `duration`; searched while the box is between
/// the two angles of `search_range`. `moved_distance`: the rule-free displaced mass counts grains
/// that moved farther than this relative to the box since the tilt's start; `profile_every`: the
/// surface profile is kept at every this much tilt.
struct TiltSlideSpec {
  double speed = 0.05, mass_fraction = 0.1, duration = 0.5;  // [m/s], of the content, [s]
  double search_from = 0, search_to = deg2rad(50.0);  // [rad]
  double moved_distance = 0.05;                       // [m]
  double profile_every = deg2rad(1.0);                // [rad]
  double read_to = deg2rad(0.5);  // the Code's reading resolution [rad]
};

struct TiltExperiment {
  Experiment base;  // kind "tilt_box": the shared sections (feed is filled from [fill])
  geometry::TiltBoxDimensions box;
  TiltFill fill;
  TiltProfile tilt;
  TiltSlideSpec slide;
  std::vector<std::string> reductions;  // of the Code's test as scaled: "fast_tilt", "coarse", "small_box"
  /// What case this is, in words (for the output).
  nlohmann::json describe_case() const;
};

TiltExperiment parse_tilt_experiment(const std::string& text, const std::string& source_name = "experiment");
TiltExperiment read_tilt_experiment(const std::filesystem::path& path);

}  // namespace cs::experiment
