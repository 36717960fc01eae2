#pragma once
// Files the user names are written atomically and only as regular files: the content goes into
// a new temporary file in the same directory (O_EXCL, so nothing existing is opened), is
// flushed to disk, and is renamed over the target. A crash or a kill leaves either the old file
// or the new one. A target that exists and is not a regular file (a symlink, a device node, a
// FIFO, a socket, a directory) is refused, never replaced: `--out /dev/null` as root must not
// turn the machine's /dev/null into a regular file.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace gaintune {

/// Creates `dir` (and its parents) unless it exists; InputError naming `what` and the directory
/// if that is impossible, or if `dir` is a symbolic link or anything else that is not a real
/// directory (files written into it would land elsewhere). Commands call it before a run, so a
/// bad path fails before the work.
void ensure_directory(const std::filesystem::path& dir, const std::string& what);

/// InputError naming `what` unless `dir` is an existing real directory (a symbolic link to one
/// is refused: outputs written under it would land elsewhere).
void check_real_directory(const std::filesystem::path& dir, const std::string& what);

/// Removes the staging directories (below) that processes no longer alive left in `parent`.
void remove_stale_staging(const std::filesystem::path& parent);

/// A new, empty, private directory ".staging.tmp.PID.XXXXXX" inside `parent` (mkdtemp): where
/// a helper program (a plot script) writes files that install_staged then moves into place.
std::filesystem::path make_staging_directory(const std::filesystem::path& parent, const std::string& what);
/// Moves every regular file under `staging` to the same relative path under `target` (creating
/// sub-directories), each by rename, so each target is replaced atomically and only if it is a
/// regular file or missing; every target is checked before the first rename, so a refused one
/// (a symlink, FIFO or directory in a file's place) leaves the old files untouched. Removes
/// `staging`; returns the installed files' relative paths.
std::vector<std::filesystem::path> install_staged(const std::filesystem::path& staging, const std::filesystem::path& target,
                                                  const std::string& what);

/// InputError naming `what` and the path unless `path` is missing or a regular file (checked
/// without following a symlink), and unless its directory exists.
void check_output_file(const std::filesystem::path& path, const std::string& what);
/// The same; with `parent_may_be_missing` a missing directory is accepted (it will be created).
void check_output_file_in(const std::filesystem::path& path, const std::string& what, bool parent_may_be_missing);

/// Writes `content` to `path` atomically (see above). InputError naming `what` and the user's
/// path (never the temporary's) when the target is refused or the write fails.
void write_file_atomic(const std::filesystem::path& path, std::string_view content, const std::string& what = "output");
/// Same, with the content produced by `writer`.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer,
                       const std::string& what = "output");

/// Name prefix and marker of this process's temporary files: ".NAME.tmp.PID.N".
inline constexpr std::string_view kTempMarker = ".tmp.";

/// InputError naming `what` for a path no file can have: empty, holding a NUL byte (the C
/// calls would cut it there and write elsewhere) or longer than PATH_MAX. Every function of
/// this header checks its paths with it.
void check_path_text(const std::filesystem::path& path, const std::string& what);

/// Reads a whole regular file (at most `max_bytes`). InputError naming `what` and the path for
/// an empty path, a missing file, a directory or other non-regular file, a read error (e.g.
/// /proc/self/mem) or an oversized file; with `follow_links` false, also for a symbolic link
/// (a run's own files are never links).
std::string read_text_file(const std::string& path, const std::string& what, std::size_t max_bytes = 64u << 20,
                           bool follow_links = true);

/// A 64-bit FNV-1a-style checksum of `data` as 16 hex digits (the suite hash of manifests and
/// `--resume`; its offset basis is 1469598103934665603, one digit short of FNV's, kept so that
/// recorded suite hashes stay valid). Not a cryptographic hash.
std::string fnv1a_hex(std::string_view data);
/// SHA-256 of `data` as 64 lower-case hex digits (OpenSSL's libcrypto), as `sha256sum` prints it.
std::string sha256_hex(std::string_view data);

/// fsync of a directory (so renames inside it are durable); errors are ignored.
void sync_directory(const std::filesystem::path& dir);

}  // namespace gaintune
