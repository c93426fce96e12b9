#pragma once
/// \file
/// The output folder of a stage (`--out DIR`, or the folder `fit` and `solid` work in): claimed
/// before any work, so that an unusable folder fails at once, two runs never write into one folder
/// at the same time, and a folder never mixes the outputs of two runs; plus the checks that keep
/// every file a stage writes inside it. See docs/file-formats.md, "Output folder".

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace tipforge {

/// Which earlier outputs a stage replaces (and so removes before it writes anything).
enum class OutputScope {
  whole_run,   ///< `cluster`, `design`: every file tipforge writes into the folder
  from_fit,    ///< `fit`: design.json, residuals/, solids.json, tip_*.stl|3mf, report/
  from_solid,  ///< `solid`: solids.json, tip_*.stl|3mf, report/
};

/// Exclusive claim on an output folder for the lifetime of the object.
class OutputFolder {
 public:
  /// Creates `dir` when missing and checks it is a writable folder, takes the lock
  /// `dir/.tipforge.lock` (flock, released when the object dies, also when the process is killed),
  /// removes the temporaries of earlier killed runs (`.<name>.tmp-<pid>-<n>` of processes that no
  /// longer run, see write_file_atomically) and the earlier outputs `scope` replaces. Files the
  /// user put there that tipforge never writes are left alone.
  /// \throws IoError naming `dir` when it is a file, cannot be created or written, is missing
  ///         (for the from_fit and from_solid scopes, which work in an earlier stage's folder), or
  ///         another tipforge run holds its lock
  OutputFolder(const std::filesystem::path& dir, OutputScope scope);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The folder.
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

  /// What the constructor removed, relative to the folder (for messages and tests).
  [[nodiscard]] const std::vector<std::string>& removed() const { return removed_; }

 private:
  std::filesystem::path dir_;
  int lock_fd_ = -1;
  std::vector<std::string> removed_;
};

/// Checks that `name`, read from a stage file or job, can become (part of) a file name: 1 to 64
/// characters of letters, digits, '_', '-' and '.', not starting with '.', no "..", and none of
/// `reserved` (e.g. "flat", which names the baseline's files).
/// \throws InvalidInput "where: 'name' ..." saying what is wrong
void check_file_name_part(const std::string& name, const std::string& where,
                          const std::vector<std::string>& reserved = {});

/// `dir / relative`, after checking that `relative` stays inside `dir` (relative, no "..", no
/// root; symbolic links are not followed).
/// \throws InvalidInput "where: 'relative' leaves the folder dir" otherwise
[[nodiscard]] std::filesystem::path path_inside(const std::filesystem::path& dir, const std::string& relative,
                                                const std::string& where);

}  // namespace tipforge
