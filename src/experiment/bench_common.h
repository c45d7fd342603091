// cargoslip experiment: what the benchmarks (bench_bed.h, bench_pile.h) share: the process's CPU
// seconds and resident memory now, and a settled scene as a LIGGGHTS read_data file (for the
// side-by-side runs of scripts/bench_liggghts).
#pragma once
#include <string>

#include "dem/simulation.h"

namespace cs::experiment {

/// The benchmarks' materials: the paper's ore (Y 1e7, nu 0.3, e 0.3, mu_s 0.7, mu_r 0.6; id 0) and
/// walls (id 1; the pair's e 0.3, mu 0.3 and the ore's rolling friction 0.6), as the hold's files.
dem::MaterialTable ore_and_walls();
/// CPU seconds of all the process's threads so far.
double cpu_seconds_now();
/// Resident memory of the whole process now (/proc/self/statm; 0 where it cannot be read).
double resident_bytes_now();
/// A digest of the state's bits (FNV-1a over every particle's id, x, v and omega, in id order):
/// two engines that end a benchmark with the same digest ended it with the same bits.
std::string state_digest(const dem::Simulation& sim);
/// The simulation's particles as a LIGGGHTS read_data file (atom_style granular: id type diameter
/// density x y z; then the velocities), in the box [lo, hi], with `title` as its first line.
void write_liggghts_data(const std::string& path, const dem::Simulation& sim, const dem::Vec3& lo,
                         const dem::Vec3& hi, const std::string& title);

}  // namespace cs::experiment
