// libFuzzer target: the solids.json reader of stage_files (load_solids), as fit, solid, plan, check and
// the report use it.
#include "fuzz_stage_file.hpp"
#include "tipforge/stage_files/solids_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    const auto file = load_solids(fuzz::stage_file_input("solids.json", data, size));
    for (const auto& tip : file.tips) {
      if (tip.stl_hash.size() != 16) __builtin_trap();  // the reader promises a content hash
    }
  });
}
