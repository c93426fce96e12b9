#pragma once
/// \file
/// Atomic file output: every file tipforge writes goes through here (DESIGN.md, "Errors and
/// outputs"), so a failed run never leaves a truncated file nor replaces a good one.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace tipforge {

/// Writes `path` by calling `writer` on a binary stream to a temporary file in the same folder,
/// flushing it to disk and renaming it over `path`. If `writer` throws or the stream fails, the
/// temporary file is removed, `path` is left as it was and the error propagates.
/// The parent folder is created when missing.
/// \throws IoError when the file cannot be created, written or renamed
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer);

/// Convenience: writes `contents` atomically.
/// \throws IoError as write_file_atomically
void write_text_file_atomically(const std::filesystem::path& path, const std::string& contents);

/// Reads a whole file.
/// \throws IoError naming the path when it is missing, a folder or unreadable
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

}  // namespace tipforge
