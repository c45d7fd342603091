// cargoslip CLI: what the commands that run one experiment on the engine --engine names (`hold`,
// `tilt`) share: their flags for the run (seed, threads, run folder, checkpoints), the engine and the
// output, the overrides they make of the experiment, and the default run folder's name.
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "experiment/experiment.h"
#include "experiment/rig_run.h"

namespace cs::cli {

struct EngineRunArgs {
  std::string experiment, out;
  std::optional<double> mu_s, mu_r;
  std::int64_t seed = -1;
  int threads = -1;
  bool json = false, no_snapshots = false, no_plots = false, quiet = false, resume = false;
  double checkpoint_every = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  std::string engine = "cargoslip";  // engines::engine_names()
  int np = 1;                        // MPI ranks of each LIGGGHTS run
  std::string samples = "all";       // --engine liggghts: time-series dumps in "all" phases or the moving one only

  /// The experiment's overrides: mu_s, mu_r, seed and threads as given.
  experiment::RigOverrides overrides() const {
    experiment::RigOverrides o;
    o.mu_s = mu_s;
    o.mu_r = mu_r;
    if (seed >= 0) o.seed = static_cast<std::uint64_t>(seed);
    if (threads >= 0) o.threads = threads;
    return o;
  }
  /// The run options these flags set (HoldOptions, TiltOptions): snapshots, plots, quiet (also with
  /// --json), checkpoints and resume.
  template <class Options>
  void apply_to(Options& opt) const {
    opt.snapshots = !no_snapshots;
    opt.plots = !no_plots;
    opt.quiet = quiet || json;
    if (!std::isnan(checkpoint_every)) opt.checkpoint_every = checkpoint_every;
    opt.resume = resume;
  }
  /// --seed, --threads, --out, --checkpoint-every, --resume.
  void add_run_flags(CLI::App* sub) {
    sub->add_option("--seed", seed, "Insertion seed (default: run.seed of the file)");
    sub->add_option("--threads", threads, "OpenMP threads (default: run.threads of the file; 0 = all)");
    sub->add_option("--out", out, "Run folder (default runs/<name>-mus<A>-mur<B>-seed<S>)");
    sub->add_option("--checkpoint-every", checkpoint_every,
                    "Save a checkpoint every SECONDS of wall clock (0: at every at-rest check); a stopped or "
                    "killed run keeps its partial folder and --resume continues it");
    sub->add_flag("--resume", resume,
                  "Continue the stopped run in --out from its checkpoint (same experiment and options)");
  }
  /// --engine, --np.
  void add_engine_flags(CLI::App* sub) {
    sub->add_option("--engine", engine, "cargoslip (our engine) or liggghts (LIGGGHTS 3.8 via mpirun)");
    sub->add_option("--np", np, "MPI ranks of LIGGGHTS (with --engine liggghts)");
  }
  /// --no-snapshots, --no-plots (of scripts/<plot_script>), --quiet.
  void add_output_flags(CLI::App* sub, const std::string& plot_script) {
    sub->add_flag("--no-snapshots", no_snapshots, "Write no HDF5/XDMF snapshot series");
    sub->add_flag("--no-plots", no_plots, "Do not run scripts/" + plot_script);
    sub->add_flag("--quiet", quiet, "No progress lines on stderr");
  }
};

/// The default run folder of an experiment as run (its overrides applied):
/// runs/<name>-mus<A>-mur<B>-seed<S><suffix> (suffix: the engine's).
inline std::string default_run_folder(const experiment::Experiment& e, const std::string& suffix) {
  std::ostringstream os;
  os << "runs/" << e.name << "-mus" << e.particle_material.friction << "-mur" << e.particle_material.rolling_friction
     << "-seed" << e.seed << suffix;
  return os.str();
}

}  // namespace cs::cli
