// cargoslip experiment: the end of a tilting-box run: the slide angle by the file's rule, its
// sensitivity over a grid of rules, the rule-free measures (displaced mass and surface profile
// against tilt angle), summary.json and the run folder's files (timeseries.csv,
// surface_profile.csv, final.h5, the snapshot series, plots).
#pragma once
#include <chrono>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "experiment/tilt_run.h"

namespace cs {
class RunFolder;
}

namespace cs::experiment {

class SnapshotSeries;

/// What the run hands to its end.
struct TiltRunRecord {
  std::optional<TiltFrame> before;  // at the tilt's start (none: no tilt phase ran)
  const dem::Particles* final_particles = nullptr;
  double final_time = 0;
  std::int64_t inserted = 0, lost = 0;
  dem::TimeStepReport time_step;
  nlohmann::json checkpoints;  // summary["checkpoints"]
  double tilt_start = 0;       // [s] (infinite: no tilt)
  nlohmann::json engine;       // the engine's description (null: our engine, no "engine" key)
  nlohmann::json extra_files;  // merged into summary["files"]
  std::string notes;           // non-empty: written as the run folder's README.md (files.notes)
};

/// The slide rule of the file with its mass threshold: slide.mass_fraction x the content's mass.
analysis::SlipRule tilt_slide_rule(const TiltExperiment& x, double content_mass);

/// The end of a tilt run. Needs out.experiment, out.phases, out.series, out.profiles, out.status
/// and out.struck_off filled.
void finish_tilt_run(TiltOutcome& out, const TiltRunRecord& rec, const TiltOptions& opt, RunFolder* folder,
                     std::unique_ptr<SnapshotSeries> series, std::chrono::steady_clock::time_point t_wall0);

}  // namespace cs::experiment
