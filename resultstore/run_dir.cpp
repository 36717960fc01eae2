#include "resultstore/run_dir.hpp"
#include "resultstore/run_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "util/files.hpp"
#include "core/error.hpp"

namespace gaintune {
namespace {
// /2: "SHA256  NAME" per file (sha256sum's format: `tail -n +2 COMPLETE | sha256sum -c`).
// /1 (read only): "NAME SIZE CHECKSUM" with fnv1a_hex, as written before.
constexpr const char* kFormat = "gaintune-run-complete/2";
constexpr const char* kFormatV1 = "gaintune-run-complete/1";
}

RunDirectory::RunDirectory(std::filesystem::path dir, std::string what) : RunDirectory(std::move(dir), std::move(what), NoThrow{}) {
  if (lock_fd_ < 0)
    throw InputError(what_ + ": " + quote_path(dir_.string()) +
                     ": another gaintune run is writing into this directory (choose another, or wait for it)");
}

std::unique_ptr<RunDirectory> RunDirectory::try_claim(std::filesystem::path dir, std::string what) {
  std::unique_ptr<RunDirectory> d(new RunDirectory(std::move(dir), std::move(what), NoThrow{}));
  return d->lock_fd_ >= 0 ? std::move(d) : nullptr;
}

RunDirectory::RunDirectory(std::filesystem::path dir, std::string what, NoThrow)
    : dir_(std::move(dir)), what_(std::move(what)) {
  std::error_code ec;
  // The folders this object creates (the deepest first), removed again if nothing is committed.
  for (auto p = std::filesystem::absolute(dir_, ec); !p.empty() && !std::filesystem::exists(std::filesystem::symlink_status(p, ec));
       p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  ensure_directory(dir_, what_);
  const auto lock = dir_ / ".lock";
  check_output_file(lock, what_);
  created_lock_ = !std::filesystem::exists(std::filesystem::symlink_status(lock, ec));
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (lock_fd_ < 0)
    throw InputError(what_ + ": " + quote_path(dir_.string()) + ": cannot create the lock file (" + std::strerror(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {  // held by another writer
    ::close(lock_fd_);
    lock_fd_ = -1;
    return;
  }
  remove_stale_temporaries();
}

RunDirectory::~RunDirectory() {
  if (lock_fd_ < 0) return;
  // A writer that failed before its first commit leaves nothing behind: no lock file of its
  // own making, no folder it created (an empty one; anything else in it stays).
  if (!committed_ && created_lock_) ::unlink((dir_ / ".lock").c_str());
  ::close(lock_fd_);  // releases the flock
  if (!committed_)
    for (const auto& p : created_)
      if (::rmdir(p.c_str()) != 0) break;
}

void RunDirectory::remove_stale_temporaries() const {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".") && name.find(kTempMarker) != std::string::npos && e.is_regular_file(ec))
      std::filesystem::remove(e.path(), ec);
  }
}

void RunDirectory::check_targets(const std::vector<std::string>& names) const {
  for (const auto& n : names) check_output_file(dir_ / n, what_);
  check_output_file(dir_ / kCompleteMarker, what_);
}

void RunDirectory::commit(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> names;
  for (const auto& [name, content] : files) names.push_back(name);
  check_targets(names);
  committed_ = true;  // from here on the folder holds (or held) a unit: it stays
  std::error_code ec;
  std::filesystem::remove(dir_ / kCompleteMarker, ec);  // from here on the old unit is gone
  sync_directory(dir_);
  std::ostringstream marker;
  marker << kFormat << "\n";
  for (const auto& [name, content] : files) {
    write_file_atomic(dir_ / name, content, what_);
    marker << sha256_hex(content) << "  " << name << "\n";
  }
  sync_directory(dir_);
  write_file_atomic(dir_ / kCompleteMarker, marker.str(), what_);
  sync_directory(dir_);
}

bool is_complete_run(const std::filesystem::path& dir) {
  std::string text;
  try {
    text = read_text_file((dir / kCompleteMarker).string(), "marker", 1u << 20, false);
  } catch (const InputError&) {
    return false;
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || (line != kFormat && line != kFormatV1)) return false;
  const bool v1 = line == kFormatV1;
  std::size_t count = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name, hash;
    std::size_t size = 0;
    if (v1 ? !(fields >> name >> size >> hash) : !(fields >> hash >> name)) return false;
    // A marker names files of this directory only.
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") return false;
    std::string content;
    try {
      content = read_text_file((dir / name).string(), "run file", results::kMaxRunFileBytes, false);
    } catch (const InputError&) {
      return false;
    }
    if (v1 ? content.size() != size || fnv1a_hex(content) != hash : sha256_hex(content) != hash) return false;
    ++count;
  }
  return count > 0;
}

}  // namespace gaintune
