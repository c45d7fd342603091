// cargoslip calibrate with several measured files (issue 33, acceptance 4): bad input is a message
// naming the field and the value and exit status 2, before any database or output folder is made;
// a joint calibration of the synthetic rig and tilting box writes its targets' chi2 shares.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <vector>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/cli_run.h"

namespace {
namespace fs = std::filesystem;
using CmdResult = cs::test::CliResult;
CmdResult run(const std::string& args) { return cs::test::run_cargoslip(args, true); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cs_cli_joint_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The source's file with one line replaced (the line must be there).
std::string replaced(const fs::path& src, const std::string& from, const std::string& to) {
  std::string s = read(src);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

const fs::path kSource = CARGOSLIP_SOURCE_DIR;
const std::string kTiltTargets = "[targets]\nslide_deg = { deg = 47, uncertainty_deg = 0.5 }\n";

// Runs `calibrate ARGS` in `dir` (database and output inside it): exit 2, the message has every
// needle, and nothing but the inputs is left in dir.
void expect_refused(const fs::path& dir, const std::string& args, const std::vector<std::string>& needles) {
  std::set<fs::path> before;
  for (auto& e : fs::directory_iterator(dir)) before.insert(e.path());
  const CmdResult r = run("calibrate " + args + " --db " + (dir / "runs.h5").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
  for (auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << n << "\n" << r.out;
  std::set<fs::path> after;
  for (auto& e : fs::directory_iterator(dir)) after.insert(e.path());
  EXPECT_EQ(before, after) << args;
}

}  // namespace

TEST(CalibrateJointCli, UnknownExperimentKindIsRefusedNamingTheFileAndTheKind) {
  const fs::path dir = fresh_dir("kind");
  const std::string hold = (kSource / "experiments" / "hold-test.toml").string();
  write(dir / "hold.toml", "experiment = \"" + hold + "\"\n" + kTiltTargets);
  expect_refused(dir, (dir / "hold.toml").string(),
                 {"measured file = " + (dir / "hold.toml").string(), "experiment = " + hold, "kind = \"hold\""});
  fs::remove_all(dir);
}

TEST(CalibrateJointCli, SameTargetOfTheSameExperimentInTwoFilesIsRefusedNamingBoth) {
  const fs::path dir = fresh_dir("dup");
  const std::string demo = (kSource / "experiments" / "measured" / "synthetic-demo.toml").string();
  write(dir / "copy.toml", read(demo));
  expect_refused(dir, demo + " " + (dir / "copy.toml").string(),
                 {"measured files = " + demo + " and " + (dir / "copy.toml").string(),
                  "both give target alpha1 of experiment = synthetic"});
  fs::remove_all(dir);
}

// The tilting box's file itself: a tilt rate of zero, and a tilt that stops under the top of the
// slide angle's search range (slide.search_range_deg), each refused naming the key and its value.
TEST(CalibrateJointCli, TiltRateOfZeroAndATiltRangeUnderTheSearchRangeAreRefused) {
  const fs::path dir = fresh_dir("tilt");
  const fs::path box = kSource / "experiments" / "tilt-box-test.toml";
  write(dir / "rate0.toml", replaced(box, "rate_deg_s = 3.0", "rate_deg_s = 0.0"));
  write(dir / "low.toml", replaced(box, "max_tilt_deg = 75.0", "max_tilt_deg = 40.0"));
  write(dir / "m-rate0.toml", "experiment = \"rate0.toml\"\n" + kTiltTargets);
  write(dir / "m-low.toml", "experiment = \"low.toml\"\n" + kTiltTargets);
  const std::string rig = (kSource / "experiments" / "measured" / "synthetic-demo.toml").string();
  expect_refused(dir, rig + " " + (dir / "m-rate0.toml").string(), {"tilt.rate_deg_s = 0: must be positive"});
  expect_refused(dir, rig + " " + (dir / "m-low.toml").string(),
                 {"tilt.max_tilt_deg = 40: is under the slide angle's search range",
                  "slide.search_range_deg = [0, 75]"});
  fs::remove_all(dir);
}

TEST(CalibrateJointCli, ExperimentFlagWithSeveralFilesIsRefused) {
  const fs::path dir = fresh_dir("flag");
  const fs::path m = kSource / "experiments" / "measured";
  expect_refused(dir,
                 (m / "synthetic-demo.toml").string() + " " + (m / "synthetic-tilt-demo.toml").string() +
                     " --experiment synthetic",
                 {"--experiment = synthetic: replaces the experiment of one measured file"});
  fs::remove_all(dir);
}

// The demo pair end to end: calibration.json lists both experiments and each target's share of
// the final chi2, chi2_contributions.csv the same; the run database holds both kinds.
TEST(CalibrateJointCli, JointDemoWritesEachTargetsContribution) {
  const fs::path dir = fresh_dir("demo");
  const fs::path m = kSource / "experiments" / "measured";
  const CmdResult r = run("calibrate " + (m / "synthetic-demo.toml").string() + " " +
                          (m / "synthetic-tilt-demo.toml").string() +
                          " --targets alpha1,alpha2,beta1,beta2,slide_deg --budget 40 --verify 2 --json --db " +
                          (dir / "runs.h5").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(read(dir / "out" / "calibration.json"));
  ASSERT_EQ(j["experiments"].size(), 2u);
  EXPECT_EQ(j["experiments"][1]["kind"], "tilt_box");
  ASSERT_EQ(j["chi2_contributions"].size(), 5u);
  EXPECT_EQ(j["chi2_contributions"][4]["target"], "slide_deg");
  EXPECT_EQ(j["chi2_contributions"][4]["experiment"], "synthetic-tilt");
  const std::string csv = read(dir / "out" / "chi2_contributions.csv");
  EXPECT_EQ(csv.rfind("experiment,target,measured,fitted,sigma,contribution\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nsynthetic-tilt,slide_deg,"), std::string::npos) << csv;
  const CmdResult runs = run("runs " + (dir / "runs.h5").string() + " --json");
  ASSERT_EQ(runs.status, 0) << runs.out;
  const auto rj = nlohmann::json::parse(runs.out);
  std::set<std::string> kinds;
  for (auto& x : rj["runs"]) kinds.insert(x["experiment_kind"].get<std::string>());
  EXPECT_EQ(kinds, (std::set<std::string>{"rig", "tilt_box"}));
  fs::remove_all(dir);
}
