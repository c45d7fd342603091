// cargoslip CLI: `cargoslip tilt EXPERIMENT --mu-s A --mu-r B ...` runs the IMSBC Code's tilting-box
// test (experiment/tilt_run.h: pour, strike off, tilt until the material slides) and writes a run
// folder, on the engine --engine names (engines/engines.h: ours, or LIGGGHTS on --np N ranks,
// liggghts/tilt_liggghts.h); `--checkpoint-every S` and `--resume` checkpoint a long run on our
// engine and continue it, as for the rig and the hold; `--json` prints summary.json (slide_angle_deg, its sensitivity, the kinetic
// energy at the tilt's start, particles, particle-steps, wall seconds).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "cli/command.h"
#include "common/error.h"
#include "engines/engines.h"
#include "experiment/sequence.h"
#include "experiment/tilt_experiment.h"
#include "experiment/tilt_run.h"

namespace {

struct TiltArgs {
  std::string experiment, out;
  std::optional<double> mu_s, mu_r;
  std::int64_t seed = -1;
  int threads = -1;
  bool json = false, no_snapshots = false, no_plots = false, quiet = false, resume = false;
  double checkpoint_every = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  std::string engine = "cargoslip";  // engines::engine_names()
  int np = 1;                        // MPI ranks of each LIGGGHTS run
  std::string samples = "all";       // --engine liggghts: time-series dumps in "all" phases or the "tilt" only
};

void print_outcome(const cs::experiment::TiltOutcome& r) {
  const auto& s = r.summary;
  std::printf("tilt %s: %s\n", r.experiment.base.name.c_str(), s["case"]["what"].get<std::string>().c_str());
  std::printf("  status %s, run folder %s\n", r.status.c_str(), r.run_folder->c_str());
  if (r.slide.found)
    std::printf("  slide angle %.2f deg (read to the Code's resolution: %.1f deg), t = %.3f s\n",
                s["slide_angle_deg"].get<double>(), s["slide_angle_read_deg"].get<double>(), r.slide.time);
  else
    std::printf("  no slide detected under the rule inside the search range\n");
  const auto& g = s["slide_angle_sensitivity"];
  if (g.is_object() && !g["angle_min_deg"].is_null())
    std::printf("  over the 27 rules of the grid: %d found, %.2f .. %.2f deg\n", g["found_in"].get<int>(),
                g["angle_min_deg"].get<double>(), g["angle_max_deg"].get<double>());
  std::printf("  %zu particles in the box at the tilt's start (%zu struck off), kinetic energy then %.3g J\n",
              r.particles, r.struck_off, r.kinetic_energy_at_tilt_start);
  std::printf("  %.4g particle-steps, wall time %.1f s\n", r.particle_steps, r.wall_seconds);
}

void run(const TiltArgs& a) {
  using namespace cs::experiment;
  const TiltExperiment e = read_tilt_experiment(a.experiment);
  RigOverrides o;
  o.mu_s = a.mu_s;
  o.mu_r = a.mu_r;
  if (a.seed >= 0) o.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads >= 0) o.threads = a.threads;
  TiltOptions opt;
  opt.snapshots = !a.no_snapshots;
  opt.plots = !a.no_plots;
  opt.quiet = a.quiet || a.json;
  if (!std::isnan(a.checkpoint_every)) opt.checkpoint_every = a.checkpoint_every;
  opt.resume = a.resume;
  cs::require(a.samples == "all" || a.samples == "tilt", "--samples", a.samples, "known: all, tilt");
  cs::require(a.np >= 1, "--np", a.np, "must be >= 1");
  const cs::engines::Engine engine =
      cs::engines::engine(a.engine, {.np = a.np, .tilt_samples_all_phases = a.samples == "all"});
  if (!a.out.empty()) {
    opt.out_dir = a.out;
  } else {
    const TiltExperiment x = with_overrides(e, o);
    std::ostringstream os;
    os << "runs/" << x.base.name << "-mus" << x.base.particle_material.friction << "-mur"
       << x.base.particle_material.rolling_friction << "-seed" << x.base.seed << engine.run_folder_suffix();
    opt.out_dir = os.str();
  }
  stop_on_signals();  // Ctrl-C / kill: stop at the next chunk; the partial folder is removed or kept
  const TiltOutcome r = engine.run_tilt(e, o, opt);
  if (a.json) {
    std::cout << r.summary.dump(2) << std::endl;
    return;
  }
  print_outcome(r);
}

}  // namespace

CS_REGISTER_COMMAND(37, [](CLI::App& app) {
  auto a = std::make_shared<TiltArgs>();
  auto* sub = app.add_subcommand("tilt", "The IMSBC Code's tilting-box test: pour, strike off, tilt; the slide angle");
  sub->add_option("experiment", a->experiment, "Tilting-box experiment file (TOML), e.g. experiments/tilt-box.toml")
      ->required();
  sub->add_option("--mu-s", a->mu_s, "Particle sliding friction mu_s (overrides the file)");
  sub->add_option("--mu-r", a->mu_r, "Particle rolling friction mu_r (overrides the file)");
  sub->add_option("--seed", a->seed, "Insertion seed (default: run.seed of the file)");
  sub->add_option("--threads", a->threads, "OpenMP threads (default: run.threads of the file; 0 = all)");
  sub->add_option("--out", a->out, "Run folder (default runs/<name>-mus<A>-mur<B>-seed<S>)");
  sub->add_option("--checkpoint-every", a->checkpoint_every,
                  "Save a checkpoint every SECONDS of wall clock (0: at every at-rest check); a stopped or "
                  "killed run keeps its partial folder and --resume continues it");
  sub->add_flag("--resume", a->resume, "Continue the stopped run in --out from its checkpoint (same experiment and options)");
  sub->add_option("--engine", a->engine, "cargoslip (our engine) or liggghts (LIGGGHTS 3.8 via mpirun)");
  sub->add_option("--np", a->np, "MPI ranks of LIGGGHTS (with --engine liggghts)");
  sub->add_option("--samples", a->samples,
                  "With --engine liggghts: time-series dumps in all phases (all, default) or the tilt phase only (tilt)");
  sub->add_flag("--no-snapshots", a->no_snapshots, "Write no HDF5/XDMF snapshot series");
  sub->add_flag("--no-plots", a->no_plots, "Do not run scripts/plot_tilt.py");
  sub->add_flag("--quiet", a->quiet, "No progress lines on stderr");
  sub->add_flag("--json", a->json, "Print one JSON object on stdout (summary.json)");
  sub->callback([a] { run(*a); });
});
