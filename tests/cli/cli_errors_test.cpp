// The command line turns bad input into a clear message naming the value and a non-zero exit
// (issue 2, acceptance 11).
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/cli_run.h"

namespace {
using CmdResult = cs::test::CliResult;
CmdResult run(const std::string& args) { return cs::test::run_cargoslip(args, true); }
}  // namespace

TEST(CliErrors, BadMaterialValuesAndTimeStep) {
  struct Case {
    const char* args;
    const char* expect;
  } cases[] = {{"demo --youngs -1e7", "youngs_modulus = -1e+07"},
               {"demo --poisson 0.6", "poisson_ratio = 0.6"},
               {"demo --poisson -0.1", "poisson_ratio = -0.1"},
               {"demo --restitution 0", "restitution = 0"},
               {"demo --restitution 1.5", "restitution = 1.5"},
               {"demo --friction -0.2", "friction = -0.2"},
               {"demo --dt 0.002", "dt = 0.002"},
               {"demo --stl /nonexistent/floor.stl", "/nonexistent/floor.stl"}};
  for (const auto& c : cases) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(CliErrors, GoodDemoSucceedsAndReportsRestitution) {
  const CmdResult r = run("demo --json --restitution 0.5");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["restitution_measured"].get<double>(), 0.5, 0.01) << r.out;
  EXPECT_NEAR(j["resting_overlap_m"].get<double>() / j["hertz_overlap_m"].get<double>(), 1.0, 0.01) << r.out;
}

TEST(CliErrors, HelpListsTheSubcommands) {
  const CmdResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"bench", "demo"}) EXPECT_NE(r.out.find(s), std::string::npos) << s;
}
