// cargoslip: the command-line entry point. Subcommands live in cmd_*.cpp.
// Exit status: 0 success, 2 bad input (cs::InputError), 1 any other failure.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "cli/command.h"
#include "common/error.h"
#include "common/version.h"

int main(int argc, char** argv) {
  // OpenMP threads that spin long while they wait starve everything else on a shared workstation
  // (and each other when a machine is oversubscribed), while threads that sleep at once pay a
  // futex wake-up at every parallel region (a third of the 2-thread speed on a quiet machine).
  // Unless the user chose a policy, spin briefly (about 10 us) and then sleep. libgomp reads the
  // variables at start-up, so set them and start again.
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("GOMP_SPINCOUNT", "10000", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then go on as we are
  }
  CLI::App app{"cargoslip: DEM calibration of iron ore and cargo-slip prediction for bulk carriers"};
  app.set_version_flag("--version", std::string("cargoslip ") + cs::version());
  app.require_subcommand(1);
  auto regs = cs::cli::CommandRegistry::all();
  std::stable_sort(regs.begin(), regs.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (auto& [order, reg] : regs) reg(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cs::InputError& e) {
    std::fprintf(stderr, "cargoslip: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cargoslip: failure: %s\n", e.what());
    return 1;
  }
  return 0;
}
