// cargoslip liggghts: the LIGGGHTS log reader (see run_log.h).
#include "liggghts/run_log.h"

#include <fstream>
#include <limits>
#include <sstream>

#include "common/files.h"

namespace cs::liggghts {

RunLog parse_run_log_text(const std::string& text) {
  RunLog r;
  std::istringstream in(text);
  std::string line;
  LogPhase* cur = nullptr;
  while (std::getline(in, line)) {
    if (r.version.empty() && line.rfind("LIGGGHTS (Version ", 0) == 0) {
      r.version = line.substr(18);
      if (!r.version.empty() && r.version.back() == ')') r.version.pop_back();
      continue;
    }
    if (r.error.empty() && line.find("ERROR") != std::string::npos) {
      r.error = line;
      continue;
    }
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "CS_PHASE_START") {
      r.phases.emplace_back();
      cur = &r.phases.back();
      ls >> cur->name >> cur->start_step;
    } else if (tag == "CS_CHARGE_IN" && cur) {
      std::string n;
      ls >> n >> cur->charge_in_step;
    } else if (tag == "CS_CHECK" && cur) {
      std::string n;
      std::int64_t s = 0, nb = 0;
      if (ls >> n >> s >> nb) cur->checks.emplace_back(s, nb);
    } else if (tag == "CS_PHASE_END" && cur) {
      std::string n;
      ls >> n >> cur->end_reason >> cur->end_step;
    } else if (tag == "CS_INSERTED") {
      double n = -1;
      if (ls >> n) r.inserted = static_cast<std::int64_t>(n + 0.5);
    } else if (tag == "CS_DONE") {
      r.done = true;
    } else if (tag == "Loop") {
      // Loop time of T on P procs for N steps with M atoms
      std::string w;
      double t = 0;
      int p = 0;
      std::int64_t n = 0, m = 0;
      std::istringstream ws(line);
      ws >> w >> w >> w >> t >> w >> p >> w >> w >> n >> w >> w >> m;
      if (ws) {
        r.procs = p;
        r.loop_seconds += t;
        r.particle_steps += double(n) * double(m);
        if (cur) {
          cur->loop_seconds += t;
          cur->particle_steps += double(n) * double(m);
        }
      }
    }
  }
  return r;
}

RunLog parse_run_log(const std::filesystem::path& log) { return parse_run_log_text(read_file(log, "LIGGGHTS log")); }

std::vector<std::pair<std::int64_t, double>> log_markers(const std::string& text, const std::string& tag) {
  std::vector<std::pair<std::int64_t, double>> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind(tag + " ", 0) != 0) continue;
    std::istringstream ls(l.substr(tag.size()));
    std::int64_t s = 0;
    double x = std::numeric_limits<double>::quiet_NaN();
    if (ls >> s) {
      ls >> x;
      v.emplace_back(s, x);
    }
  }
  return v;
}

}  // namespace cs::liggghts
