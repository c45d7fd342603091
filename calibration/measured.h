// cargoslip calibration: the measured-angles file (TOML) that a calibration fits to.
//   experiment = "../rig.toml"   # relative to this file (or absolute), or "synthetic"
//   [angles]   alpha1 = { deg = 41.0, uncertainty_deg = 1.0 }  ... all four required
//   [extra]    middle_mass_kg = { value = 1500, uncertainty = 50 }  (optional: middle_mass_kg,
//              discharge_time_s, settled_left_deg, settled_right_deg)
//   [truth]    mu_s = 0.7, mu_r = 0.6, seed = 9001   (optional, demo files: the known answer)
// Unknown keys, a missing angle or a negative uncertainty: InputError naming it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace cs::calib {

struct Target {
  double value = 0;        // deg for angles, SI for extras
  double uncertainty = 0;  // one standard deviation, same unit
};

struct Truth {
  std::map<std::string, double> params;
  std::optional<std::uint64_t> seed;
};

struct MeasuredAngles {
  std::string experiment;                   // as written in the file
  std::filesystem::path experiment_path;    // resolved relative to the file (== experiment for "synthetic")
  std::map<std::string, Target> targets;    // the four angles and any extras
  std::optional<Truth> truth;
  std::filesystem::path source;             // the file it came from
};

MeasuredAngles parse_measured(const std::string& toml_text, const std::filesystem::path& source = {});
MeasuredAngles read_measured(const std::filesystem::path& path);
std::string format_measured(const MeasuredAngles& m);

/// The inverse of parse_measured's resolving rule: what a measured file written to
/// `measured_file` must say so that it names `experiment` (a path from the working directory,
/// an absolute path, or a synthetic name, which is returned unchanged, as is an absolute path).
std::string experiment_relative_to(const std::string& experiment, const std::filesystem::path& measured_file);

}  // namespace cs::calib
