#pragma once
/// \file
/// Content hashes that tie a stage file to the job and the input files it was made from
/// (docs/file-formats.md, "Provenance"): a stage refuses inputs whose recorded hashes disagree, so
/// a folder holding files of two runs is named as such instead of being read as one design.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace tipforge {

/// FNV-1a 64 of `bytes` as 16 lower-case hex digits (the job hash's function). It detects files
/// of another run, not deliberate forgery.
[[nodiscard]] std::string content_hash(std::string_view bytes);

/// content_hash of the file's bytes, read with read_file's checks (regular file, at most
/// `max_bytes`).
/// \throws IoError as read_file
[[nodiscard]] std::string file_content_hash(const std::filesystem::path& path,
                                            std::uintmax_t max_bytes = std::uintmax_t{1} << 30);

/// One input a stage file was made from: what it is, where it was read and its content hash.
struct InputRecord {
  std::string role;  ///< e.g. "design", "object", "gripper", "clusters"
  std::string path;  ///< the path as read (absolute or relative to the stage file's folder)
  std::string hash;  ///< content_hash of its bytes when read
};

}  // namespace tipforge
