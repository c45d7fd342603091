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
#include "cli/engine_run_args.h"
#include "common/error.h"
#include "engines/engines.h"
#include "experiment/sequence.h"
#include "experiment/tilt_experiment.h"
#include "experiment/tilt_run.h"

namespace {

// samples: "all" or "tilt".
using TiltArgs = cs::cli::EngineRunArgs;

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
  const RigOverrides o = a.overrides();
  TiltOptions opt;
  a.apply_to(opt);
  cs::require(a.samples == "all" || a.samples == "tilt", "--samples", a.samples, "known: all, tilt");
  cs::require(a.np >= 1, "--np", a.np, "must be >= 1");
  const cs::engines::Engine engine =
      cs::engines::engine(a.engine, {.np = a.np, .tilt_samples_all_phases = a.samples == "all"});
  opt.out_dir = !a.out.empty() ? a.out
                               : cs::cli::default_run_folder(with_overrides(e, o).base, engine.run_folder_suffix());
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
  a->add_run_flags(sub);
  a->add_engine_flags(sub);
  sub->add_option("--samples", a->samples,
                  "With --engine liggghts: time-series dumps in all phases (all, default) or the tilt phase only (tilt)");
  a->add_output_flags(sub, "plot_tilt.py");
  sub->add_flag("--json", a->json, "Print one JSON object on stdout (summary.json)");
  sub->callback([a] { run(*a); });
});
