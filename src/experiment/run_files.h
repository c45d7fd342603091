// cargoslip experiment: the run folder's files, kept behind small functions so the run code
// does not depend on how io writes them: HDF5 snapshots with their XDMF index, single frames
// (final.h5), and engine state files for restarts; and what the hold's and the tilt's run folders
// write alike (experiment.toml, CSV numbers, the summary, the plots, the commit).
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/simulation.h"

namespace cs {
class RunFolder;
}

namespace cs::experiment {

struct Experiment;

/// A time series of particle frames: <dir>/snapshots.h5 and <dir>/snapshots.xdmf.
class SnapshotSeries {
 public:
  explicit SnapshotSeries(const std::filesystem::path& dir);
  /// Continue the series in `dir` with its first `keep_frames` frames (a resumed run).
  SnapshotSeries(const std::filesystem::path& dir, std::size_t keep_frames);
  ~SnapshotSeries();
  void write(const dem::Particles& p, double time);
  std::size_t frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t frames_ = 0;
};

/// One frame in its own HDF5 file (with an XDMF beside it).
void write_frame_file(const std::filesystem::path& h5, const dem::Particles& p, double time);
/// The engine state (for a restart that continues bit for bit), with an optional attachment
/// (text the caller keeps beside the state: a checkpoint's sequence state).
void write_state_file(const std::filesystem::path& path, const dem::EngineState& s,
                      const std::string& attachment = {});
dem::EngineState read_state_file(const std::filesystem::path& path, std::string* attachment = nullptr);

/// A number as the run folder's CSV files write it (%.9g).
std::string csv_number(double v);
/// RUN/experiment.toml of a hold or tilt run: the experiment as run, its header naming the source
/// file and the material (mu_s, mu_r) and seed.
void write_experiment_as_run(const RunFolder& folder, const Experiment& e, const std::filesystem::path& source);
/// The end of a hold or tilt run folder: `extra_files` (an object, or null) merged into
/// summary.files, the snapshot series (if any) closed and named there (snapshots, xdmf,
/// snapshot_frames), summary.json written; with `plots`, scripts/<script> run on the folder (a
/// failure is a warning: the CSV files are there; else summary.files.plots = plot_files) and
/// summary.json written again; then the folder committed. Returns its final path.
std::filesystem::path close_run_folder(RunFolder& folder, nlohmann::json& summary, const nlohmann::json& extra_files,
                                       std::unique_ptr<SnapshotSeries> series, bool plots, const std::string& script,
                                       const std::vector<std::string>& plot_files);

}  // namespace cs::experiment
