// Tests of `cargoslip rig` as a user runs it: bad input gives a clear error, exit status 2
// and no run folder (complete or partial) left behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/files.h"
#include "test_helpers.h"

namespace fs = std::filesystem;
using cs::test::experiment_text;
using cs::test::replace_once;

namespace {

struct Result {
  int status;
  std::string err, out;
};

fs::path scratch() {
  fs::path d = fs::temp_directory_path() / ("cs-rig-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Result cargoslip(const std::string& args) {
  const fs::path d = scratch();
  const std::string cmd = std::string(CARGOSLIP_BINARY) + " " + args + " >" + (d / "out.txt").string() + " 2>" +
                          (d / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, cs::read_file(d / "err.txt"), cs::read_file(d / "out.txt")};
}

void expect_input_error(const std::string& file_text, const std::string& message_part) {
  const fs::path d = scratch();
  const fs::path file = d / "bad.toml", out = d / "run";
  cs::write_file_atomic(file, file_text);
  fs::remove_all(out);
  Result r = cargoslip("rig " + file.string() + " --mu-s 0.7 --mu-r 0.6 --quiet --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

}  // namespace

TEST(RigCli, MalformedFile) { expect_input_error("schema = 1\nkind = \"rig\n", "malformed TOML"); }

TEST(RigCli, UnknownKey) {
  expect_input_error(replace_once(experiment_text("rig-test"), "skin = 0.0125", "skin = 0.0125\nskinn = 1.0"),
                     "numerics.skinn");
}

TEST(RigCli, RegionOutsideDomain) {
  expect_input_error(replace_once(experiment_text("rig-test"), "region_lo = [-0.25, 0.02, 1.5]",
                                  "region_lo = [-0.75, 0.02, 1.5]"),
                     "outside the domain");
}

TEST(RigCli, InsertionRegionTooSmallForTheRate) {
  expect_input_error(replace_once(experiment_text("rig-test"), "mass_rate = 100.0", "mass_rate = 1000.0"),
                     "too small for the rate");
}

TEST(RigCli, MissingFile) {
  Result r = cargoslip("rig /nonexistent/rig.toml --mu-s 0.7 --mu-r 0.6 --quiet --out " +
                       (scratch() / "never").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/rig.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch() / "never"));
}

TEST(RigCli, NegativeFrictionFlag) {
  Result r = cargoslip("rig " + (cs::test::experiments_dir() / "rig-test.toml").string() +
                       " --mu-s -0.1 --mu-r 0.6 --quiet --out " + (scratch() / "neg").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("materials.particle.friction"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch() / "neg"));
}

TEST(RigCli, InterruptedRunLeavesNoFolder) {
  const fs::path out = scratch() / "interrupted";
  fs::remove_all(out);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string exp = (cs::test::experiments_dir() / "rig-test.toml").string();
    ::execl(CARGOSLIP_BINARY, CARGOSLIP_BINARY, "rig", exp.c_str(), "--mu-s", "0.7", "--mu-r", "0.6", "--quiet",
            "--threads", "1", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the run has started writing (its partial folder exists), then stop it.
  const fs::path partial = out.string() + ".partial";
  for (int k = 0; k < 200 && !fs::exists(partial / "experiment.toml"); ++k) ::usleep(20000);
  EXPECT_TRUE(fs::exists(partial));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(partial));
}

TEST(RigCli, KilledRunWithCheckpointsResumesToTheUninterruptedSummary) {
  const std::string exp = (cs::test::experiments_dir() / "rig-test.toml").string();
  const fs::path out = scratch() / "ckpt", ref = scratch() / "ckpt-ref";
  const fs::path partial = out.string() + ".partial";
  fs::remove_all(out);
  fs::remove_all(partial);
  fs::remove_all(ref);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(CARGOSLIP_BINARY, CARGOSLIP_BINARY, "rig", exp.c_str(), "--mu-s", "0.7", "--mu-r", "0.6", "--quiet",
            "--threads", "1", "--no-snapshots", "--checkpoint-every", "0", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int k = 0; k < 500 && !fs::exists(partial / "checkpoint.h5"); ++k) ::usleep(10000);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 1) << "the run ended before the stop";
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(partial / "checkpoint.h5"));  // kept for --resume

  // Resuming with other options is refused and leaves the checkpoint alone.
  Result other = cargoslip("rig " + exp + " --mu-s 0.5 --mu-r 0.6 --quiet --threads 1 --no-snapshots --resume --out " +
                           out.string());
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("other inputs"), std::string::npos) << other.err;
  EXPECT_TRUE(fs::exists(partial / "checkpoint.h5"));

  Result resumed = cargoslip("rig " + exp + " --mu-s 0.7 --mu-r 0.6 --quiet --threads 1 --no-snapshots --resume --json --out " +
                             out.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  Result plain = cargoslip("rig " + exp + " --mu-s 0.7 --mu-r 0.6 --quiet --threads 1 --no-snapshots --json --out " +
                           ref.string());
  ASSERT_EQ(plain.status, 0) << plain.err;
  const auto a = nlohmann::json::parse(resumed.out), b = nlohmann::json::parse(plain.out);
  EXPECT_EQ(a.at("checkpoints").at("resumes"), 1);
  for (const char* k : {"angles", "settled_angles", "middle_mass_kg", "discharge_time_s", "accounting", "gate_open_time_s"})
    EXPECT_EQ(a.at(k), b.at(k)) << k;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(partial));
  fs::remove_all(out);
  fs::remove_all(ref);
}

TEST(RigCli, BadCheckpointOptionsAreErrors) {
  const std::string exp = (cs::test::experiments_dir() / "rig-test.toml").string();
  const fs::path out = scratch() / "no-ckpt";
  fs::remove_all(out);
  Result r = cargoslip("rig " + exp + " --mu-s 0.7 --mu-r 0.6 --quiet --resume --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no checkpoint"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  Result n = cargoslip("rig " + exp + " --mu-s 0.7 --mu-r 0.6 --quiet --checkpoint-every -1 --out " + out.string());
  EXPECT_EQ(n.status, 2);
  EXPECT_NE(n.err.find("--checkpoint-every"), std::string::npos) << n.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}
