// libFuzzer target: the clusters.json reader of stage_files (load_clusters), as fit, solid, plan, check and
// the report use it.
#include "fuzz_stage_file.hpp"
#include "tipforge/stage_files/clusters_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    const auto file = load_clusters(fuzz::stage_file_input("clusters.json", data, size));
    // What the fit stage relies on once the reader accepts a file.
    for (const int c : file.chosen.assignment) {
      if (c < 0 || c >= file.k) __builtin_trap();
    }
    if (static_cast<std::size_t>(file.difference.rows()) != file.areas.size()) __builtin_trap();
  });
}
