// cargoslip runs DB: what a run database holds, one line per run (or --json): who asked for it,
// the parameters and seed, the outcome and the angles. A calibration or grid that spans days can
// be followed, and its evidence shown, before it finishes. Reads the file only (never writes it);
// --export OUT writes the listed runs to a new database, e.g. one calibration's own runs, so that
// it can be replayed exactly after others have added theirs (a surrogate fits every run there).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include "calibration/run_database.h"
#include "cli/command.h"
#include "common/error.h"
#include "common/files.h"

CS_REGISTER_COMMAND(75, ([](CLI::App& app) {
  auto* sub = app.add_subcommand("runs", "List the runs in a run database (calibrate and grid share one)");
  struct Opts {
    std::string db, origin, export_to;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("DB", o->db, "run database (HDF5), e.g. runs/rig-default.h5")->required();
  sub->add_option("--origin", o->origin, "only the runs whose origin starts with this (e.g. grid, calibrate:)");
  sub->add_option("--export", o->export_to,
                  "write the listed runs to this new run database (refused if it exists), e.g. one calibration's "
                  "own runs (--origin calibrate:HASH) to replay it exactly");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([o] {
    namespace fs = std::filesystem;
    cs::require(fs::is_regular_file(o->db), "DB", o->db, "no such run database");
    std::vector<cs::calib::EvalRecord> recs;
    for (auto& r : cs::calib::RunDatabase::load_file(o->db))
      if (r.origin.rfind(o->origin, 0) == 0) recs.push_back(std::move(r));
    if (!o->export_to.empty()) {  // a new file only, written whole to a temporary name and renamed
      const fs::path out = o->export_to;
      cs::require(!fs::exists(out), "--export", o->export_to, "exists: choose a new file");
      cs::require(out.parent_path().empty() || fs::is_directory(out.parent_path()), "--export", o->export_to,
                  "no such directory");
      cs::write_atomically(out, [&](const fs::path& tmp) { cs::calib::RunDatabase::save_file(tmp, recs); });
    }
    if (o->json) {
      nlohmann::json runs = nlohmann::json::array();
      for (const auto& r : recs) {
        nlohmann::json run = {{"id", r.id},
                              {"origin", r.origin},
                              {"iteration", r.iteration},
                              {"experiment_hash", r.experiment_hash},
                              {"experiment", r.experiment},            // (empty in format-1 databases)
                              {"experiment_kind", r.experiment_kind},
                              {"code_version", r.code_version},
                              {"params", r.params},
                              {"seed", r.seed}};
        run.update(cs::calib::result_to_json(r.result));  // status, message, values, not_measurable, wall_seconds
        runs.push_back(std::move(run));
      }
      nlohmann::json j{{"database", o->db}, {"count", recs.size()}, {"runs", runs}};
      j["exported_to"] = o->export_to.empty() ? nlohmann::json(nullptr) : nlohmann::json(o->export_to);
      std::cout << j.dump(2) << std::endl;
      return;
    }
    // A table: the parameters and values that occur, in name order.
    std::set<std::string> pnames, vnames;
    for (const auto& r : recs) {
      for (const auto& [k, v] : r.params) pnames.insert(k);
      for (const auto& [k, v] : r.result.values) vnames.insert(k);
    }
    std::printf("%-4s %-8s %-22s", "id", "exp_hash", "origin");
    for (const auto& k : pnames) std::printf(" %8s", k.c_str());
    std::printf(" %6s %-6s", "seed", "status");
    for (const auto& k : vnames) std::printf(" %12s", k.c_str());
    std::printf(" %9s\n", "wall_s");
    for (const auto& r : recs) {
      std::printf("%-4lld %-8.8s %-22.22s", static_cast<long long>(r.id), r.experiment_hash.c_str(), r.origin.c_str());
      for (const auto& k : pnames) {
        auto it = r.params.find(k);
        if (it == r.params.end()) std::printf(" %8s", "-");
        else std::printf(" %8.4g", it->second);
      }
      std::printf(" %6llu %-6s", static_cast<unsigned long long>(r.seed), cs::calib::status_name(r.result.status));
      for (const auto& k : vnames) {
        auto it = r.result.values.find(k);
        if (it == r.result.values.end()) std::printf(" %12s", r.result.not_measurable.count(k) ? "n/m" : "-");
        else std::printf(" %12.4f", it->second);
      }
      std::printf(" %9.1f\n", r.result.wall_seconds);
    }
    std::fflush(stdout);  // the table first, then the count (stderr is unbuffered)
    std::fprintf(stderr, "%zu runs in %s%s%s\n", recs.size(), o->db.c_str(),
                 o->origin.empty() ? "" : (" with origin " + o->origin + "*").c_str(),
                 o->export_to.empty() ? "" : (", written to " + o->export_to).c_str());
  });
}));
