// cargoslip calibration tests: `cargoslip runs DB` lists what a run database holds (as JSON with
// --json), filters by origin, exports what it lists to a new database, and refuses a missing file
// (or an export over an existing one) with a clear error and exit status 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/cli_run.h"
#include "calibration/measured.h"
#include "calibration/run_database.h"

using namespace cs::calib;
namespace fs = std::filesystem;

namespace {

using Output = cs::test::CliResult;
Output run_cli(const std::string& args) { return cs::test::run_cargoslip(args, true); }

EvalRecord record(const std::string& origin, double mu_s, std::uint64_t seed, bool ok) {
  EvalRecord r;
  r.experiment_hash = "5ac1057828ee8f7a";
  r.code_version = "test";
  r.origin = origin;
  r.params = {{"mu_s", mu_s}, {"mu_r", 0.6}};
  r.seed = seed;
  r.result.status = ok ? EvalResult::Status::ok : EvalResult::Status::failed;
  r.result.values = {{"alpha1", 41.5}, {"beta1", 38.25}};
  if (!ok) {
    r.result.values.erase("alpha1");
    r.result.not_measurable["alpha1"] = "middle chamber: no shear surface";
    r.result.message = "not measurable: alpha1";
  }
  r.result.wall_seconds = 1700;
  return r;
}

}  // namespace

TEST(RunsCli, ListsTheDatabaseAsJsonAndFiltersByOrigin) {
  const fs::path dir = fs::temp_directory_path() / ("cs_runs_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db = dir / "runs.h5";
  {
    RunDatabase d(db);
    d.append(record("calibrate:abc", 0.7, 101, true));
    d.append(record("grid", 0.1, 1, false));
    d.append(record("calibrate:abc", 0.5, 102, true));
  }
  const Output all = run_cli("runs " + db.string() + " --json");
  ASSERT_EQ(all.status, 0) << all.out;
  const auto j = nlohmann::json::parse(all.out);
  ASSERT_EQ(j.at("count"), 3);
  const auto& r1 = j.at("runs").at(1);
  EXPECT_EQ(r1.at("origin"), "grid");
  EXPECT_EQ(r1.at("status"), "failed");
  EXPECT_EQ(r1.at("not_measurable").at("alpha1"), "middle chamber: no shear surface");
  EXPECT_FALSE(r1.at("values").contains("alpha1"));
  EXPECT_DOUBLE_EQ(j.at("runs").at(0).at("values").at("alpha1").get<double>(), 41.5);
  EXPECT_DOUBLE_EQ(j.at("runs").at(2).at("params").at("mu_s").get<double>(), 0.5);
  EXPECT_EQ(j.at("runs").at(2).at("seed"), 102);

  const Output cal = run_cli("runs " + db.string() + " --origin calibrate: --json");
  ASSERT_EQ(cal.status, 0) << cal.out;
  EXPECT_EQ(nlohmann::json::parse(cal.out).at("count"), 2);

  // --export: the listed runs in a new database, and never over an existing file
  const fs::path own = dir / "own.h5";
  const Output ex = run_cli("runs " + db.string() + " --origin calibrate: --export " + own.string() + " --json");
  ASSERT_EQ(ex.status, 0) << ex.out;
  EXPECT_EQ(nlohmann::json::parse(ex.out).at("exported_to"), own.string());
  const auto back = RunDatabase::load_file(own);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].origin, "calibrate:abc");
  EXPECT_DOUBLE_EQ(back[1].params.at("mu_s"), 0.5);
  EXPECT_EQ(back[1].seed, 102u);
  EXPECT_DOUBLE_EQ(back[1].result.values.at("beta1"), 38.25);
  const auto size = fs::file_size(own);
  const Output again = run_cli("runs " + db.string() + " --export " + own.string());
  EXPECT_EQ(again.status, 2) << again.out;
  EXPECT_NE(again.out.find("--export = " + own.string()), std::string::npos) << again.out;
  EXPECT_EQ(fs::file_size(own), size);
  EXPECT_EQ(RunDatabase::load_file(own).size(), 2u);

  const Output table = run_cli("runs " + db.string());
  ASSERT_EQ(table.status, 0) << table.out;
  EXPECT_NE(table.out.find("n/m"), std::string::npos) << table.out;  // the grid run's alpha1
  EXPECT_NE(table.out.find("3 runs in"), std::string::npos) << table.out;
  fs::remove_all(dir);
}

TEST(RunsCli, CalibrateFromAMissingDatabaseIsAnErrorNamingIt) {
  const fs::path dir = fs::temp_directory_path() / ("cs_calib_fromdb_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Output o = run_cli("calibrate " + std::string(CARGOSLIP_SOURCE_DIR) +
                           "/experiments/measured/synthetic-demo.toml --from-database --db " + (dir / "none.h5").string() +
                           " --out " + (dir / "out").string());
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("--db = " + (dir / "none.h5").string()), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(dir));  // no database, lock or output folder made
}

TEST(RunsCli, AMissingDatabaseIsAnErrorNamingIt) {
  const Output o = run_cli("runs /nonexistent/runs.h5");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("DB = /nonexistent/runs.h5"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists("/nonexistent/runs.h5"));
}

// `cargoslip grid --point ... --write-measured FILE` writes a file `calibrate` can read, or none:
// a run without all four angles (this tiny rig's, at this seed) is an error naming the angle.
TEST(GridCli, WriteMeasuredRefusesARunWithoutAllFourAngles) {
  const fs::path dir = fs::temp_directory_path() / ("cs_write_measured_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string rig = std::string(CARGOSLIP_SOURCE_DIR) + "/experiments/rig-test.toml";
  const fs::path file = dir / "targets" / "m.toml";
  const Output r = run_cli("grid '" + rig + "' --point mu_s=0.7,mu_r=0.6 --seed 5 --progress-every 0 --db '" +
                           (dir / "db.h5").string() + "' --write-measured '" + file.string() + "'");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("alpha1 is not measurable"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(file));
  fs::remove_all(dir);
}

// `cargoslip grid --from-database` runs nothing and writes what the database holds: a grid
// that spans days, looked at on the way. The points not yet run are "missing" in grid.csv and
// listed in the JSON; the best match says it is over part of the grid; a missing database is
// an error (exit 2) that creates nothing.
TEST(GridCli, FromDatabaseRunsNothingAndListsTheMissingPoints) {
  const fs::path dir = fs::temp_directory_path() / ("cs_grid_from_db_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "db.h5").string();
  const std::string measured = std::string(CARGOSLIP_SOURCE_DIR) + "/experiments/measured/synthetic-demo.toml";
  // the first two points of a 3x3 grid, run as single points of it
  for (const char* p : {"mu_s=0.2,mu_r=0.2", "mu_s=0.2,mu_r=0.5"}) {
    const Output w = run_cli(std::string("grid synthetic --point ") + p + " --seed 1 --db '" + db +
                             "' --write-measured '" + (dir / "m.toml").string() + "'");
    ASSERT_EQ(w.status, 0) << w.out;
  }
  const std::string base = "grid synthetic --values 0.2,0.5,0.8 --seed 1 --db '" + db + "' --measured '" + measured + "'";
  const Output r = run_cli(base + " --from-database --json --out '" + (dir / "part").string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["points"].get<int>(), 9);
  EXPECT_EQ(j["points_run"].get<int>(), 2);
  EXPECT_EQ(j["new_evaluations"].get<int>(), 0);
  EXPECT_FALSE(j["complete"].get<bool>());
  EXPECT_EQ(j["missing"].size(), 7u);
  EXPECT_NE(j["best_match"]["note"].get<std::string>().find("INCOMPLETE: best of the 2 of 9 points"), std::string::npos);
  const double best_mu_s = j["best_match"]["mu_s"].get<double>();
  EXPECT_EQ(best_mu_s, 0.2);  // (only mu_s = 0.2 has been run)
  std::ifstream csv(dir / "part" / "grid.csv");
  std::string line;
  int rows = 0, missing = 0;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    ++rows;
    if (line.find(",missing,") != std::string::npos) ++missing;
  }
  EXPECT_EQ(rows, 9);
  EXPECT_EQ(missing, 7);
  // the database is unchanged: still the two runs
  const Output l = run_cli("runs '" + db + "' --json");
  ASSERT_EQ(l.status, 0) << l.out;
  EXPECT_EQ(nlohmann::json::parse(l.out.substr(l.out.find('{')))["runs"].size(), 2u);
  // no database: exit 2, nothing made
  const Output bad = run_cli("grid synthetic --from-database --db '" + (dir / "none.h5").string() + "' --out '" +
                             (dir / "none-out").string() + "'");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("none.h5: no such run database"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(dir / "none.h5"));
  EXPECT_FALSE(fs::exists(dir / "none-out"));
  fs::remove_all(dir);
}
