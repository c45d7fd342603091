// cargoslip tests: run the cargoslip binary (CARGOSLIP_BINARY, set for every test executable) through
// the shell and collect what it printed and its exit status. Shared by the tests that check a
// command end to end (JSON contracts, error messages, exit codes).
#pragma once
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace cs::test {

struct CliResult {
  int status = -1;  // the exit status (-1: it did not start, or did not exit normally)
  std::string out;  // stdout, with stderr when merged
};

/// `cargoslip ARGS` (split as the shell splits them); stderr merged into `out`, or discarded.
inline CliResult run_cargoslip(const std::string& args, bool merge_stderr) {
  CliResult r;
  const std::string cmd =
      std::string("'") + CARGOSLIP_BINARY + "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace cs::test
