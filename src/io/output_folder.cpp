// OutputFolder (claim, lock, stale outputs and temporaries) and the name / path checks that keep
// what a stage writes inside its folder (issue 17: a tip name `x/../../../escaped` in design.json
// made `tipforge solid` write three folders up; two runs into one folder mixed their files).

#include "tipforge/io/output_folder.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <regex>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

/// Whether a top-level entry is an output `scope` replaces.
bool replaced_by(OutputScope scope, const std::string& name, bool is_dir) {
  static const std::regex tip_solid(R"(tip_[A-Za-z0-9_.-]+\.(stl|3mf))");
  static const std::regex plate(R"(plate\.(3mf|json|gcode|slicer\.log))");
  const bool solid_outputs = name == "solids.json" || name == "report" || (name == "urdf" && is_dir) ||
                             std::regex_match(name, tip_solid) || std::regex_match(name, plate);
  if (scope == OutputScope::from_solid) return solid_outputs && (name != "report" || is_dir);
  const bool fit_outputs = solid_outputs || name == "design.json" || (name == "residuals" && is_dir);
  if (scope == OutputScope::from_fit) return fit_outputs && (name != "report" || is_dir);
  return fit_outputs || name == "clusters.json" || name == "elbow.svg" || (name == "areas" && is_dir);
}

/// `.<name>.tmp-<pid>-<n>` of write_file_atomically whose process no longer runs.
bool is_dead_temporary(const std::string& name) {
  static const std::regex temporary(R"(\..+\.tmp-([0-9]+)-[0-9]+)");
  std::smatch match;
  if (!std::regex_match(name, match, temporary)) return false;
  const long pid = std::stol(match[1].str());
  if (pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

/// Removes dead temporaries in `dir` and its sub-folders one level down (areas/, residuals/).
void remove_dead_temporaries(const fs::path& dir, int depth, std::vector<std::string>& removed, const fs::path& root) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(ec) && is_dead_temporary(name)) {
      if (fs::remove(it->path(), ec)) removed.push_back(fs::relative(it->path(), root, ec).string());
    } else if (depth > 0 && it->is_directory(ec) && !it->is_symlink(ec)) {
      remove_dead_temporaries(it->path(), depth - 1, removed, root);
    }
  }
}

}  // namespace

OutputFolder::OutputFolder(const fs::path& dir, OutputScope scope) : dir_(dir) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw IoError(dir.string() + ": exists and is not a folder, expected an output folder");
  }
  if (scope != OutputScope::whole_run && !fs::is_directory(status)) {
    throw IoError(dir.string() + ": folder not found, expected the output folder of an earlier stage");
  }
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the output folder: " + ec.message());
  const fs::path lock = dir / ".tipforge.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw IoError(dir.string() + ": cannot write into the output folder (" + std::strerror(errno) + ")");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw IoError(dir.string() + ": another tipforge run is writing into this folder (it holds " + lock.string() +
                  "); wait for it or choose another --out");
  }
  remove_dead_temporaries(dir, 1, removed_, dir);
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (replaced_by(scope, name, it->is_directory(ec) && !it->is_symlink(ec))) stale.push_back(it->path());
  }
  std::sort(stale.begin(), stale.end());
  for (const fs::path& path : stale) {
    fs::remove_all(path, ec);
    if (ec) throw IoError(path.string() + ": cannot remove the earlier output: " + ec.message());
    removed_.push_back(path.filename().string());
  }
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

void check_file_name_part(const std::string& name, const std::string& where, const std::vector<std::string>& reserved) {
  const auto fail = [&](const std::string& why) {
    throw InvalidInput(where + ": '" + name.substr(0, 80) + "' " + why +
                       " (expected 1 to 64 letters, digits, '_', '-' or '.', not starting with '.')");
  };
  if (name.empty() || name.size() > 64) fail("is empty or longer than 64 characters");
  if (name.front() == '.') fail("starts with '.'");
  if (name.find("..") != std::string::npos) fail("contains '..'");
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) fail(c == '/' || c == '\\' ? "contains a path separator" : "contains a character not allowed in a name");
  }
  if (std::find(reserved.begin(), reserved.end(), name) != reserved.end()) {
    fail("is reserved (tipforge names its own files with it)");
  }
}

fs::path path_inside(const fs::path& dir, const std::string& relative, const std::string& where) {
  const fs::path path = fs::path(relative).lexically_normal();
  bool escapes = relative.empty() || path.is_absolute() || path.has_root_name() || path.empty() || path == ".";
  for (const fs::path& part : path) escapes = escapes || part == "..";
  if (escapes) {
    throw InvalidInput(where + ": '" + relative.substr(0, 200) + "' leaves the folder " + dir.string() +
                       " (expected a relative path inside it)");
  }
  return dir / path;
}

}  // namespace tipforge
