// cargoslip calibration: the paper's sweep (section 4.1/5.2): mu_s, mu_r each in {0.1, ..., 0.9}
// (81 runs), through the shared run database, and the grid's best match to measured targets.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "calibration/measured.h"
#include "calibration/runner.h"

namespace cs::calib {

struct GridOptions {
  std::vector<double> values = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::uint64_t seed = 1;
  int jobs = 1, threads = 1;
  bool verbose = false;
  // false: run nothing, report what the database already holds (a grid that spans days, looked at
  // on the way); the points not yet run are listed in GridResult::missing.
  bool run = true;
};

struct GridResult {
  std::vector<RunOutcome> runs;  // mu_s major, mu_r minor (the points the database holds, with run = false)
  std::vector<EvalRequest> missing;  // with run = false: the points not yet in the database
  long new_evaluations = 0, cache_hits = 0, failed = 0;
  double wall_seconds = 0;
  nlohmann::json json;
};

std::vector<double> parse_values(const std::string& s);  // "0.1,0.2,..." (InputError on a bad entry)

GridResult run_grid(Evaluator& ev, RunDatabase& db, const GridOptions& o, const MeasuredAngles* measured);

/// grid.csv (+ grid_heatmaps.png via scripts/plot_calibration.py), grid.json.
void write_grid_outputs(const GridResult& g, const std::filesystem::path& dir, bool plots = true);

}  // namespace cs::calib
