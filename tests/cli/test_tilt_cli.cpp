// `cargoslip tilt` from the command line (issue 33): bad input (a tilt rate of zero or below, a tilt
// range under the slide angle's search range, an unknown key) gives a message naming the field and
// the value and exit status 2, with nothing written; `--json` prints one JSON object with the
// contract's keys, and the run folder holds summary.json, the time series, the surface profile and
// the HDF5 snapshots.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/version.h"
#include "tests/cli_run.h"

namespace {
namespace fs = std::filesystem;

const fs::path kTest = fs::path(cs::source_dir()) / "experiments" / "tilt-box-test.toml";

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("cargoslip-tilt-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
// The test file with one edit, written to a temporary file.
fs::path edited(const std::string& name, const std::string& from, const std::string& to) {
  std::string s = read(kTest);
  const auto k = s.find(from);
  if (k == std::string::npos) throw std::logic_error("test edit: '" + from + "' not found");
  s.replace(k, from.size(), to);
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << s;
  return p;
}
// `cargoslip tilt FILE --out DIR`: exit status 2, the message, and no folder written.
void expect_refused(const fs::path& file, const std::string& message) {
  const fs::path out = temp_dir() / (file.stem().string() + "-run");
  const cs::test::CliResult r = cs::test::run_cargoslip("tilt " + file.string() + " --out " + out.string(), true);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(message), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(TiltCli, TiltRateOfZeroIsRefusedAndWritesNothing) {
  expect_refused(edited("rate0.toml", "rate_deg_s = 3.0", "rate_deg_s = 0"), "tilt.rate_deg_s = 0: must be positive");
  expect_refused(edited("rateneg.toml", "rate_deg_s = 3.0", "rate_deg_s = -1.5"),
                 "tilt.rate_deg_s = -1.5: must be positive");
}

TEST(TiltCli, TiltRangeUnderTheSearchRangeIsRefusedAndWritesNothing) {
  expect_refused(edited("range.toml", "max_tilt_deg = 75.0", "max_tilt_deg = 45.0"),
                 "tilt.max_tilt_deg = 45: is under the slide angle's search range (slide.search_range_deg = [0, 75])");
}

TEST(TiltCli, UnknownKeyIsRefusedAndWritesNothing) {
  expect_refused(edited("key.toml", "[tilt]\n", "[tilt]\nwobble = 1\n"), "tilt.wobble = 1: unknown key");
}

TEST(TiltCli, JsonHasTheContractKeysAndTheFolderItsFiles) {
  // The test box with a short tilt (to 10 deg) keeps this cheap.
  std::string s = read(kTest);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"max_time = 25.2", "max_time = 3.5"},
                                 {"max_tilt_deg = 75.0", "max_tilt_deg = 10.0"},
                                 {"search_range_deg = [0.0, 75.0]", "search_range_deg = [0.0, 10.0]"},
                                 {"snapshot_interval = 2.0", "snapshot_interval = 1.0"}})
    s.replace(s.find(from), from.size(), to);
  const fs::path file = temp_dir() / "short.toml", out = temp_dir() / "short-run";
  std::ofstream(file) << s;
  const cs::test::CliResult r = cs::test::run_cargoslip(
      "tilt " + file.string() + " --mu-s 0.7 --mu-r 0.6 --seed 2 --threads 1 --no-plots --json --out " + out.string(),
      false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"slide_angle_deg", "slide_angle_sensitivity", "kinetic_energy_at_tilt_start_J", "particles",
                        "particle_steps", "wall_seconds", "slide_rule", "rule_free", "status", "checkpoints"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_GT(j["particles"].get<int>(), 400);
  EXPECT_EQ(j["seed"].get<int>(), 2);
  for (const char* f : {"summary.json", "timeseries.csv", "surface_profile.csv", "final.h5", "snapshots.h5",
                        "snapshots.xdmf", "experiment.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  fs::remove_all(temp_dir());
}

}  // namespace

// `--engine liggghts` (issue 33): what it cannot do is refused before anything is written (so this
// needs no LIGGGHTS installed): checkpoints, an unknown engine, an unknown --samples, --np below 1.
TEST(TiltCli, LiggghtsEngineRefusesWhatItCannotDoAndWritesNothing) {
  const fs::path out = temp_dir() / "liggghts-refused";
  auto refused = [&](const std::string& flags, const std::string& message) {
    const cs::test::CliResult r =
        cs::test::run_cargoslip("tilt " + kTest.string() + " --out " + out.string() + " " + flags, true);
    EXPECT_EQ(r.status, 2) << flags << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << flags << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << flags;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << flags;
  };
  refused("--engine liggghts --checkpoint-every 60",
          "--engine = liggghts: checkpoints (--checkpoint-every, --resume) are for our engine only");
  refused("--engine nope", "--engine = nope: unknown engine (known: cargoslip, liggghts)");
  refused("--engine liggghts --samples roll", "--samples = roll: known: all, tilt");
  refused("--engine liggghts --np 0", "--np = 0: must be >= 1");
}
