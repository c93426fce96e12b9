#pragma once
/// \file
/// Provenance of the stage files (docs/file-formats.md, "Provenance"): each of clusters.json,
/// design.json, solids.json (and plan.json) records the job's hash and the files it was made from
/// with their content hashes. A stage that reads stage files checks them against each other and
/// against the files beside them, and refuses a folder that mixes files of two runs.

#include "tipforge/core/content_hash.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// The input of `inputs` with `role` ("clusters", "design", …), or nullptr when none.
[[nodiscard]] const InputRecord* find_input(const std::vector<InputRecord>& inputs, const std::string& role);

/// Checks that `file` is the one `stage_file` was made from: its content hash equals the hash
/// recorded under `role`.
/// \throws InvalidInput naming both files and both hashes when they differ or when `stage_file`
///         records no input of that role; IoError when `file` cannot be read
void check_input_hash(const std::string& stage_file, const std::vector<InputRecord>& inputs, const std::string& role,
                      const std::filesystem::path& file);

/// Checks that two stage files come from the same job.
/// \throws InvalidInput naming both files and both job hashes when they differ
void check_same_job(const std::string& file_a, const std::string& job_hash_a, const std::string& file_b,
                    const std::string& job_hash_b);

/// Checks that the file `file` has the content hash `recorded` that `where` (a stage file's field,
/// e.g. "clusters.json: areas[3].hash") records for it.
/// \throws InvalidInput naming the file, the field and both hashes when they differ; IoError when
///         `file` cannot be read
void check_file_hash(const std::filesystem::path& file, const std::string& recorded, const std::string& where);

}  // namespace tipforge
