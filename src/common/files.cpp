#include "common/files.h"

#include <fstream>
#include <sstream>
#include <unistd.h>

#include "common/error.h"

namespace cs {
namespace fs = std::filesystem;

void write_atomically(const fs::path& path, const std::function<void(const fs::path& tmp)>& write) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path);
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError("output " + path.string() + ": cannot be written");
    out << text;
    out.flush();
    if (!out) throw InputError("output " + path.string() + ": write failed");
  });
}

fs::path RunFolder::partial_path(const fs::path& final_path) {
  fs::path p = final_path;
  p += ".partial";
  return p;
}

RunFolder::RunFolder(fs::path final_path, Start start) : final_(std::move(final_path)) {
  work_ = partial_path(final_);
  if (start == Start::Continue) {
    if (!fs::is_directory(work_))
      throw InputError("run folder " + work_.string() + ": no partial run folder to continue");
    keep_ = true;
    return;
  }
  std::error_code ec;
  fs::remove_all(work_, ec);
  fs::create_directories(work_);
}

RunFolder::~RunFolder() {
  if (!committed_ && !keep_) {
    std::error_code ec;
    fs::remove_all(work_, ec);
  }
}

void RunFolder::commit() {
  std::error_code ec;
  fs::remove_all(final_, ec);
  fs::rename(work_, final_);
  committed_ = true;
}

std::string read_file(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " = " + path.string() + ": cannot be opened (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cs
