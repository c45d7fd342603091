// cargoslip grid EXPERIMENT: the paper's 9x9 sweep over (mu_s, mu_r), CSV + heat maps
// (Figure 10 analogue) and the grid's best match to a measured file. With --point and
// --write-measured it runs one point and writes a measured-angles file with its truth (demo files).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "calibration/calibrate.h"
#include "calibration/distributed.h"
#include "calibration/grid.h"
#include "calibration/rig/rig_evaluator.h"
#include "cli/command.h"
#include "cli/rig_run_flags.h"
#include "common/error.h"
#include "common/files.h"

namespace {

struct GridArgs {
  std::string experiment, measured, db = "runs.h5", out = "grid-out", values, point, write_measured;
  std::uint64_t seed = 1;
  int jobs = 1, threads = 1, np = 1;
  std::string engine = "cargoslip";
  double uncertainty = 0.5;
  bool json = false, from_database = false;
  cs::cli::RigRunFlags rig;
};

// --point with --write-measured: one run at the point, written as a measured-angles file with its truth.
void write_measured_point(const GridArgs& o, cs::calib::Evaluator& ev, cs::calib::RunDatabase& db) {
  using namespace cs::calib;
  cs::require(!o.write_measured.empty(), "point", o.point, "needs --write-measured FILE");
  EvalRequest req;
  for (auto& item : split_list(o.point)) {
    auto eq = item.find('=');
    cs::require(eq != std::string::npos, "point", item, "expected name=value");
    req.params[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
  }
  auto names = ev.parameter_names();
  for (auto& [k, v] : req.params)
    cs::require(std::find(names.begin(), names.end(), k) != names.end(), "point", k, "unknown parameter");
  req.seed = o.seed;
  Runner runner(ev, db, RunnerOptions{1, o.threads, -1, "measured", !o.json});
  auto out = runner.run({req});
  const auto& res = out[0]->record.result;
  cs::require(res.status == EvalResult::Status::ok, "point", o.point, "the run failed: " + res.message);
  // A rig's measured file needs all four angles (read_measured refuses one without): write none
  // rather than one that cannot be read. Another kind's (the tilting box's) gives its [targets].
  const bool rig = ev.kind() == "rig";
  for (const auto& q : quantities_of_kind(ev.kind())) {
    if (rig && !is_angle(q)) continue;
    const std::string& a = q;
    auto why = res.not_measurable.find(a);
    cs::require(res.values.count(a) > 0, "point", o.point,
                std::string("--write-measured needs ") + (rig ? "all four angles" : "every target of the experiment") +
                    ", and this run's " + a + " is not measurable (" +
                    (why == res.not_measurable.end() ? "not reported" : why->second) + "): no file written");
  }
  MeasuredAngles m;
  m.targets_section = !rig;
  m.kind = ev.kind();
  // A measured file names its experiment relative to its own folder (read_measured's rule).
  m.experiment = experiment_relative_to(o.experiment, o.write_measured);
  for (auto& [q, v] : res.values) {
    double u = o.uncertainty;
    if (q == "middle_mass_kg") u = 50;
    if (q == "discharge_time_s") u = 0.5;
    m.targets[q] = {v, u};
  }
  Truth t;
  t.params = req.params;
  t.seed = req.seed;
  m.truth = t;
  cs::write_file_atomic(o.write_measured, format_measured(m));
  nlohmann::json j = {{"measured_file", o.write_measured}, {"truth", req.params}, {"seed", req.seed},
                      {"values", res.values}};
  if (o.json) std::cout << j.dump(2) << std::endl;
  else std::fprintf(stderr, "wrote %s\n", o.write_measured.c_str());
}

void run(const GridArgs& o) {
  using namespace cs::calib;
  cs::require(o.jobs >= 1, "jobs", o.jobs, "must be >= 1");
  cs::require(o.threads >= 1, "threads", o.threads, "must be >= 1");
  auto ev = make_engine_evaluator(cs::engines::engine(o.engine, {.np = o.np}), o.experiment, o.threads);
  o.rig.apply(*ev, o.db);
  if (o.from_database) cs::require(std::filesystem::exists(o.db), "--db", o.db, "no such run database");
  RunDatabase db(o.db);
  // Under `mpirun -np K`: rank 0 runs the grid, ranks 1..K-1 run its evaluations.
  Distributed dist(*ev, db, MpiEnv::detect(), DistributedOptions{"grid", 60, 0.05, 120, !o.json});
  if (dist.is_worker()) {
    dist.work();
    return;
  }
  if (!o.point.empty()) {
    write_measured_point(o, *ev, db);
    return;
  }
  GridOptions g;
  if (!o.values.empty()) g.values = parse_values(o.values);
  g.seed = o.seed;
  g.jobs = o.jobs;
  g.threads = o.threads;
  g.verbose = !o.json;
  g.run = !o.from_database;
  std::optional<MeasuredAngles> m;
  if (!o.measured.empty()) m = read_measured(o.measured);
  g.jobs = dist.jobs(g.jobs);
  GridResult r = run_grid(dist.evaluator(), db, g, m ? &*m : nullptr);
  dist.finish();
  cs::RunFolder folder(o.out);
  write_grid_outputs(r, folder.dir());
  folder.commit();
  r.json["csv"] = (std::filesystem::path(o.out) / "grid.csv").string();
  if (o.json) {
    std::cout << r.json.dump(2) << std::endl;
    return;
  }
  if (o.from_database)
    std::fprintf(stderr, "grid: %zu of %zu points in the database (%zu not yet run, none run now; %ld failed) -> %s\n",
                 r.runs.size(), r.runs.size() + r.missing.size(), r.missing.size(), r.failed, o.out.c_str());
  else
    std::fprintf(stderr, "grid: %zu points (%ld new runs, %ld from the database, %ld failed), %.1f s -> %s\n",
                 r.runs.size(), r.new_evaluations, r.cache_hits, r.failed, r.wall_seconds, o.out.c_str());
  if (!r.json["best_match"].is_null())
    std::fprintf(stderr, "best grid match: %s\n", r.json["best_match"].dump().c_str());
}

}  // namespace

CS_REGISTER_COMMAND(70, ([](CLI::App& app) {
  auto* sub = app.add_subcommand("grid", "The paper's 9x9 sweep of particle and rolling friction");
  auto o = std::make_shared<GridArgs>();
  sub->add_option("EXPERIMENT", o->experiment, "experiment file, or 'synthetic'")->required();
  sub->add_option("--measured", o->measured, "measured-angles file: report the grid's best match");
  sub->add_option("--db", o->db, "run database (HDF5), shared with calibrate");
  sub->add_option("--out", o->out, "output folder (grid.csv, grid.json, grid_heatmaps.png)");
  sub->add_option("--seed", o->seed, "seed of every grid run");
  sub->add_option("--jobs", o->jobs, "evaluations at once");
  sub->add_option("--threads", o->threads, "threads per evaluation");
  sub->add_option("--values", o->values, "grid values for both mu_s and mu_r (default 0.1,...,0.9)");
  sub->add_option("--point", o->point, "instead of the grid: one point, e.g. mu_s=0.7,mu_r=0.6");
  sub->add_option("--write-measured", o->write_measured, "with --point: write a measured file of its values");
  sub->add_option("--uncertainty", o->uncertainty, "with --write-measured: uncertainty_deg of each angle");
  sub->add_flag("--from-database", o->from_database,
                 "run nothing: write the outputs from the runs the database already holds (a grid that spans "
                 "days, looked at on the way); the points not yet run are 'missing' in grid.csv, blank in the heat maps");
  o->rig.add_to(sub);
  sub->add_flag("--json", o->json, "print the result as one JSON object on stdout");
  sub->add_option("--engine", o->engine, "cargoslip (default) or liggghts (each run: mpirun -np N liggghts)");
  sub->add_option("--np", o->np, "MPI ranks of each LIGGGHTS run (with --engine liggghts)");
  sub->callback([o] { run(*o); });
}));
