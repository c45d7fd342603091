// cargoslip liggghts: reading a finished LIGGGHTS run back from its log: the CS_* markers the
// deck printed (phase starts and ends with their reasons and steps, the step at which the
// charge was in, the bottom-chamber count at each check) and the "Loop time" lines (wall time
// and particle-steps per run), plus the first ERROR line of a failed run.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cs::liggghts {

struct LogPhase {
  std::string name, end_reason;
  std::int64_t start_step = -1, end_step = -1, charge_in_step = -1;
  double loop_seconds = 0, particle_steps = 0;  // summed over the phase's runs
  std::vector<std::pair<std::int64_t, std::int64_t>> checks;  // (step, particles below the middle floor)
};

struct RunLog {
  std::string version;  // "LIGGGHTS-PUBLIC 3.8.0, ..." from the first line
  std::vector<LogPhase> phases;
  bool done = false;     // CS_DONE seen
  std::string error;     // the first ERROR line, if any
  double loop_seconds = 0, particle_steps = 0;
  int procs = 0;
  std::int64_t inserted = -1;  // particles the feed inserted (CS_INSERTED)
};

RunLog parse_run_log(const std::filesystem::path& log);
/// The "<tag> <step> [value]" lines of a log's text, in order (value NaN where there is none): the
/// markers a deck prints beyond the ones RunLog keeps (CS_SPOUT, CS_POUR, CS_STRUCK, ...).
std::vector<std::pair<std::int64_t, double>> log_markers(const std::string& text, const std::string& tag);
RunLog parse_run_log_text(const std::string& text);

}  // namespace cs::liggghts
