// cargoslip: crash-safe file output (write a temporary file, then rename) and run folders
// that never stay half-written.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

namespace cs {

/// Writes `path` crash-safely: `write` fills a temporary file beside it ("<path>.tmp.<pid>"),
/// which is renamed over `path` once `write` returns; if `write` throws, the temporary file is
/// removed and `path` is left as it was. Parent folders are made.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Write `text` to `path` atomically (write_atomically).
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

/// A run folder built in "<final>.partial" and renamed to <final> by commit();
/// if the object is destroyed without commit() (an exception), the partial folder is removed,
/// unless keep_on_failure() was called (a run that wrote a checkpoint to resume from).
class RunFolder {
 public:
  enum class Start { Fresh, Continue };
  /// Fresh: a new, empty partial folder. Continue: go on in the existing partial folder (a
  /// resumed run; InputError naming it if it is not there).
  explicit RunFolder(std::filesystem::path final_path, Start start = Start::Fresh);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  /// The folder to write into now.
  const std::filesystem::path& dir() const { return work_; }
  const std::filesystem::path& final_path() const { return final_; }
  /// Move the finished folder into place (replacing an older one of the same name).
  void commit();
  /// Keep the partial folder if the run does not commit.
  void keep_on_failure() { keep_ = true; }
  /// Where the folder of `final_path` is built: "<final_path>.partial".
  static std::filesystem::path partial_path(const std::filesystem::path& final_path);

 private:
  std::filesystem::path final_, work_;
  bool committed_ = false, keep_ = false;
};

/// Read a whole text file; InputError naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path, const std::string& what = "file");

}  // namespace cs
