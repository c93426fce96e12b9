// libFuzzer target: the job loader (YAML, every section's validation). load_job reads a path (and
// resolves mesh paths against it), so the bytes go to a file of this process's own first.
#include "fuzz_stage_file.hpp"
#include "tipforge/io/job.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  const std::filesystem::path job = fuzz::stage_file_input("job.yaml", data, size);
  return fuzz::expect_typed_errors([&] {
    (void)load_job(job, {"box", "cylinder", "sphere", "cone", "triangular_prism", "hexagonal_prism"});
  });
}
