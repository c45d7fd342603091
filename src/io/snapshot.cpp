// cargoslip io: snapshot files (HDF5 frames) and their XDMF companion.
#include "io/snapshot.h"

#include <cstdio>

#include "common/error.h"
#include "common/files.h"
#include "io/hdf5_util.h"

namespace cs::io {
namespace fs = std::filesystem;

std::string frame_group_name(std::size_t k) {
  char b[32];
  std::snprintf(b, sizeof b, "frame_%06zu", k);
  return b;
}

namespace {
void write_frame_group(hid_t file, std::size_t k, const ParticleFrame& f) {
  h5::Handle g = h5::create_group(file, frame_group_name(k));
  h5::write_attr(g, "time", f.time);
  h5::write_vec3(g, "position", f.x);
  if (f.has_velocity()) h5::write_vec3(g, "velocity", f.v);
  if (f.has_angular_velocity()) h5::write_vec3(g, "angular_velocity", f.omega);
  h5::write_vector(g, "radius", f.radius);
  h5::write_int64(g, "id", f.id.data(), f.id.size());
}

XdmfFrame info_of(std::size_t k, const ParticleFrame& f) {
  return {frame_group_name(k), f.time, f.size(), f.has_velocity(), f.has_angular_velocity()};
}

bool is_frame_name(const std::string& s) {
  if (s.size() != 12 || s.compare(0, 6, "frame_") != 0) return false;
  for (std::size_t i = 6; i < 12; ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

std::size_t count_frames(hid_t file) {
  std::size_t n = 0;
  for (const auto& m : h5::members(file)) n += is_frame_name(m);
  return n;
}

}  // namespace

SnapshotWriter::SnapshotWriter(fs::path h5, fs::path xdmf, Mode mode, std::size_t keep_frames)
    : h5_(std::move(h5)), xdmf_(std::move(xdmf)) {
  if (h5_.has_parent_path()) fs::create_directories(h5_.parent_path());
  if (mode == Mode::Append && fs::exists(h5_)) {
    infos_ = snapshot_frame_infos(h5_);
    if (infos_.size() > keep_frames) {
      h5::Handle file = h5::open_file(h5_, true, "snapshot");
      for (std::size_t k = keep_frames; k < infos_.size(); ++k)
        if (H5Ldelete(file, frame_group_name(k).c_str(), H5P_DEFAULT) < 0)
          throw InputError("snapshot = " + h5_.string() + ": frame " + std::to_string(k) + " cannot be removed");
      infos_.resize(keep_frames);
    }
    frames_ = infos_.size();
  } else {
    h5::Handle f = h5::create_file(h5_);
  }
  write_xdmf_for(h5_, xdmf_);
}

void SnapshotWriter::write(const ParticleFrame& f) {
  f.validate("snapshot frame");
  {
    h5::Handle file = h5::open_file(h5_, true, "snapshot");
    write_frame_group(file, frames_, f);
    H5Fflush(file, H5F_SCOPE_GLOBAL);
  }
  infos_.push_back(info_of(frames_, f));
  ++frames_;
  fs::path base = xdmf_.has_parent_path() ? fs::absolute(xdmf_.parent_path()) : fs::current_path();
  std::string href = fs::absolute(h5_).lexically_normal().lexically_relative(base.lexically_normal()).generic_string();
  write_file_atomic(xdmf_, xdmf_text(href, infos_));
}

std::size_t frame_count(const fs::path& h5) {
  h5::Handle f = h5::open_file(h5, false, "snapshot");
  return count_frames(f);
}

std::vector<XdmfFrame> snapshot_frame_infos(const fs::path& h5) {
  h5::Handle f = h5::open_file(h5, false, "snapshot");
  const std::size_t n = count_frames(f);
  std::vector<XdmfFrame> out;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string name = frame_group_name(k);
    if (!h5::exists(f, name)) throw InputError("snapshot = " + h5.string() + ": frame group " + name + " is missing");
    h5::Handle g = h5::open_group(f, name);
    auto sh = h5::shape(g, "position");
    out.push_back({name, h5::read_attr_double(g, "time"), sh.empty() ? 0 : static_cast<std::size_t>(sh[0]),
                   h5::exists(g, "velocity"), h5::exists(g, "angular_velocity")});
  }
  return out;
}

ParticleFrame read_frame(const fs::path& h5, long index) {
  h5::Handle f = h5::open_file(h5, false, "snapshot");
  const long n = static_cast<long>(count_frames(f));
  const long k = index < 0 ? n + index : index;
  if (n == 0) throw InputError("snapshot = " + h5.string() + ": holds no frames");
  if (k < 0 || k >= n)
    throw InputError("frame = " + std::to_string(index) + ": the snapshot " + h5.string() + " has " +
                     std::to_string(n) + " frames");
  const std::string name = frame_group_name(static_cast<std::size_t>(k));
  const std::string where = "snapshot " + h5.string() + " /" + name;
  if (!h5::exists(f, name)) throw InputError(where + ": group is missing");
  h5::Handle g = h5::open_group(f, name);
  ParticleFrame fr;
  fr.time = h5::has_attr(g, "time") ? h5::read_attr_double(g, "time") : 0.0;
  fr.x = h5::read_vec3(g, "position", where);
  if (h5::exists(g, "velocity")) fr.v = h5::read_vec3(g, "velocity", where);
  if (h5::exists(g, "angular_velocity")) fr.omega = h5::read_vec3(g, "angular_velocity", where);
  fr.radius = h5::read_doubles(g, "radius", 0, where);
  fr.id = h5::read_int64(g, "id", where);
  fr.validate(where.c_str());
  return fr;
}

void write_single(const fs::path& h5, const ParticleFrame& f) {
  f.validate("snapshot frame");
  cs::write_atomically(h5, [&](const fs::path& tmp) {
    h5::Handle file = h5::create_file(tmp);
    write_frame_group(file, 0, f);
  });
}

}  // namespace cs::io
