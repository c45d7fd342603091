// cargoslip experiment: what the benchmarks share (see bench_common.h).
#include "experiment/bench_common.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <vector>
#include <unistd.h>

#include "common/files.h"

namespace cs::experiment {

dem::MaterialTable ore_and_walls() {
  dem::MaterialTable mats;
  dem::Material ore;
  ore.name = "ore";
  ore.friction = 0.7;
  ore.rolling_friction = 0.6;
  mats.add(ore);
  dem::Material wall = ore;
  wall.name = "wall";
  mats.add(wall);
  mats.set_pair(0, 1, 0.3, 0.3, 0.6);
  return mats;
}

double cpu_seconds_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double resident_bytes_now() {
  double resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    long size_pages = 0, resident_pages = 0;
    if (std::fscanf(f, "%ld %ld", &size_pages, &resident_pages) == 2)
      resident = static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE));
    std::fclose(f);
  }
  return resident;
}

void write_liggghts_data(const std::string& path, const dem::Simulation& sim, const dem::Vec3& lo,
                         const dem::Vec3& hi, const std::string& title) {
  const auto& p = sim.particles();
  std::string out = title + "\n\n" + std::to_string(p.size()) + " atoms\n2 atom types\n\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\nAtoms\n\n", lo.x(), hi.x(),
                lo.y(), hi.y(), lo.z(), hi.z());
  out += buf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu 1 %.17g 4800 %.17g %.17g %.17g\n", i + 1, 2 * p.radius[i], p.x[i].x(),
                  p.x[i].y(), p.x[i].z());
    out += buf;
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p.v[i].x(), p.v[i].y(),
                  p.v[i].z(), p.omega[i].x(), p.omega[i].y(), p.omega[i].z());
    out += buf;
  }
  write_file_atomic(path, out);
}

std::string state_digest(const dem::Simulation& sim) {
  const dem::Particles& p = sim.particles();
  std::vector<std::size_t> by_id(p.size());
  for (std::size_t i = 0; i < by_id.size(); ++i) by_id[i] = i;
  std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  std::uint64_t h = 1469598103934665603ULL;
  auto add = [&h](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ c[k]) * 1099511628211ULL;
  };
  for (std::size_t i : by_id) {
    add(&p.id[i], sizeof(p.id[i]));
    add(p.x[i].data(), 3 * sizeof(double));
    add(p.v[i].data(), 3 * sizeof(double));
    add(p.omega[i].data(), 3 * sizeof(double));
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace cs::experiment
