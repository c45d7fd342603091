// cargoslip calibration: the run database (HDF5). Every evaluation is kept: parameters, seed,
// experiment hash, the experiment as named and its kind (rig, tilt_box, hold), code version, all
// values, not-measurable reasons, wall time, status. Lookup by (experiment hash, parameters, seed)
// lets a rerun or a resumed calibration reuse what is there; the grid and the searches share one
// file, and runs of several experiments (a joint calibration's rig and tilting box) share it too:
// each experiment's hash covers its own content (kind included), so a lookup never meets another's.
// Crash safety: each append rewrites the whole file to "<db>.tmp.<pid>" and renames it over
// the database (rename is atomic), under an flock on "<db>.lock" and after merging what other
// processes wrote meanwhile; a killed process leaves the last complete database.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "calibration/evaluator.h"

namespace cs::calib {

struct EvalRecord {
  std::int64_t id = -1;  // position in the database
  std::string experiment_hash;
  std::string experiment;       // as the evaluator names it (a path, "synthetic"); empty in format-1 files
  std::string experiment_kind;  // "rig", "tilt_box", "hold"; empty in format-1 files
  std::string code_version;
  std::string origin;  // who asked for it: "grid", "calibrate:<id>"
  int iteration = 0;   // the origin's iteration/stage counter
  std::map<std::string, double> params;
  std::uint64_t seed = 1;
  EvalResult result;
};

/// The lookup key: hash | name=value (17 significant digits, sorted by name) | seed.
std::string record_key(const std::string& hash, const std::map<std::string, double>& params, std::uint64_t seed);

/// Sorts records into an order that depends on their content only (parameters, seed, origin,
/// iteration), not on when they were appended: runs made K at a time land in the order they
/// finish, which must not change a fit's bits.
void sort_canonically(std::vector<EvalRecord>& recs);

class RunDatabase {
 public:
  /// Opens (or starts) the database at path; an empty path keeps it in memory only.
  explicit RunDatabase(std::filesystem::path path = {});
  std::optional<EvalRecord> find(const std::string& hash, const std::map<std::string, double>& params,
                                 std::uint64_t seed) const;
  /// Adds one record and makes it durable before returning (thread-safe).
  void append(EvalRecord rec);
  std::vector<EvalRecord> records(const std::string& hash) const;  // in insertion order
  std::vector<EvalRecord> all() const;
  std::size_t size() const;
  const std::filesystem::path& path() const { return path_; }

  /// HDF5 I/O of a list of records (exposed for tests).
  static std::vector<EvalRecord> load_file(const std::filesystem::path& path);
  static void save_file(const std::filesystem::path& path, const std::vector<EvalRecord>& recs);

 private:
  void merge_locked(std::vector<EvalRecord> recs);
  std::filesystem::path path_;
  mutable std::mutex mu_;
  std::vector<EvalRecord> recs_;
  std::map<std::string, std::size_t> index_;
  bool have_stamp_ = false;  // the file's time and size after our last write
  std::filesystem::file_time_type stamp_{};
  std::uintmax_t size_ = 0;
};

}  // namespace cs::calib
