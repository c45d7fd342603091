// cargoslip experiment: the tilting-box run (the IMSBC Code, Appendix 2, 2.1): pour the material
// into the box from low height (the pour's region kept above the bed), settle, strike off the excess
// above the rim, let it come to rest, then tilt the box about its lower edge at the stated rate while
// sampling the time series (tilt angle, kinetic energy, the mass moving relative to the box, the
// mass displaced more than a grain relative to the box since the tilt's start) and the surface
// profile in the box frame; the slide angle is found by the file's rule (analysis/tilt_slide.h).
// The box's walls are one rigid group whose motion is defined on the absolute simulated time,
// offset to the tilt phase's start when that phase begins (as the hold's roll). Like the rig and the
// hold, a tilt run writes a run folder (summary.json, time series, HDF5 snapshots) and can
// checkpoint and resume bit for bit (experiment/checkpoint.h).
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/free_surface.h"
#include "analysis/pile_shape.h"
#include "analysis/slip_detector.h"
#include "experiment/rig_run.h"
#include "experiment/sequence.h"
#include "experiment/tilt_experiment.h"

namespace cs::experiment {

struct TiltOptions {
  std::optional<std::filesystem::path> out_dir;  // none: nothing is written
  bool snapshots = true;                         // HDF5/XDMF series (only with out_dir)
  bool plots = true;                             // run scripts/plot_tilt.py (only with out_dir)
  bool quiet = false;
  // Checkpoints (with out_dir), as the hold's: every `checkpoint_every` seconds of wall clock, at
  // the next at-rest check, to <out>.partial/checkpoint.h5; `resume` continues from it bit for bit
  // (the same experiment, parameters, seed and threads, which it checks).
  std::optional<double> checkpoint_every;
  bool resume = false;
  std::function<void()> after_checkpoint;  // called after each checkpoint is written (tests)
  bool keep_final_state = false;           // TiltOutcome::final_state (tests)
};

/// One row of the time series (at each at-rest check).
struct TiltSample {
  double time = 0, angle = 0, rate = 0;  // [s], [rad], [rad/s]
  std::string phase;
  std::size_t particles = 0, in_box = 0;
  double kinetic_energy = 0;
  double moving_mass_half = 0, moving_mass = 0, moving_mass_double = 0;  // at the rule's speed x0.5, x1, x2 [kg]
  double displaced_mass = 0;  // moved more than slide.moved_distance relative to the box since the tilt's start [kg]
  // The translational kinetic energy relative to the box [J] and the fastest spin [rad/s]: a grain
  // spinning in place adds to kinetic_energy but moves no mass.
  double kinetic_energy_box = 0, max_spin = 0;
};

/// The surface profile across the box's length (box frame) at one tilt angle.
struct TiltProfileSample {
  double time = 0, angle = 0;
  std::vector<analysis::ProfileBin> bins;
};

/// The state at the tilt's start: ids and world positions with the box level.
struct TiltFrame {
  double time = 0;
  double kinetic_energy = 0;  // [J]
  std::vector<std::int64_t> id;
  std::vector<analysis::Vec3> x;
  std::vector<double> mass;
};

struct TiltOutcome {
  std::string status = "ok";
  TiltExperiment experiment;  // as run
  std::vector<PhaseRecord> phases;
  std::vector<TiltSample> series;
  std::vector<TiltProfileSample> profiles;
  analysis::SlipOnset slide;
  double tilt_start = 0;              // [s]
  double content_mass = 0;            // in the box at the tilt's start [kg]
  std::size_t particles = 0;          // in the box at the tilt's start
  std::size_t struck_off = 0;         // removed above the rim
  double kinetic_energy_at_tilt_start = 0;  // [J]
  double wall_seconds = 0, particle_steps = 0;
  std::optional<dem::EngineState> final_state;  // with TiltOptions::keep_final_state
  std::optional<std::filesystem::path> run_folder;
  nlohmann::json summary;
};

/// Apply overrides (mu_s, mu_r, seed, threads) to a tilting-box experiment.
TiltExperiment with_overrides(const TiltExperiment& e, const RigOverrides& o);

/// The box's pose (angle and rate about the hinge) at time tau after the tilt's start.
analysis::HoldPose tilt_pose(const TiltExperiment& x, double tau);

/// Engine, materials and the box's walls (group "box") with the tilt; *tilt_start is the absolute
/// time at which the tilt begins (infinite until the tilt phase starts).
Scenario build_tilt_scenario(const TiltExperiment& x, int threads, std::shared_ptr<double> tilt_start);

/// Run the tilting box. InputError for bad input (nothing half-written is left in out_dir).
TiltOutcome run_tilt(const TiltExperiment& e, const RigOverrides& o, const TiltOptions& opt);

// ---------------------------------------------------------------- shared by both engines
/// One row of the time series from a state at `time` (our engine's at-rest checks and LIGGGHTS'
/// sample dumps alike): the sampler is fed, the displaced mass read from `displaced` when active.
TiltSample tilt_sample(const dem::Particles& p, double time, double kinetic_energy, const TiltExperiment& x,
                       const analysis::HoldPose& pose, const std::string& phase, analysis::SlipMonitor& sampler,
                       const analysis::DisplacementMonitor& displaced);
/// The surface profile in the box frame over the box's footprint (grains up to a box length above
/// the floor, so a heap spilling over the rim is still seen).
TiltProfileSample tilt_profile(const dem::Particles& p, double time, const TiltExperiment& x,
                               const analysis::HoldPose& pose);
/// Is the next profile due at this tilt angle (one every slide.profile_every, the first at the tilt's
/// start, none beyond max_tilt), with `taken` profiles so far?
bool tilt_profile_due(const TiltExperiment& x, std::size_t taken, double angle);

}  // namespace cs::experiment
