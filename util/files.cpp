#include "util/files.hpp"

#include <fcntl.h>
#include <openssl/evp.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace gaintune {
namespace {

std::filesystem::path temp_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() / ("." + path.filename().string() + std::string(kTempMarker) + std::to_string(::getpid()) +
                               "." + std::to_string(counter.fetch_add(1)));
}

std::string kind_of(const struct stat& st) {
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  if (S_ISREG(st.st_mode)) return "a regular file";
  return "of an unknown kind";
}

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, const std::string& why) {
  throw InputError(what + ": " + quote_path(path.string()) + ": " + why);
}

/// Writes all of `data` to `fd`; false on error (errno set).
bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

void check_path_text(const std::filesystem::path& path, const std::string& what) {
  const std::string& text = path.native();
  if (text.empty()) throw InputError(what + ": the path is empty");
  if (text.find('\0') != std::string::npos) throw InputError(what + ": " + quote_path(text) + ": a path cannot hold a NUL byte");
  if (text.size() >= 4096) throw InputError(what + ": " + quote_text(text) + ": longer than PATH_MAX (4096 bytes)");
}

void ensure_directory(const std::filesystem::path& dir, const std::string& what) {
  check_path_text(dir, what);
  // A symbolic link in the directory's place would send every file written "into" it
  // somewhere else (the user's promise: outputs only under the directory named).
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    fail(what, dir, "is " + kind_of(st) + ", not a directory; gaintune writes only into real directories");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || ::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail(what, dir, "cannot create the directory" + (ec ? " (" + ec.message() + ")" : std::string()));
}

void check_real_directory(const std::filesystem::path& dir, const std::string& what) {
  check_path_text(dir, what);
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0)
    fail(what, dir, errno == ENOENT ? std::string("does not exist") : std::string("cannot open the directory (") + std::strerror(errno) + ")");
  if (!S_ISDIR(st.st_mode)) fail(what, dir, "is " + kind_of(st) + ", not a directory");
}

void remove_stale_staging(const std::filesystem::path& parent) {
  const std::string prefix = ".staging" + std::string(kTempMarker);
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(prefix) || !e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos) continue;
    const long pid = std::strtol(rest.substr(0, dot).c_str(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) std::filesystem::remove_all(e.path(), ec);
  }
}

std::filesystem::path make_staging_directory(const std::filesystem::path& parent, const std::string& what) {
  std::string templ = (parent / ".staging").string() + std::string(kTempMarker) + std::to_string(::getpid()) + ".XXXXXX";
  if (!::mkdtemp(templ.data()))
    fail(what, parent, std::string("cannot create a staging directory (") + std::strerror(errno) + ")");
  return templ;
}

namespace {
void collect_staged(const std::filesystem::path& root, const std::filesystem::path& rel,
                    std::vector<std::filesystem::path>& dirs, std::vector<std::filesystem::path>& files) {
  std::vector<std::filesystem::path> entries;
  for (const auto& e : std::filesystem::directory_iterator(root / rel)) entries.push_back(e.path().filename());
  std::sort(entries.begin(), entries.end());
  for (const auto& name : entries) {
    struct stat st {};
    const auto full = root / rel / name;
    if (::lstat(full.c_str(), &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) {
      dirs.push_back(rel / name);
      collect_staged(root, rel / name, dirs, files);
    } else if (S_ISREG(st.st_mode)) {
      files.push_back(rel / name);
    }  // anything else a script left there is not installed
  }
}
}  // namespace

std::vector<std::filesystem::path> install_staged(const std::filesystem::path& staging, const std::filesystem::path& target,
                                                  const std::string& what) {
  std::vector<std::filesystem::path> dirs, files;
  collect_staged(staging, {}, dirs, files);
  // Every target is checked before the first rename: a refused one leaves the old files as
  // they were.
  for (const auto& d : dirs) {
    struct stat st {};
    if (::lstat((target / d).c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
      fail(what, target / d, "is " + kind_of(st) + ", not a directory; gaintune writes only into real directories");
  }
  for (const auto& f : files) check_output_file_in(target / f, what, /*parent_may_be_missing=*/true);
  for (const auto& d : dirs) ensure_directory(target / d, what);
  for (const auto& f : files) {
    check_output_file(target / f, what);
    if (::rename((staging / f).c_str(), (target / f).c_str()) != 0)
      fail(what, target / f, std::string("cannot replace (") + std::strerror(errno) + ")");
  }
  sync_directory(target);
  std::error_code ec;
  std::filesystem::remove_all(staging, ec);
  return files;
}

void check_output_file(const std::filesystem::path& path, const std::string& what) {
  check_output_file_in(path, what, false);
}

void check_output_file_in(const std::filesystem::path& path, const std::string& what, bool parent_may_be_missing) {
  check_path_text(path, what);
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) fail(what, path, "is " + kind_of(st) + "; gaintune writes only regular files or new paths");
  } else if (errno != ENOENT) {
    fail(what, path, std::strerror(errno));
  }
  if (parent_may_be_missing) return;
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec)) fail(what, path, "its directory does not exist");
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content, const std::string& what) {
  check_output_file(path, what);
  const auto tmp = temp_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) fail(what, path, std::string("cannot create a file in its directory (") + std::strerror(errno) + ")");
  const bool ok = write_all(fd, content) && ::fsync(fd) == 0;
  const int err = errno;
  if (::close(fd) != 0 || !ok) {
    ::unlink(tmp.c_str());
    fail(what, path, std::string("cannot write (") + std::strerror(ok ? errno : err) + ")");
  }
  // The target may have changed since the check (another program): check again right before
  // the rename, which replaces only a regular file or nothing.
  try {
    check_output_file(path, what);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(what, path, std::string("cannot replace (") + std::strerror(e) + ")");
  }
}

void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer,
                       const std::string& what) {
  check_output_file(path, what);  // before producing the content
  std::ostringstream buffer;
  writer(buffer);
  write_file_atomic(path, buffer.view(), what);
}

std::string read_text_file(const std::string& path, const std::string& what, std::size_t max_bytes, bool follow_links) {
  if (path.empty()) throw InputError(what + ": the file name is empty");
  check_path_text(path, what);
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer; the type is
  // checked on the open descriptor (no window between a stat and the open).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | (follow_links ? 0 : O_NOFOLLOW));
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) fail(what, path, "does not exist");
    if (e == ELOOP && !follow_links) fail(what, path, "is a symbolic link (a run's files are regular files; remove it)");
    fail(what, path, std::string("cannot read the file (") + std::strerror(e) + ")");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string kind = ::fstat(fd, &st) == 0 ? kind_of(st) : "unreadable";
    ::close(fd);
    fail(what, path, "is " + kind + ", not a regular file");
  }
  std::string out;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      fail(what, path, std::string("cannot read the file (") + std::strerror(e) + ")");
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > max_bytes) {
      ::close(fd);
      fail(what, path, "larger than " + std::to_string(max_bytes) + " bytes");
    }
  }
  ::close(fd);
  return out;
}

std::string fnv1a_hex(std::string_view data) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  for (int i = 15; i >= 0; --i, h >>= 4) buf[i] = "0123456789abcdef"[h & 15];
  buf[16] = 0;
  return buf;
}

std::string sha256_hex(std::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(data.data(), data.size(), digest, &size, EVP_sha256(), nullptr) != 1 || size != 32)
    throw std::runtime_error("SHA-256 failed (libcrypto)");
  std::string hex(64, '0');
  for (unsigned i = 0; i < 32; ++i) {
    hex[2 * i] = "0123456789abcdef"[digest[i] >> 4];
    hex[2 * i + 1] = "0123456789abcdef"[digest[i] & 15];
  }
  return hex;
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace gaintune
