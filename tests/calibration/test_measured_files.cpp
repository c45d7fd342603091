// cargoslip calibration tests: the project's measured files: each names an experiment that exists,
// and the experiment path written for a file inverts the rule that reads it.
#include <gtest/gtest.h>

#include <filesystem>

#include "calibration/measured.h"
#include "calibration/evaluator.h"
#include "common/version.h"

using namespace cs::calib;

// A measured file names its experiment relative to its own folder, so `cargoslip calibrate FILE`
// without --experiment finds it from any working directory: every measured file in the project.
TEST(MeasuredFiles, EachNamesAnExperimentThatExists) {
  const std::filesystem::path dir = std::filesystem::path(CARGOSLIP_SOURCE_DIR) / "experiments" / "measured";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    const MeasuredAngles m = read_measured(e.path());
    if (is_analytic_experiment(m.experiment)) continue;
    EXPECT_TRUE(std::filesystem::is_regular_file(m.experiment_path))
        << e.path() << ": experiment = " << m.experiment << " resolves to " << m.experiment_path;
  }
  EXPECT_GE(files, 3u);
}

// grid --write-measured writes the experiment the way parse_measured resolves it: written for a
// file anywhere, read back from that file, it names the same experiment. Synthetic names stay as
// they are; a file whose name only starts with "synthetic" is a file like any other.
TEST(MeasuredFiles, ExperimentRelativeToInvertsTheResolvingRule) {
  namespace fs = std::filesystem;
  const fs::path cwd = fs::current_path();
  const std::string angles =
      "[angles]\nalpha1 = { deg = 40, uncertainty_deg = 1 }\nalpha2 = { deg = 40, uncertainty_deg = 1 }\n"
      "beta1 = { deg = 30, uncertainty_deg = 1 }\nbeta2 = { deg = 31, uncertainty_deg = 1 }\n";
  for (const char* experiment : {"experiments/rig.toml", "synthetic-rig.toml", "../up/rig.toml"})
    for (const fs::path& file : {fs::path("m.toml"), fs::path("a/b/m.toml"), fs::path("../c/m.toml"), cwd / "d" / "m.toml"}) {
      const std::string written = experiment_relative_to(experiment, file);
      EXPECT_FALSE(fs::path(written).is_absolute()) << written;
      const MeasuredAngles m = parse_measured("experiment = \"" + written + "\"\n" + angles, file);
      EXPECT_EQ(fs::absolute(m.experiment_path).lexically_normal(), fs::absolute(experiment).lexically_normal())
          << experiment << " written for " << file << " as " << written;
    }
  EXPECT_EQ(experiment_relative_to("experiments/rig.toml", "experiments/measured/x.toml"), "../rig.toml");
  for (const std::string& kept : {std::string("synthetic"), std::string("synthetic:noise=0.5"), (cwd / "rig.toml").string()})
    EXPECT_EQ(experiment_relative_to(kept, "a/m.toml"), kept);
  EXPECT_TRUE(is_synthetic_experiment("synthetic:noise=0.5"));
  EXPECT_FALSE(is_synthetic_experiment("synthetic-rig.toml"));
}
