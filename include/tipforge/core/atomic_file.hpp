#pragma once
/// \file
/// Atomic file output: every file tipforge writes goes through here (docs/architecture.md,
/// "Atomic writes"), so a failed run never leaves a truncated file nor replaces a good one.

#include <cstdint>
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

/// Default bound of read_file (64 MiB): stage files are tens of kilobytes, job files smaller.
inline constexpr std::uintmax_t max_input_file_bytes = std::uintmax_t{64} << 20;

/// Reads a whole regular file of at most `max_bytes` bytes (checked before reading, so a FIFO or
/// /dev/zero never blocks or exhausts memory).
/// \throws IoError naming the path when it is missing, a folder, not a regular file (FIFO,
///         device), larger than `max_bytes` or unreadable
[[nodiscard]] std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = max_input_file_bytes);

}  // namespace tipforge
