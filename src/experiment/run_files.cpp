// cargoslip experiment: the run folder's files through src/io (see run_files.h).
#include "experiment/run_files.h"

#include "io/particle_frame.h"
#include "io/snapshot.h"
#include "io/state_file.h"
#include "io/xdmf.h"

namespace cs::experiment {
namespace fs = std::filesystem;

struct SnapshotSeries::Impl {
  io::SnapshotWriter writer;
  explicit Impl(const fs::path& dir) : writer(dir / "snapshots.h5", dir / "snapshots.xdmf") {}
  Impl(const fs::path& dir, std::size_t keep)
      : writer(dir / "snapshots.h5", dir / "snapshots.xdmf", io::SnapshotWriter::Mode::Append, keep) {}
};
SnapshotSeries::SnapshotSeries(const fs::path& dir) : impl_(std::make_unique<Impl>(dir)) {}
SnapshotSeries::SnapshotSeries(const fs::path& dir, std::size_t keep_frames)
    : impl_(std::make_unique<Impl>(dir, keep_frames)), frames_(impl_->writer.frames()) {}
SnapshotSeries::~SnapshotSeries() = default;
void SnapshotSeries::write(const dem::Particles& p, double time) {
  impl_->writer.write(io::ParticleFrame::from(p, time));
  ++frames_;
}
void write_frame_file(const fs::path& h5, const dem::Particles& p, double time) {
  io::write_single(h5, io::ParticleFrame::from(p, time));
  fs::path xdmf = h5;
  io::write_xdmf_for(h5, xdmf.replace_extension(".xdmf"));
}
void write_state_file(const fs::path& path, const dem::EngineState& s, const std::string& attachment) {
  io::save_state(path, s, attachment);
}
dem::EngineState read_state_file(const fs::path& path, std::string* attachment) {
  return io::load_state(path, attachment);
}

}  // namespace cs::experiment
