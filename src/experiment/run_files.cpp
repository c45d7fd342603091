// cargoslip experiment: the run folder's files through src/io (see run_files.h).
#include "experiment/run_files.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/files.h"
#include "common/version.h"
#include "experiment/experiment.h"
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

std::string csv_number(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void write_experiment_as_run(const RunFolder& folder, const Experiment& e, const fs::path& source) {
  std::ostringstream hdr;
  hdr << "experiment as run by cargoslip " << version() << " (from " << source.string() << ")\n"
      << "material: mu_s = " << e.particle_material.friction << ", mu_r = " << e.particle_material.rolling_friction
      << ", seed = " << e.seed;
  write_file_atomic(folder.dir() / "experiment.toml", to_toml(e, hdr.str()));
}

namespace {

// scripts/<script> on the run folder (a failure is a warning: the CSV files are there).
void run_plot_script(nlohmann::json& j, const fs::path& d, const std::string& script,
                     const std::vector<std::string>& plot_files) {
  const std::string cmd = "/usr/bin/python3 '" + (fs::path(scripts_dir()) / script).string() + "' '" +
                          d.string() + "' 1>&2";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "warning: plotting failed (%s): the CSV files are there\n", cmd.c_str());
  else
    j["files"]["plots"] = plot_files;
}

}  // namespace

fs::path close_run_folder(RunFolder& folder, nlohmann::json& j, const nlohmann::json& extra_files,
                          std::unique_ptr<SnapshotSeries> series, bool plots, const std::string& script,
                          const std::vector<std::string>& plot_files) {
  const fs::path d = folder.dir();
  if (extra_files.is_object())
    for (auto it = extra_files.begin(); it != extra_files.end(); ++it) j["files"][it.key()] = it.value();
  if (series) {
    j["files"]["snapshots"] = "snapshots.h5";
    j["files"]["xdmf"] = "snapshots.xdmf";
    j["snapshot_frames"] = series->frames();
    series.reset();
  }
  write_file_atomic(d / "summary.json", j.dump(2) + "\n");
  if (plots) {
    run_plot_script(j, d, script, plot_files);
    write_file_atomic(d / "summary.json", j.dump(2) + "\n");
  }
  folder.commit();
  return folder.final_path();
}

}  // namespace cs::experiment
