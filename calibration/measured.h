// cargoslip calibration: the measured-angles file (TOML) that a calibration fits to.
// A rig's (kind = "rig", or "synthetic"):
//   experiment = "../rig.toml"   # relative to this file (or absolute), or "synthetic"
//   [angles]   alpha1 = { deg = 41.0, uncertainty_deg = 1.0 }  ... all four required
//   [extra]    middle_mass_kg = { value = 1500, uncertainty = 50 }  (optional: middle_mass_kg,
//              discharge_time_s, settled_left_deg, settled_right_deg)
//   [truth]    mu_s = 0.7, mu_r = 0.6, seed = 9001   (optional, demo files: the known answer)
// Another experiment kind's (the tilting box, kind = "tilt_box", or "synthetic-tilt"): its results
// in [targets], a name ending in _deg given in degrees, any other in SI units:
//   experiment = "../tilt-box.toml"
//   [targets]  slide_deg = { deg = 49.7, uncertainty_deg = 0.5 }   (or name = { value, uncertainty })
//   [truth]    as above
// A file gives either [angles]/[extra] or [targets]. Which names [targets] may hold depends on the
// experiment's kind, which is in the experiment file: parse_measured checks them where the
// experiment is an analytic name, resolve_kind (read_measured_for_calibration) for a file.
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
  bool targets_section = false;             // the targets were given in [targets] (not [angles]/[extra])
  std::string kind;                         // the experiment's kind ("rig", "tilt_box"): empty until known
};

MeasuredAngles parse_measured(const std::string& toml_text, const std::filesystem::path& source = {});
MeasuredAngles read_measured(const std::filesystem::path& path);

/// Checks m's targets against its experiment's kind ("rig": [angles]/[extra]; "tilt_box": [targets]
/// with the kind's quantities) and sets m.kind. InputError naming the file, the field and the value.
void check_kind(MeasuredAngles& m, const std::string& kind);
/// read_measured, then its experiment's kind (experiment_kind: "rig" or "tilt_box"; InputError
/// "measured file = F: experiment = E: kind = ...: ..." for a kind no calibration can fit, or an
/// experiment file that is not there) checked against its targets (check_kind). `experiment`, where
/// not empty, replaces the file's experiment (calibrate --experiment).
MeasuredAngles read_measured_for_calibration(const std::filesystem::path& path, const std::string& experiment = "");
std::string format_measured(const MeasuredAngles& m);

/// The inverse of parse_measured's resolving rule: what a measured file written to
/// `measured_file` must say so that it names `experiment` (a path from the working directory,
/// an absolute path, or a synthetic name, which is returned unchanged, as is an absolute path).
std::string experiment_relative_to(const std::string& experiment, const std::filesystem::path& measured_file);

}  // namespace cs::calib
