// cargoslip CLI: `cargoslip hold EXPERIMENT [--material FILE] [--mu-s A --mu-r B] ...` loads, settles
// and rolls the hold on the engine --engine names (engines/engines.h: ours, experiment/hold_run.h,
// or LIGGGHTS on --np N ranks, liggghts/hold_liggghts.h) and writes a run folder; `--dry-run`
// prints the projected cost (experiment/hold_cost.h) instead, with the cluster cost of the LIGGGHTS
// route; `--checkpoint-every S` and `--resume` checkpoint a long run and continue it, as for the rig.
// The theory values shown beside the DEM result come from src/theory for the paper's section 5.1
// inputs (theory::hold_theory_values), the paper's DEM values from theory::PaperInputs.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/command.h"
#include "cli/engine_run_args.h"
#include "common/error.h"
#include "engines/engines.h"
#include "experiment/hold_cost.h"
#include "experiment/hold_experiment.h"
#include "experiment/hold_run.h"
#include "experiment/sequence.h"
#include "theory/paper_table3.h"

namespace {

// samples: "all" or "roll".
struct HoldArgs : cs::cli::EngineRunArgs {
  std::string material;
  double throughput = 0;
  bool dry_run = false;
  double liggghts_rate = 0;  // dry run: LIGGGHTS particle-steps/s per core (0: the measured figure)
};

// The projected cost (`--dry-run`) of x, the experiment with its overrides: here and on a cluster.
void dry_run(const HoldArgs& a, const cs::experiment::HoldExperiment& x) {
  using namespace cs::experiment;
  const int threads = x.base.threads > 0 ? x.base.threads : 2;
  if (!a.json && a.throughput <= 0) std::fprintf(stderr, "measuring throughput (a short in-process bench) ...\n");
  cs::require(a.throughput >= 0, "--throughput", a.throughput, "must be >= 0 (0: measure)");
  ThroughputBench bench;
  if (a.throughput > 0) {
    bench.particle_steps_per_s = a.throughput;
    bench.threads = threads;
    bench.source = "given by --throughput";
  } else {
    bench = measure_throughput(x, threads);
  }
  const HoldCost c = estimate_hold_cost(x, bench);
  nlohmann::json j = c.to_json();
  j["case"] = x.describe_case();
  cs::require(a.liggghts_rate >= 0, "--liggghts-rate", a.liggghts_rate, "must be >= 0 (0: the measured figure)");
  const nlohmann::json lc = liggghts_cluster_cost(x, c, a.liggghts_rate > 0 ? a.liggghts_rate : kLiggghtsRatePerCore);
  j["liggghts_core_hours"] = lc["core_hours"];
  j["liggghts_wall_hours_64_ranks"] = lc["wall_hours_by_ranks"]["64"];
  j["liggghts_wall_hours_256_ranks"] = lc["wall_hours_by_ranks"]["256"];
  j["liggghts_cost"] = lc;
  if (a.json) {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  std::printf("hold %s (dry run): %s\n", x.base.name.c_str(), j["case"]["what"].get<std::string>().c_str());
  std::printf("  particles: %zu\n", c.particles);
  std::printf("  memory: %.3g GiB = particles %.3g GiB (%g B each) + pairs %.3g GiB (%.2f per particle, %s; %g B each)\n",
              c.memory_bytes / 1073741824.0, c.particle_bytes / 1073741824.0, c.bytes_per_particle,
              c.pair_bytes / 1073741824.0, c.pairs_per_particle, c.pairs_source.c_str(), c.bytes_per_pair);
  std::printf("  particle-steps: %.4g over the sequence\n", c.particle_steps);
  std::printf("  throughput: %.4g particle-steps/s (%s)\n", bench.particle_steps_per_s, bench.source.c_str());
  std::printf("  hours here: %.3g\n", c.hours_here);
  std::printf("  on LIGGGHTS (cluster): %.4g core-hours at %.3g particle-steps/s per core (%s)\n",
              lc["core_hours"].get<double>(), lc["rate_particle_steps_per_s_per_core"].get<double>(),
              lc["rate_source"].get<std::string>().c_str());
  if (!lc["runs_on_liggghts"].get<bool>())
    std::printf("    (%s)\n", lc["runs_on_liggghts_note"].get<std::string>().c_str());
  for (const auto& [n, eff] : kClusterRanks)
    std::printf("    %d ranks: %.3g wall hours at an assumed parallel efficiency of %.0f %%\n", n,
                lc["wall_hours_by_ranks"][std::to_string(n)].get<double>(), eff * 100);
  std::printf("    dumps: %.3g GB of samples in all phases, %.3g GB in the roll only (--samples roll), %.3g GB of "
              "snapshots\n",
              lc["sample_dump_bytes_all_phases"].get<double>() / 1e9,
              lc["sample_dump_bytes_roll_only"].get<double>() / 1e9, lc["snapshot_dump_bytes"].get<double>() / 1e9);
}

void print_outcome(const cs::experiment::HoldExperiment& e, const cs::experiment::HoldOutcome& r) {
  const auto& s = r.summary;
  std::printf("hold %s: %s\n", e.base.name.c_str(), s["case"]["what"].get<std::string>().c_str());
  std::printf("  status %s, run folder %s\n", r.status.c_str(), r.run_folder->c_str());
  const cs::theory::PaperInputs paper;
  if (r.onset.found)
    std::printf("  slip onset at roll %.2f deg (t = %.3f s; paper %.1f deg)\n",
                s["slip_onset"]["roll_angle_deg"].get<double>(), r.onset.time, paper.dem_roll_printed_deg);
  else
    std::printf("  no slip onset detected under the rule\n");
  std::printf("  centre of gravity shift %.3f m (paper %.1f m), moved mass %.0f kg of %.0f kg\n",
              s["centre_of_gravity"]["shift_magnitude_m"].get<double>(), paper.dem_cog_shift_printed_m, r.moved_mass,
              r.cargo_mass);
  std::printf("  wall time %.1f s\n", r.wall_seconds);
}

void run(const HoldArgs& a) {
  using namespace cs::experiment;
  HoldExperiment e = read_hold_experiment(a.experiment);
  nlohmann::json material = {{"file", a.experiment}, {"from", "the experiment file's [materials]"}};
  if (!a.material.empty()) {
    const MaterialFile m = read_material_file(a.material);
    apply_material(e, m);
    material = {{"file", a.material}, {"from", "material file (calibration)"}, {"calibration", m.calibration}};
  }
  const RigOverrides o = a.overrides();
  if (a.mu_s || a.mu_r) material["overrides"] = {{"mu_s", a.mu_s ? *a.mu_s : -1}, {"mu_r", a.mu_r ? *a.mu_r : -1}};
  if (a.dry_run) {
    dry_run(a, with_overrides(e, o));
    return;
  }

  HoldOptions opt;
  a.apply_to(opt);
  opt.theory = cs::theory::hold_theory_values();
  opt.material = material;
  cs::require(a.samples == "all" || a.samples == "roll", "--samples", a.samples, "known: all, roll");
  const cs::engines::Engine engine =
      cs::engines::engine(a.engine, {.np = a.np, .hold_samples_all_phases = a.samples == "all"});
  opt.out_dir = !a.out.empty() ? a.out
                               : cs::cli::default_run_folder(with_overrides(e, o).base, engine.run_folder_suffix());
  // Ctrl-C / kill: stop at the next chunk (or stop LIGGGHTS) so the partial run folder is removed
  // (or, with checkpoints, kept with its last checkpoint for --resume).
  cs::experiment::stop_on_signals();
  HoldOutcome r = engine.run_hold(e, o, opt);
  if (a.json) {
    std::cout << r.summary.dump(2) << std::endl;
    return;
  }
  print_outcome(e, r);
}

}  // namespace

CS_REGISTER_COMMAND(35, [](CLI::App& app) {
  auto a = std::make_shared<HoldArgs>();
  auto* sub = app.add_subcommand("hold", "Load, settle and roll a ship's hold; slip onset and centre-of-gravity shift");
  sub->add_option("experiment", a->experiment, "Hold experiment file (TOML), e.g. experiments/hold-demo.toml")
      ->required();
  sub->add_option("--material", a->material, "Material file written by the calibration (material.toml)");
  sub->add_option("--mu-s", a->mu_s, "Particle sliding friction mu_s (overrides the file/material)");
  sub->add_option("--mu-r", a->mu_r, "Particle rolling friction mu_r (overrides the file/material)");
  a->add_run_flags(sub);
  sub->add_flag("--dry-run", a->dry_run, "Print particles, memory, particle-steps and hours here; run nothing");
  sub->add_option("--throughput", a->throughput,
                  "Dry run: particle-steps/s to project with (default: measure a short bench in-process)");
  a->add_engine_flags(sub);
  sub->add_option("--samples", a->samples,
                  "With --engine liggghts: time-series dumps in all phases (all, default) or the roll phase only (roll)");
  sub->add_option("--liggghts-rate", a->liggghts_rate,
                  "Dry run: LIGGGHTS particle-steps/s per core for the cluster cost (default: the measured 4.75e6)");
  a->add_output_flags(sub, "plot_hold.py");
  sub->add_flag("--json", a->json, "Print one JSON object on stdout (summary.json, or the dry run's cost)");
  sub->callback([a] { run(*a); });
});
