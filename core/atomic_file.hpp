#pragma once
// Results are written atomically: into a temporary file in the same directory, flushed, then
// renamed over the target. A crash or a kill leaves either the old file or the new one.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string_view>

namespace gaintune {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);
/// Streams into a temporary file through `writer`, then renames it to `path`.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer);

}  // namespace gaintune
