#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <string>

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
  return "not a regular file";
}

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, const std::string& why) {
  throw InputError(what + ": " + quote_text(path.string()) + ": " + why);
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

void ensure_directory(const std::filesystem::path& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    fail(what, dir, "cannot create the directory" + (ec ? " (" + ec.message() + ")" : std::string()));
}

void check_output_file(const std::filesystem::path& path, const std::string& what) {
  if (path.empty()) throw InputError(what + ": the path is empty");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) fail(what, path, "is " + kind_of(st) + "; gaintune writes only regular files or new paths");
  } else if (errno != ENOENT) {
    fail(what, path, std::strerror(errno));
  }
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

std::string read_text_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  if (path.empty()) throw InputError(what + ": the file name is empty");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(what, path, std::string("cannot read the file (") + std::strerror(errno) + ")");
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

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace gaintune
