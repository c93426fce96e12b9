// libFuzzer target: the job loader (YAML, every section's validation). The job is written to a
// file of its own per process, since load_job reads a path (and resolves mesh paths against it).
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/job.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("tipforge-fuzz-job-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path job = dir / "job.yaml";
  {
    std::ofstream out(job, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)tipforge::load_job(job, {"box", "cylinder", "sphere", "cone", "triangular_prism", "hexagonal_prism"});
  } catch (const tipforge::Error&) {
  }
  return 0;
}
