#pragma once
// Results are written atomically: into a temporary file in the same directory, flushed, then
// renamed over the target. A crash or a kill leaves either the old file or the new one.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace gaintune {

/// Creates `dir` (and its parents) unless it exists; InputError naming `what` and the directory
/// if that is impossible. Commands call it before a run, so a bad path fails before the work.
void ensure_directory(const std::filesystem::path& dir, const std::string& what);

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);
/// Streams into a temporary file through `writer`, then renames it to `path`.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer);

}  // namespace gaintune
