#include "common/progress.h"

namespace cs {

void Progress::update(const std::string& phase, double sim_time, std::size_t particles, double ke,
                      double fraction, bool force) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (phase != phase_) {
    phase_ = phase;
    phase_start_ = now;
    fraction_start_ = fraction > 0 ? fraction : 0.0;
  }
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - phase_start_).count();
  char left[64] = "?";
  const double t_left = time_left(elapsed, fraction_start_, fraction);
  if (t_left >= 0) std::snprintf(left, sizeof left, "%.0f s", t_left);
  std::fprintf(stderr, "%s[%s] t = %.3f s  particles = %zu  KE = %.4g J  phase %.0f%%  left <= %s\n", label_.c_str(),
               phase.c_str(), sim_time, particles, ke, fraction >= 0 ? 100.0 * fraction : 0.0, left);
}

double Progress::time_left(double elapsed_s, double fraction_at_start, double fraction) {
  const double done_here = fraction - fraction_at_start;
  if (!(fraction <= 1.0) || !(done_here > 1e-3)) return -1;
  return elapsed_s * (1.0 - fraction) / done_here;
}

void Progress::event(const std::string& text) const {
  if (enabled_) std::fprintf(stderr, "%s%s\n", label_.c_str(), text.c_str());
}

}  // namespace cs
