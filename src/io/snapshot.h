// cargoslip io: snapshot files (HDF5) holding one or more particle frames as groups
// /frame_000000, /frame_000001, ... (attribute `time` [s]; datasets position N x 3,
// velocity N x 3, angular_velocity N x 3, radius N, id N int64), with an XDMF companion
// so ParaView opens the series. velocity/angular_velocity are omitted when a frame lacks them.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/particle_frame.h"
#include "io/xdmf.h"

namespace cs::io {

/// Appends frames to a snapshot file and keeps its XDMF companion up to date. The HDF5 file
/// is opened and closed for each frame, so a crash leaves every completed frame readable;
/// the XDMF file is rewritten atomically after each frame.
class SnapshotWriter {
 public:
  enum class Mode { Truncate, Append };
  /// Truncate: start a new file (replacing an old one). Append: continue an existing file
  /// (for restarts; a missing file is created), keeping at most its first `keep_frames` frames
  /// (a run resumed from a checkpoint drops the frames written after the checkpoint).
  SnapshotWriter(std::filesystem::path h5, std::filesystem::path xdmf, Mode mode = Mode::Truncate,
                 std::size_t keep_frames = static_cast<std::size_t>(-1));
  void write(const ParticleFrame& f);
  std::size_t frames() const { return frames_; }
  const std::filesystem::path& h5_path() const { return h5_; }
  const std::filesystem::path& xdmf_path() const { return xdmf_; }

 private:
  std::filesystem::path h5_, xdmf_;
  std::size_t frames_ = 0;
  std::vector<XdmfFrame> infos_;
};

/// Group name of frame k: "frame_000007".
std::string frame_group_name(std::size_t k);
/// Number of frames in a snapshot file (InputError if missing / not HDF5).
std::size_t frame_count(const std::filesystem::path& h5);
/// Read frame `index` (0-based; -1 = last, -2 = the one before, ...).
ParticleFrame read_frame(const std::filesystem::path& h5, long index = -1);
/// Time and sizes of every frame (for XDMF).
std::vector<XdmfFrame> snapshot_frame_infos(const std::filesystem::path& h5);
/// A snapshot file with exactly one frame, written atomically (temporary file, then rename).
void write_single(const std::filesystem::path& h5, const ParticleFrame& f);

}  // namespace cs::io
