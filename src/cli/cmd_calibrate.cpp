// cargoslip calibrate MEASURED [MEASURED ...]: fit the free DEM parameters (default mu_s, mu_r) to
// measured angles (surrogate/Ceres or NLopt), with a 95% region, identifiability and a material
// file. Several measured files, each naming its experiment (a rig, a tilting box), make one joint
// calibration: every point runs on each experiment, one chi2 over all their targets (joint.h).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "calibration/calibrate.h"
#include "calibration/distributed.h"
#include "calibration/rig/rig_evaluator.h"
#include "cli/command.h"
#include "cli/rig_run_flags.h"
#include "common/error.h"
#include "common/files.h"

namespace {

struct CalibrateArgs {
  std::vector<std::string> measured;
  std::string experiment, method = "surrogate", global = "directl", local = "bobyqa";
  std::string free = "mu_s,mu_r", bounds, fixed, targets, db = "runs.h5", out = "calibration-out";
  long budget = 40;
  int replicates = 0, jobs = 1, threads = 1, np = 1, verify = 2;
  std::string engine = "cargoslip";
  std::uint64_t seed = 1;
  bool json = false, from_database = false;
  cs::cli::RigRunFlags rig;
};

// The calibration's options from the flags (InputError on a bad flag), its experiment the measured
// file's unless --experiment names one.
cs::calib::CalibrationOptions calibration_options(const CalibrateArgs& o, const cs::calib::MeasuredAngles& m) {
  using namespace cs::calib;
  CalibrationOptions c;
  c.method = o.method;
  c.global = o.global;
  c.local = o.local;
  c.budget = o.budget;
  c.free = split_list(o.free);
  c.bounds = parse_bounds(o.bounds);
  for (auto& item : split_list(o.fixed)) {
    auto eq = item.find('=');
    cs::require(eq != std::string::npos, "fix", item, "expected name=value");
    try {
      c.fixed[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
    } catch (const std::exception&) {
      throw cs::InputError("fix = " + item + ": not a number");
    }
  }
  c.targets = split_list(o.targets);
  c.replicates = o.replicates;
  c.seed = o.seed;
  c.jobs = o.jobs;
  c.threads = o.threads;
  c.verbose = !o.json;
  cs::require(o.budget >= 1, "budget", o.budget, "must be >= 1");
  check_verify_budget(o.budget, o.verify);  // (before the database, or its lock, is made)
  cs::require(o.threads >= 1, "threads", o.threads, "must be >= 1");
  c.experiment = o.experiment.empty() ? m.experiment_path.string() : o.experiment;
  c.verify = o.verify;
  c.from_database = o.from_database;
  return c;
}

// What was recovered, on stderr: the runs, each parameter's interval, the verification, warnings.
void print_summary(const cs::calib::CalibrationResult& r, const cs::calib::MeasuredAngles& m, const std::string& out) {
  std::fprintf(stderr, "calibration (%s): %zu evaluations (%ld new, %ld from the database), %.1f s%s\n",
               r.json["method"].get<std::string>().c_str(), r.runs.size(), r.new_evaluations, r.cache_hits,
               r.wall_seconds,
               r.json.value("interim", false)
                   ? (": INTERIM, " + r.json["from_database"]["missing_runs"].dump() + " runs it asks for not in the database yet").c_str()
                   : "");
  {
    const auto& f = r.json["runs_in_fit"];
    if (f["other_origins"].empty())
      std::fprintf(stderr, "  the surrogate is fitted to %ld runs, all of this calibration\n", f["total"].get<long>());
    else {
      std::string others;
      for (auto& [org, count] : f["other_origins"].items())
        others += (others.empty() ? "" : ", ") + std::to_string(count.get<long>()) + " " + org;
      std::fprintf(stderr, "  the surrogate is fitted to %ld runs: %ld of this calibration, %s\n",
                   f["total"].get<long>(), f["this_calibration"].get<long>(), others.c_str());
    }
  }
  for (std::size_t j = 0; j < r.box.size(); ++j) {
    const auto& n = r.box.names[j];
    std::fprintf(stderr, "  %-14s recovered %-8s 95%% [%s, %s]  %s", n.c_str(),
                 r.json["recovered"][n].dump().c_str(), r.json["interval95"][n][0].dump().c_str(),
                 r.json["interval95"][n][1].dump().c_str(),
                 r.region.identifiable[j] ? "identifiable" : "NOT identifiable");
    if (m.truth && m.truth->params.count(n)) std::fprintf(stderr, "  (known: %g)", m.truth->params.at(n));
    std::fprintf(stderr, "\n");
  }
  if (r.verification) {
    const auto& v = *r.verification;
    std::string seeds;
    for (auto s : v.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
    std::fprintf(stderr, "  verification: %zu runs at the recovered set (seeds %s%s); z = deviation / "
                 "sqrt(target uncertainty^2 + one run's sd^2 / runs), limit: Student's t at 95%% for its dof:\n", v.seeds.size(), seeds.c_str(),
                 v.failed ? (", " + std::to_string(v.failed) + " failed").c_str() : "");
    for (auto& q : v.quantities)
      std::fprintf(stderr, "    %-18s run mean %9.4g (%d)  target %9.4g  deviation %+9.3g  z %+5.1f (limit %.2f)  %s  (%s one run's sd %.3g: replicates %.3g on %d dof, runs about the surrogate %.3g on %.0f)\n",
                   q.quantity.c_str(), q.mean, q.runs, q.target, q.deviation, q.z, q.z_critical,
                   q.consistent ? "consistent" : "INCONSISTENT", q.within_scatter ? "within" : "outside",
                   q.run_sd, q.replicate_scatter, q.replicate_scatter_dof, q.surrogate_residual_sd,
                   q.surrogate_residual_dof);
  }
  std::fprintf(stderr, "  chi2 %.4g at the recovered set, by target:", r.json["chi2_surrogate"].get<double>());
  const auto& contributions = r.json["chi2_contributions"];
  for (std::size_t k = 0; k < contributions.size() && k < r.objective.quantities.size(); ++k)  // (names as the targets)
    std::fprintf(stderr, " %s %.3g", r.objective.quantities[k].c_str(),
                 contributions[k]["contribution"].is_number() ? contributions[k]["contribution"].get<double>() : NAN);
  std::fprintf(stderr, "\n");
  for (auto& w : r.region.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::fprintf(stderr, "outputs in %s\n", out.c_str());
}

void run(const CalibrateArgs& o) {
  using namespace cs::calib;
  if (o.measured.size() > 1)
    cs::require(o.experiment.empty(), "--experiment", o.experiment,
                "replaces the experiment of one measured file; with several, each file names its own");
  std::vector<MeasuredAngles> files;
  for (auto& f : o.measured) files.push_back(read_measured_for_calibration(f, o.experiment));
  const JointMeasured j = join_measured(std::move(files));
  const MeasuredAngles& m = j.merged;
  CalibrationOptions c = calibration_options(o, m);
  if (o.from_database) cs::require(std::filesystem::exists(o.db), "--db", o.db, "no such run database");
  const MpiEnv env = MpiEnv::detect();
  if (j.joint())
    cs::require(!env.distributed(), "mpirun -np", env.size,
                "a joint calibration (several experiments) runs in one process: drop mpirun, use --jobs");
  const auto engine = cs::engines::engine(o.engine, {.np = o.np});
  std::vector<std::unique_ptr<Evaluator>> evs;
  for (auto& x : j.experiments) {
    evs.push_back(make_engine_evaluator(engine, j.joint() ? x.experiment : c.experiment, o.threads));
    o.rig.apply(*evs.back(), o.db);
  }
  RunDatabase db(o.db);
  // Under `mpirun -np K`: rank 0 runs the search, ranks 1..K-1 run its evaluations.
  Distributed dist(*evs.front(), db, env, DistributedOptions{"calibrate", 60, 0.05, 120, !o.json});
  if (dist.is_worker()) {
    dist.work();
    return;
  }
  c.jobs = dist.jobs(c.jobs);
  std::vector<Evaluator*> slots = {&dist.evaluator()};
  for (std::size_t e = 1; e < evs.size(); ++e) slots.push_back(evs[e].get());
  CalibrationResult r = calibrate(j, slots, db, c);
  dist.finish();
  cs::RunFolder folder(o.out);
  write_calibration_outputs(r, m, c, folder.dir());
  folder.commit();
  if (o.json) {
    std::cout << r.json.dump(2) << std::endl;
    return;
  }
  print_summary(r, m, o.out);
}

}  // namespace

CS_REGISTER_COMMAND(80, ([](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Calibrate DEM parameters against measured files: one, or several at once (a joint calibration: each file "
      "names its experiment, a rig's angles or a tilting box's slide angle; every point runs on each experiment "
      "and one chi2 sums all their targets; calibration.json's chi2_contributions gives each target's share)");
  auto o = std::make_shared<CalibrateArgs>();
  sub->add_option("MEASURED", o->measured,
                  "measured TOML files, each naming its experiment (a rig: [angles]/[extra]; a tilting box, "
                  "kind = \"tilt_box\" or \"synthetic-tilt\": [targets] slide_deg); the same target of the same "
                  "experiment in two files is an error")
      ->required();
  sub->add_option("--experiment", o->experiment,
                  "experiment file (default: the measured file's), or 'synthetic'; with one measured file only");
  sub->add_option("--budget", o->budget,
                  "DEM evaluations this calibration may make, those of a stopped earlier attempt at it included "
                  "(runs of other calibrations or the grid found in the database are free); in a joint calibration each "
                  "experiment's run at a point is one evaluation");
  sub->add_option("--verify", o->verify,
                  "DEM runs at the recovered set after the search, with seeds it did not use there: their angles "
                  "against the targets (calibration.json's verification); they come out of the budget (0: none)")
      ->capture_default_str();
  sub->add_option("--method", o->method, "surrogate (default) or nlopt");
  sub->add_option("--global", o->global, "NLopt global stage: directl (default), crs2, isres, none");
  sub->add_option("--local", o->local, "NLopt local stage: bobyqa (default), cobyla, neldermead, none");
  sub->add_option("--free", o->free, "free parameters: mu_s,mu_r[,restitution,wall_friction]");
  sub->add_option("--bounds", o->bounds, "bounds, e.g. mu_s=0.05:1.2,mu_r=0.05:1.2");
  sub->add_option("--fix", o->fixed, "fixed parameter values, e.g. restitution=0.3");
  sub->add_option("--targets", o->targets,
                  "targets (default: all in the measured files); with several experiments a name is a target's "
                  "plain name (alpha1: of every experiment that gives it) or label/name (rig/alpha1, tilt-box/slide_deg)");
  sub->add_option("--replicates", o->replicates, "seeds per search point (0: one, scatter pooled from the DB)");
  sub->add_option("--seed", o->seed, "first seed of the search");
  sub->add_option("--db", o->db, "run database (HDF5), shared with the grid");
  sub->add_option("--out", o->out, "output folder");
  sub->add_option("--jobs", o->jobs, "evaluations at once");
  sub->add_option("--threads", o->threads, "threads per evaluation");
  o->rig.add_to(sub);
  sub->add_flag("--from-database", o->from_database,
                "run nothing: replay the calibration on what --db holds and write where it stands (an interim "
                "result, said so in calibration.json, while runs it asks for are missing)");
  sub->add_flag("--json", o->json, "print calibration.json on stdout");
  sub->add_option("--engine", o->engine, "cargoslip (default) or liggghts (each run: mpirun -np N liggghts)");
  sub->add_option("--np", o->np, "MPI ranks of each LIGGGHTS run (with --engine liggghts)");
  sub->callback([o] { run(*o); });
}));
