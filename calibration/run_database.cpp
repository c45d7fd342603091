// cargoslip calibration: the HDF5 run database (see run_database.h). Layout:
//   /            attrs format = "cargoslip-run-database", format_version = 2
//   /runs/rNNNNNNN   attrs experiment_hash, experiment, experiment_kind, code_version, origin,
//                    iteration, seed, status, message, wall_seconds; subgroups params, values
//                    (double attrs) and not_measurable (string attrs: quantity -> reason)
// Version 1 (before joint calibrations) had no experiment and experiment_kind: such runs read
// with both empty (every one of them a rig or hold run, told apart by its hash).
#include "calibration/run_database.h"

#include <cstdio>
#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <unistd.h>

#include "common/error.h"
#include "common/files.h"

namespace cs::calib {
namespace fs = std::filesystem;

std::string record_key(const std::string& hash, const std::map<std::string, double>& params, std::uint64_t seed) {
  std::string k = hash + "|";
  char buf[64];
  for (auto& [n, v] : params) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    k += n + "=" + buf + ";";
  }
  return k + "|" + std::to_string(seed);
}

void sort_canonically(std::vector<EvalRecord>& recs) {
  std::vector<std::pair<std::string, std::size_t>> keys;
  keys.reserve(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const EvalRecord& r = recs[i];
    keys.emplace_back(record_key(r.experiment_hash, r.params, r.seed) + "|" + r.origin + "|" + std::to_string(r.iteration), i);
  }
  std::stable_sort(keys.begin(), keys.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<EvalRecord> out;
  out.reserve(recs.size());
  for (auto& [k, i] : keys) out.push_back(std::move(recs[i]));
  recs = std::move(out);
}

namespace {

struct H5Silence {  // HDF5 prints error stacks by default; we report errors ourselves
  H5E_auto2_t f = nullptr;
  void* d = nullptr;
  H5Silence() {
    H5Eget_auto2(H5E_DEFAULT, &f, &d);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5Silence() { H5Eset_auto2(H5E_DEFAULT, f, d); }
};

void check(herr_t s, const char* what) {
  if (s < 0) throw std::runtime_error(std::string("run database: HDF5 failed to ") + what);
}
hid_t checkid(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("run database: HDF5 failed to ") + what);
  return id;
}

void put_str(hid_t obj, const std::string& name, const std::string& value) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = checkid(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), "create attribute");
  const char* p = value.c_str();
  check(H5Awrite(a, t, &p), "write attribute");
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}
template <class T>
void put_num(hid_t obj, const std::string& name, hid_t mem_type, hid_t file_type, T value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = checkid(H5Acreate2(obj, name.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT), "create attribute");
  check(H5Awrite(a, mem_type, &value), "write attribute");
  H5Aclose(a);
  H5Sclose(sp);
}
std::string get_str(hid_t obj, const char* name) {
  hid_t a = checkid(H5Aopen(obj, name, H5P_DEFAULT), "open attribute");
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* p = nullptr;
  check(H5Aread(a, t, &p), "read attribute");
  std::string s = p ? p : "";
  hid_t sp = H5Aget_space(a);
  H5Dvlen_reclaim(t, sp, H5P_DEFAULT, &p);
  H5Sclose(sp);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}
template <class T>
T get_num(hid_t obj, const char* name, hid_t mem_type) {
  hid_t a = checkid(H5Aopen(obj, name, H5P_DEFAULT), "open attribute");
  T v{};
  check(H5Aread(a, mem_type, &v), "read attribute");
  H5Aclose(a);
  return v;
}

struct AttrNames {
  std::vector<std::string> names;
};
herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* op) {
  static_cast<AttrNames*>(op)->names.emplace_back(name);
  return 0;
}
std::vector<std::string> attr_names(hid_t obj) {
  AttrNames n;
  hsize_t idx = 0;
  check(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &n), "list attributes");
  return n.names;
}
herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* op) {
  static_cast<AttrNames*>(op)->names.emplace_back(name);
  return 0;
}

void write_map(hid_t parent, const char* group, const std::map<std::string, double>& m) {
  hid_t g = checkid(H5Gcreate2(parent, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group");
  for (auto& [k, v] : m) put_num(g, k, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v);
  H5Gclose(g);
}
std::map<std::string, double> read_map(hid_t parent, const char* group) {
  std::map<std::string, double> m;
  hid_t g = checkid(H5Gopen2(parent, group, H5P_DEFAULT), "open group");
  for (auto& n : attr_names(g)) m[n] = get_num<double>(g, n.c_str(), H5T_NATIVE_DOUBLE);
  H5Gclose(g);
  return m;
}

}  // namespace

void RunDatabase::save_file(const fs::path& path, const std::vector<EvalRecord>& recs) {
  H5Silence quiet;
  hid_t f = checkid(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create the file");
  try {
    put_str(f, "format", "cargoslip-run-database");
    put_num<int>(f, "format_version", H5T_NATIVE_INT, H5T_STD_I32LE, 2);
    hid_t runs = checkid(H5Gcreate2(f, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /runs");
    for (std::size_t i = 0; i < recs.size(); ++i) {
      const auto& r = recs[i];
      char name[32];
      std::snprintf(name, sizeof name, "r%08zu", i);
      hid_t g = checkid(H5Gcreate2(runs, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create a run group");
      put_str(g, "experiment_hash", r.experiment_hash);
      put_str(g, "experiment", r.experiment);
      put_str(g, "experiment_kind", r.experiment_kind);
      put_str(g, "code_version", r.code_version);
      put_str(g, "origin", r.origin);
      put_num<int>(g, "iteration", H5T_NATIVE_INT, H5T_STD_I32LE, r.iteration);
      put_num<unsigned long long>(g, "seed", H5T_NATIVE_ULLONG, H5T_STD_U64LE, r.seed);
      put_str(g, "status", status_name(r.result.status));
      put_str(g, "message", r.result.message);
      put_num<double>(g, "wall_seconds", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, r.result.wall_seconds);
      write_map(g, "params", r.params);
      write_map(g, "values", r.result.values);
      hid_t nm = checkid(H5Gcreate2(g, "not_measurable", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group");
      for (auto& [k, why] : r.result.not_measurable) put_str(nm, k, why);
      H5Gclose(nm);
      H5Gclose(g);
    }
    H5Gclose(runs);
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  check(H5Fclose(f), "close the file");
}

std::vector<EvalRecord> RunDatabase::load_file(const fs::path& path) {
  H5Silence quiet;
  std::vector<EvalRecord> out;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError("run database = " + path.string() + ": not a readable HDF5 file");
  try {
    if (get_str(f, "format") != "cargoslip-run-database")
      throw InputError("run database = " + path.string() + ": not a cargoslip run database");
    hid_t runs = checkid(H5Gopen2(f, "runs", H5P_DEFAULT), "open /runs");
    AttrNames groups;
    hsize_t idx = 0;
    check(H5Literate(runs, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link, &groups), "list runs");
    for (auto& name : groups.names) {
      hid_t g = checkid(H5Gopen2(runs, name.c_str(), H5P_DEFAULT), "open a run");
      EvalRecord r;
      r.experiment_hash = get_str(g, "experiment_hash");
      if (H5Aexists(g, "experiment") > 0) r.experiment = get_str(g, "experiment");  // (format 1: none)
      if (H5Aexists(g, "experiment_kind") > 0) r.experiment_kind = get_str(g, "experiment_kind");
      r.code_version = get_str(g, "code_version");
      r.origin = get_str(g, "origin");
      r.iteration = get_num<int>(g, "iteration", H5T_NATIVE_INT);
      r.seed = get_num<unsigned long long>(g, "seed", H5T_NATIVE_ULLONG);
      r.result.status = get_str(g, "status") == "ok" ? EvalResult::Status::ok : EvalResult::Status::failed;
      r.result.message = get_str(g, "message");
      r.result.wall_seconds = get_num<double>(g, "wall_seconds", H5T_NATIVE_DOUBLE);
      r.params = read_map(g, "params");
      r.result.values = read_map(g, "values");
      hid_t nm = checkid(H5Gopen2(g, "not_measurable", H5P_DEFAULT), "open group");
      for (auto& n : attr_names(nm)) r.result.not_measurable[n] = get_str(nm, n.c_str());
      H5Gclose(nm);
      H5Gclose(g);
      r.id = static_cast<std::int64_t>(out.size());
      out.push_back(std::move(r));
    }
    H5Gclose(runs);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return out;
}

namespace {
struct FileLock {
  int fd = -1;
  explicit FileLock(const fs::path& p) {
    fd = ::open(p.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd >= 0) ::flock(fd, LOCK_EX);
  }
  ~FileLock() {
    if (fd >= 0) {
      ::flock(fd, LOCK_UN);
      ::close(fd);
    }
  }
};
fs::path lock_path(const fs::path& p) {
  fs::path l = p;
  l += ".lock";
  return l;
}
}  // namespace

RunDatabase::RunDatabase(fs::path path) : path_(std::move(path)) {
  if (path_.empty()) return;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path());
  FileLock lock(lock_path(path_));
  if (fs::exists(path_)) merge_locked(load_file(path_));
}

void RunDatabase::merge_locked(std::vector<EvalRecord> recs) {
  for (auto& r : recs) {
    std::string k = record_key(r.experiment_hash, r.params, r.seed);
    if (index_.count(k)) continue;
    r.id = static_cast<std::int64_t>(recs_.size());
    index_[k] = recs_.size();
    recs_.push_back(std::move(r));
  }
}

std::optional<EvalRecord> RunDatabase::find(const std::string& hash, const std::map<std::string, double>& params,
                                            std::uint64_t seed) const {
  std::lock_guard<std::mutex> g(mu_);
  auto it = index_.find(record_key(hash, params, seed));
  if (it == index_.end()) return std::nullopt;
  return recs_[it->second];
}

void RunDatabase::append(EvalRecord rec) {
  std::lock_guard<std::mutex> g(mu_);
  if (path_.empty()) {
    merge_locked({std::move(rec)});
    return;
  }
  FileLock lock(lock_path(path_));
  std::error_code ec;
  if (fs::exists(path_)) {  // merge what other processes added meanwhile (skip if it is our own last write)
    auto stamp = fs::last_write_time(path_, ec);
    auto size = fs::file_size(path_, ec);
    if (!(have_stamp_ && stamp == stamp_ && size == size_)) merge_locked(load_file(path_));
  }
  merge_locked({std::move(rec)});
  cs::write_atomically(path_, [&](const fs::path& tmp) { save_file(tmp, recs_); });
  stamp_ = fs::last_write_time(path_, ec);
  size_ = fs::file_size(path_, ec);
  have_stamp_ = !ec;
}

std::vector<EvalRecord> RunDatabase::records(const std::string& hash) const {
  std::lock_guard<std::mutex> g(mu_);
  std::vector<EvalRecord> out;
  for (auto& r : recs_)
    if (r.experiment_hash == hash) out.push_back(r);
  return out;
}
std::vector<EvalRecord> RunDatabase::all() const {
  std::lock_guard<std::mutex> g(mu_);
  return recs_;
}
std::size_t RunDatabase::size() const {
  std::lock_guard<std::mutex> g(mu_);
  return recs_.size();
}

}  // namespace cs::calib
