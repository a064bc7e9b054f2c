// Crash-safe output: every file cvarl writes goes to a temporary beside the
// target and is renamed over it only when complete, so a reader never sees a
// half-written file (docs/formats.md).
#pragma once

#include <filesystem>
#include <string_view>

namespace cvarl {

// Writes `content` to `path` atomically (temporary file + fsync + rename).
// Throws InputError naming the path when the folder cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Reads a whole text file; throws InputError naming the path if it is
// missing, a directory, or unreadable.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace cvarl
