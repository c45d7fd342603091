// cargoslip liggghts: locating and launching mpirun + liggghts (see tools.h).
#include "liggghts/tools.h"

#include <signal.h>
#include <sys/prctl.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "experiment/sequence.h"

extern char** environ;

namespace cs::liggghts {
namespace fs = std::filesystem;

fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    fs::path p = fs::path(dir) / name;
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

Tools find_tools() {
  Tools t;
  t.liggghts = find_on_path("liggghts");
  if (t.liggghts.empty())
    throw InputError(
        "engine = liggghts: `liggghts` not found on PATH (install LIGGGHTS 3.8: Debian package liggghts, "
        "`apt-get install liggghts`)");
  t.mpirun = find_on_path("mpirun");
  if (t.mpirun.empty())
    throw InputError(
        "engine = liggghts: `mpirun` not found on PATH (install the MPI launcher: Debian package openmpi-bin, "
        "`apt-get install openmpi-bin`)");
  return t;
}

std::string tail_of_file(const fs::path& path, std::size_t lines) {
  std::ifstream in(path);
  if (!in) return "";
  std::deque<std::string> q;
  std::string l;
  while (std::getline(in, l)) {
    q.push_back(l);
    if (q.size() > lines) q.pop_front();
  }
  std::string out;
  for (auto& s : q) out += s + "\n";
  return out;
}

static bool is_mpi_variable(const char* kv) {
  static const char* prefixes[] = {"OMPI_", "PMIX_", "PMI_", "OPAL_", "ORTE_", "PRTE_", "HYDRA_", "MPI_LOCAL"};
  for (const char* p : prefixes)
    if (std::strncmp(kv, p, std::strlen(p)) == 0) return true;
  return false;
}

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& output_file) {
  // Build the child's environment before fork (no allocation after it).
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e)
    if (!is_mpi_variable(*e)) env.emplace_back(*e);
  env.emplace_back("OMPI_ALLOW_RUN_AS_ROOT=1");
  env.emplace_back("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1");
  env.emplace_back("OMPI_MCA_rmaps_base_oversubscribe=1");
  env.emplace_back("OMPI_MCA_mpi_yield_when_idle=1");  // oversubscribed ranks yield instead of spinning
  env.emplace_back("PRTE_MCA_rmaps_default_mapping_policy=:oversubscribe");
  std::vector<char*> envp, args;
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& s : argv_copy) args.push_back(s.data());
  args.push_back(nullptr);
  const std::string out = fs::absolute(output_file).string(), dir = cwd.string();

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("liggghts: fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // Its own process group (so an interrupt can stop mpirun and its ranks together), and a
    // SIGTERM if cargoslip itself dies.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::execve(args[0], args.data(), envp.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // as the child does (whichever runs first)
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) throw std::runtime_error("liggghts: waitpid failed");
    if (experiment::stop_requested()) {
      // Ctrl-C / SIGTERM on cargoslip: stop mpirun and its ranks, then report the interruption.
      ::kill(-pid, SIGTERM);
      for (int k = 0; k < 50 && ::waitpid(pid, &status, WNOHANG) == 0; ++k) ::usleep(100000);
      if (::waitpid(pid, &status, WNOHANG) == 0) {
        ::kill(-pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
      throw std::runtime_error("interrupted: LIGGGHTS (mpirun process group " + std::to_string(pid) + ") stopped");
    }
    ::usleep(50000);
  }
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.output_tail = tail_of_file(output_file);
  return r;
}

ProcessResult run_liggghts(const Tools& t, int np, const fs::path& deck, const fs::path& log_file,
                           const fs::path& output_file) {
  require(np >= 1, "np", np, "must be >= 1");
  return run_process({t.mpirun.string(), "-np", std::to_string(np), t.liggghts.string(), "-in",
                      deck.filename().string(), "-log", fs::absolute(log_file).string()},
                     deck.parent_path(), output_file);
}

}  // namespace cs::liggghts
