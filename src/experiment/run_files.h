// cargoslip experiment: the run folder's files, kept behind small functions so the run code
// does not depend on how io writes them: HDF5 snapshots with their XDMF index, single frames
// (final.h5), and engine state files for restarts.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "dem/simulation.h"

namespace cs::experiment {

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

}  // namespace cs::experiment
