#pragma once
// The files of one run as one unit. A run directory holds
//   .lock      - flock()ed by the process that writes the directory (released when it dies,
//                so a killed run never leaves a stale lock behind);
//   the files  - each written atomically;
//   COMPLETE   - written last: the format line "gaintune-run-complete/2", then "SHA256  NAME"
//                per file, as sha256sum prints it (check: tail -n +2 COMPLETE | sha256sum -c).
//                It detects damage and incomplete writes, not forgery (anyone can recompute
//                it). Markers of format /1 ("NAME SIZE FNV1A64") are still read.
// commit() removes COMPLETE first, then renames the new files in, then writes COMPLETE. A kill
// at any point leaves a directory without COMPLETE (or with one that does not match the files),
// which readers treat as absent (is_complete_run). Temporary files of a killed writer are
// removed by the next writer, which holds the lock and so knows no one else is writing.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gaintune {

inline constexpr const char* kCompleteMarker = "COMPLETE";

class RunDirectory {
 public:
  /// Creates `dir` if missing and takes its lock. InputError naming `what` if the directory
  /// cannot be created or another process holds the lock (a concurrent run into it). Destroyed
  /// before its first commit (the work failed), it removes the lock file and the folders it
  /// created, when empty: a refused run leaves nothing behind.
  RunDirectory(std::filesystem::path dir, std::string what);
  ~RunDirectory();
  /// The same, but nullptr instead of the InputError when another process or thread holds the
  /// lock: how runners (threads, MPI ranks, machines on a shared directory) claim runs.
  static std::unique_ptr<RunDirectory> try_claim(std::filesystem::path dir, std::string what);
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  /// Checks that each named file may be written (missing or a regular file): before the work.
  void check_targets(const std::vector<std::string>& names) const;
  /// Replaces the unit by `files` (name, content); see the header comment.
  void commit(const std::vector<std::pair<std::string, std::string>>& files);

 private:
  struct NoThrow {};
  RunDirectory(std::filesystem::path dir, std::string what, NoThrow);
  void remove_stale_temporaries() const;
  std::filesystem::path dir_;
  std::string what_;
  int lock_fd_ = -1;
  std::vector<std::filesystem::path> created_;  // folders this object made, deepest first
  bool created_lock_ = false;
  bool committed_ = false;
};

/// True if `dir` holds a COMPLETE marker whose every file is present with its size and checksum.
bool is_complete_run(const std::filesystem::path& dir);

}  // namespace gaintune
