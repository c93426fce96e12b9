#include "tipforge/core/atomic_file.hpp"

#include "tipforge/core/errors.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace tipforge {
namespace fs = std::filesystem;
namespace {

fs::path temporary_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << '.' << path.filename().string() << ".tmp-" << ::getpid() << '-' << counter++;
  return path.parent_path() / name.str();
}

// Data reaches the disk before the rename makes it visible, so a crash cannot leave an empty file
// under the final name.
void sync_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    (void)::fsync(fd);
    (void)::close(fd);
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError(path.string() + ": cannot create folder " + parent.string() + ": " + ec.message());
  if (fs::is_directory(path)) throw IoError(path.string() + ": is a folder, expected a file path");
  const fs::path temporary = parent / temporary_path_for(path).filename();
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(path.string() + ": cannot create " + temporary.string() + ": " + std::strerror(errno));
      writer(out);
      out.flush();
      if (!out) throw IoError(path.string() + ": write failed (disk full?)");
    }
    sync_file(temporary);
    fs::rename(temporary, path, ec);
    if (ec) throw IoError(path.string() + ": cannot rename temporary file into place: " + ec.message());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
}

void write_text_file_atomically(const fs::path& path, const std::string& contents) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw IoError(path.string() + ": file not found");
  if (fs::is_directory(status)) throw IoError(path.string() + ": is a folder, expected a file");
  if (!fs::is_regular_file(status)) {
    throw IoError(path.string() + ": is not a regular file (a FIFO or device?), expected a file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw IoError(path.string() + ": cannot read the file size: " + ec.message());
  if (size > max_bytes) {
    throw IoError(path.string() + ": is " + std::to_string(size) + " bytes, more than the limit of " +
                  std::to_string(max_bytes) + " bytes for this kind of file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading: " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return buffer.str();
}

}  // namespace tipforge
